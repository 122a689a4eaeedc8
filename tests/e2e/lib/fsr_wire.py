"""The shoes' binary wire format (docs/formats.md, the shoes) for test scripts: an
independent oracle of dsp/include/niw/fsr/wire.h, standard library only."""


def parity(channel, value):
    return bin(((channel & 7) << 10) | (value & 0x3FF)).count("1") & 1


def sample(channel, value):
    return bytes([0x80 | ((channel & 7) << 4) | (parity(channel, value) << 3) | ((value >> 7) & 7),
                  value & 0x7F])


def frame(codes):
    return b"".join(sample(ch, v) for ch, v in enumerate(codes))


def ascii_frame(codes):
    return (" ".join(str(v) for v in codes) + "\n").encode()
