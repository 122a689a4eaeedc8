"""Signal tests in the real pd: write a patch that plays mono WAVs through chains of
objects and records what comes out, run it under `pd -batch` (as fast as the machine
goes, sample-exact), and read the recordings back with numpy. Used by the e2e tests of
[niw/fir~] and [niw/fbeq~].

    run(work, chains, events, seconds, rate=48000) -> {output name: numpy array}

chains: list of dicts
    name    the chain's name; its objects get messages on the receiver NAME, and the
            chain's recording is returned under NAME
    input   a mono WAV path (played from sample 0; silence after its end)
    objects the boxes between [tabplay~] and [tabwrite~], e.g. ["niw/fbeq~ 32"]; the
            first object's left inlet gets the messages, every object's outlet 1 (if
            any) goes to [print NAME]
    block   optional: the chain runs in a subpatch with [block~ BLOCK]
events: (ms, "receiver message ...") sent at that logical time after DSP starts (0: at
    once, before the first block); a message at load time (before any DSP) uses ms < 0.
The console (pd's stderr) is returned as well: run(...)["console"].
"""
import os
import subprocess
import sys

import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402

TOP = os.environ.get("NIW_TOP") or os.path.abspath(os.path.join(os.path.dirname(__file__), "..", "..", ".."))


def write_wav(path, x, rate=48000):
    """A mono 32-bit float WAV (what soundfiler and libsndfile read)."""
    x = np.asarray(x, dtype="<f4")
    data = x.tobytes()
    fmt = (3).to_bytes(2, "little") + (1).to_bytes(2, "little") + int(rate).to_bytes(4, "little") + \
        int(rate * 4).to_bytes(4, "little") + (4).to_bytes(2, "little") + (32).to_bytes(2, "little")
    riff = b"WAVE" + b"fmt " + len(fmt).to_bytes(4, "little") + fmt + b"data" + len(data).to_bytes(4, "little") + data
    with open(path, "wb") as f:
        f.write(b"RIFF" + len(riff).to_bytes(4, "little") + riff)


def save(work, name, x, rate=48000):
    """write_wav into the folder WORK; returns the path."""
    path = os.path.join(work, name)
    write_wav(path, x, rate)
    return path


def impulses(at_ms, seconds, rate=48000):
    """Unit impulses at those times (ms) in a signal SECONDS long."""
    x = np.zeros(int(seconds * rate))
    for t in at_ms:
        x[int(t * rate / 1000)] = 1.0
    return x


