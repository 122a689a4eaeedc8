"""Open Sound Control 1.0 decoding for test scripts, standard library only: an
independent oracle for what niw sends (messages and bundles, int32 / float32 / string).
A malformed packet raises ValueError."""
import struct


def _string(data, pos):
    end = data.index(b"\0", pos)
    s = data[pos:end].decode("ascii")
    pos = (end + 4) & ~3
    if pos > len(data):
        raise ValueError("string padding runs past the packet")
    return s, pos


def parse_message(data):
    """-> (address, [args])"""
    if len(data) % 4:
        raise ValueError("message length is not a multiple of 4")
    address, pos = _string(data, 0)
    if not address.startswith("/"):
        raise ValueError(f"address {address!r} does not start with /")
    tags, pos = _string(data, pos)
    if not tags.startswith(","):
        raise ValueError("type tags do not start with ','")
    args = []
    for t in tags[1:]:
        if t == "i":
            args.append(struct.unpack(">i", data[pos:pos + 4])[0]); pos += 4
        elif t == "f":
            args.append(struct.unpack(">f", data[pos:pos + 4])[0]); pos += 4
        elif t == "s":
            s, pos = _string(data, pos); args.append(s)
        else:
            raise ValueError(f"unsupported type tag {t!r}")
    if pos != len(data):
        raise ValueError(f"{len(data) - pos} bytes after the arguments")
    return address, args


def parse_packet(data):
    """-> list of (address, args); a bundle yields its messages in order."""
    if data.startswith(b"#bundle\0"):
        if len(data) < 16:
            raise ValueError("bundle shorter than its header")
        out, pos = [], 16
        while pos < len(data):
            (size,) = struct.unpack(">i", data[pos:pos + 4]); pos += 4
            if size <= 0 or size % 4 or pos + size > len(data):
                raise ValueError(f"bad bundle element size {size}")
            out += parse_packet(data[pos:pos + size]); pos += size
        return out
    return [parse_message(data)]


def _pad(b):
    return b + b"\0" * (4 - len(b) % 4)


def message(address, tags, *args):
    """Encodes one OSC message: tags such as "iff" (i int32, f float32, s string); a float
    may be NaN or infinite (a sensor's bad value)."""
    out = _pad(address.encode("ascii")) + _pad(("," + tags).encode("ascii"))
    if len(tags) != len(args):
        raise ValueError("one type tag per argument")
    for t, a in zip(tags, args):
        if t == "i":
            out += struct.pack(">i", a)
        elif t == "f":
            out += struct.pack(">f", a)
        elif t == "s":
            out += _pad(a.encode("ascii"))
        else:
            raise ValueError(f"unsupported type tag {t!r}")
    return out