def read_float_wav(path):
    """Reads the 32-bit float or 16/24/32-bit integer WAV that pd or niw wrote: (x, rate);
    x has shape (n,) for mono or (n, channels)."""
    d = open(path, "rb").read()
    assert d[:4] == b"RIFF" and d[8:12] == b"WAVE", path
    i, fmt, data = 12, None, None
    while i + 8 <= len(d):
        cid, size = d[i:i + 4], int.from_bytes(d[i + 4:i + 8], "little")
        if cid == b"fmt ":
            fmt = d[i + 8:i + 8 + size]
        elif cid == b"data":
            data = d[i + 8:i + 8 + size]
        i += 8 + size + (size & 1)
    tag = int.from_bytes(fmt[0:2], "little")
    ch = int.from_bytes(fmt[2:4], "little")
    rate = int.from_bytes(fmt[4:8], "little")
    bits = int.from_bytes(fmt[14:16], "little")
    if tag == 0xFFFE:
        tag = int.from_bytes(fmt[24:26], "little")
    if tag == 3:
        x = np.frombuffer(data, dtype="<f4" if bits == 32 else "<f8").astype(float)
    elif bits == 16:
        x = np.frombuffer(data, dtype="<i2").astype(float) / 32768.0
    elif bits == 24:
        b = np.frombuffer(data, dtype=np.uint8).reshape(-1, 3).astype(np.int32)
        v = b[:, 0] | (b[:, 1] << 8) | (b[:, 2] << 16)
        v = np.where(v >= 1 << 23, v - (1 << 24), v)
        x = v.astype(float) / float(1 << 23)
    else:
        x = np.frombuffer(data, dtype="<i4").astype(float) / float(1 << 31)
    if ch > 1:
        x = x[: len(x) // ch * ch].reshape(-1, ch)
    return x, rate


def run(work, chains, events=(), seconds=1.0, rate=48000, tag="run"):
    n = int(round(seconds * rate))
    m = Canvas("#N canvas 0 50 1200 800 12;")
    lb = m.obj(10, 10, "loadbang")
    tb = m.obj(10, 35, "t b b b")
    sf = m.obj(300, 90, "soundfiler")
    start = m.msg(10, 60, "\\; pdrun-start bang \\; pd dsp 1")
    m.wire(lb, 0, tb)
    m.wire(tb, 0, start)
    outs = {}
    for k, c in enumerate(chains):
        name = c["name"]
        arr_in, arr_out = f"{name}-in", f"{name}-out"
        m.obj(600, 10 + 25 * k, f"array define {arr_in} {n}")
        m.obj(900, 10 + 25 * k, f"array define {arr_out} {n}")
        rd = m.msg(300, 60, f"read {c['input']} {arr_in}")
        m.wire(tb, 2, rd)
        m.wire(rd, 0, sf)
        out_path = os.path.join(work, f"{tag}-{name}.wav")
        outs[name] = out_path
        parent = m
        x0 = 10 + 300 * k
        if c.get("block"):
            parent = Canvas(f"#N canvas 100 100 500 400 chain-{name} 0;")
            parent.obj(10, 10, f"block~ {c['block']}")
        p = parent
        rs = p.obj(x0 % 300 + 10, 100, "r pdrun-start")
        play = p.obj(x0 % 300 + 10, 130, f"tabplay~ {arr_in}")
        rr = p.obj(x0 % 300 + 150, 160, f"r {name}")
        boxes = [p.obj(x0 % 300 + 10, 190 + 30 * j, o) for j, o in enumerate(c["objects"])]
        rec = p.obj(x0 % 300 + 10, 190 + 30 * len(boxes), f"tabwrite~ {arr_out}")
        pr = p.obj(x0 % 300 + 150, 190 + 30 * len(boxes), f"print {name}")
        p.wire(rs, 0, play)
        p.wire(rs, 0, rec)
        p.chain(play, *boxes, rec)
        p.wire(rr, 0, boxes[0])
        for b, o in zip(boxes, c["objects"]):
            if o.startswith("niw/"):
                p.wire(b, 1, pr)
        if parent is not m:
            m.sub(x0, 300, f"chain-{name}", parent)
    # events: [delay MS] from the start, then the message
    rs = m.obj(10, 400, "r pdrun-start")
    for j, (ms, text) in enumerate(events):
        recv, _, msg = text.partition(" ")
        box = m.msg(10 + 200 * (j % 5), 480 + 60 * (j // 5), f"\\; {recv} {msg}")
        if ms < 0:
            m.wire(tb, 1, box)
        elif ms == 0:
            m.wire(rs, 0, box)
        else:
            d = m.obj(10 + 200 * (j % 5), 450 + 60 * (j // 5), f"delay {ms}")
            m.wire(rs, 0, d)
            m.wire(d, 0, box)
    # the end: every recording written, then quit
    end = m.obj(10, 700, f"delay {1000.0 * n / rate + 20}")
    m.wire(rs, 0, end)
    writes = [f"pdrun-write write -wave -bytes 4 {outs[c['name']]} {c['name']}-out" for c in chains]
    wmsg = m.msg(10, 730, "\\; " + " \\; ".join(writes + ["pd quit 0"]))
    wr = m.obj(400, 760, "r pdrun-write")
    sf2 = m.obj(400, 790, "soundfiler")
    m.wire(wr, 0, sf2)
    m.wire(end, 0, wmsg)
    path = os.path.join(work, f"{tag}.pd")
    with open(path, "w") as f:
        f.write(m.render())
    p = subprocess.run(["pd", "-nogui", "-batch", "-nosound", "-noprefs", "-stderr", "-r", str(rate), "-path",
                        os.path.join(TOP, "build", "pd"), "-open", path],
                       capture_output=True, text=True, timeout=120, cwd=work)
    res = {"console": p.stdout + p.stderr, "rc": p.returncode}
    for name, o in outs.items():
        res[name] = read_float_wav(o)[0] if os.path.exists(o) else None
    return res
