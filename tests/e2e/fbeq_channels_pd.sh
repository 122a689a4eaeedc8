#!/usr/bin/env bash
# [niw/fbeq~ -channels 36 64 band 1] in the real pd (pd -batch at 48 kHz, 64-sample
# blocks) beside 36 single-channel [niw/fbeq~ 64 band 1], the same input (a different
# noise per channel) into both and the same messages:
#   - each channel of the one object gives its single object's output to 1e-6, through
#     the load table (`load L1 .. L36`, a different load per channel, then loads that move
#     while gains ramp), a per-channel `channel C gains ...` and `channel C load N`, gains
#     for all (`gains ...`) and a change of structure (`lowdelay 0`);
#   - the load table is read once and reported in one line; status gives the per-channel
#     figures as lists;
#   - `design IR.wav` on [niw/fbeq~] (no arguments: the size chosen) picks what
#     `niw eq design` picks for that IR and flattens the tile as well; on
#     [niw/fbeq~ 64 band 1] the given bands and warp stay; with DSP running (real-time
#     pd) the design runs on a worker thread and takes over when done, audio going on;
#   - bad input (a channel out of range, a load list of the wrong length, a per-channel
#     structure message, -channels out of range at creation): one error line each, the
#     outputs unchanged.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3
cp "$top/patches/tables/tile-loads.csv" "$work/"
"$niw" sim tile --load 500 -o "$work/tile500.wav"
"$niw" eq design --ir "$work/tile500.wav" -o "$work/f500.wav" > "$work/design.txt"

NIW_TOP=$top "$py" - "$work" <<'EOF2' || fails=$((fails + 1))
import os, re, subprocess, sys
import numpy as np
import pdrun
from pdpatch import Canvas
from checks import check, done

work = sys.argv[1]
rate, C, seconds = 48000, 36, 0.6
n = int(seconds * rate)
rng = np.random.default_rng(7)
for c in range(C):
    pdrun.save(work, f"in{c}.wav", 0.2 * rng.standard_normal(n))

m = Canvas("#N canvas 0 50 1200 800 10;")
lb = m.obj(10, 10, "loadbang")
tb = m.obj(10, 30, "t b b b")
sf = m.obj(200, 70, "soundfiler")
m.wire(lb, 0, tb)
m.wire(tb, 0, m.msg(10, 50, "\\; start bang \\; pd dsp 1"))
rs = m.obj(10, 90, "r start")
multi = m.obj(10, 400, "niw/fbeq~ -channels 36 64 band 1")
rm = m.obj(10, 370, "r multi")
m.wire(rm, 0, multi)
pm = m.obj(600, 430, "print multi")
m.wire(multi, C, pm)
for c in range(C):
    m.obj(400, 10 + 12 * c, f"array define in{c} {n}")
    m.obj(600, 10 + 12 * c, f"array define m{c} {n}")
    m.obj(800, 10 + 12 * c, f"array define s{c} {n}")
    rd = m.msg(200, 50, f"read {work}/in{c}.wav in{c}")
    m.wire(tb, 2, rd)
    m.wire(rd, 0, sf)
    play = m.obj(10 + 30 * c, 120 + 5 * c, f"tabplay~ in{c}")
    m.wire(rs, 0, play)
    single = m.obj(10 + 30 * c, 500 + 5 * c, "niw/fbeq~ 64 band 1")
    rsg = m.obj(10 + 30 * c, 480 + 5 * c, f"r single{c}")
    m.wire(rsg, 0, single)
    m.wire(play, 0, multi, c)
    m.wire(play, 0, single, 0)
    wm = m.obj(10 + 30 * c, 600 + 5 * c, f"tabwrite~ m{c}")
    ws = m.obj(10 + 30 * c, 700 + 5 * c, f"tabwrite~ s{c}")
    m.wire(multi, c, wm)
    m.wire(single, 0, ws)
    m.wire(rs, 0, wm)
    m.wire(rs, 0, ws)

loads0 = [float(v) for v in rng.uniform(0, 1000, C).round(1)]
loads1 = [float(v) for v in rng.uniform(0, 1000, C).round(1)]
g5 = " ".join(f"{v:.2f}" for v in rng.uniform(-6, 6, 64))
gall = " ".join(f"{v:.2f}" for v in rng.uniform(-3, 3, 64))
events = [(-1, "multi table tile-loads.csv"), (-1, "multi load " + " ".join(map(str, loads0)))]
for c in range(C):
    events += [(-1, f"single{c} table tile-loads.csv"), (-1, f"single{c} load {loads0[c]}")]
# while ramping: new loads every 5 ms for 50 ms (ramps restart mid-ramp)
for j in range(10):
    lj = [a + (b - a) * (j + 1) / 10 for a, b in zip(loads0, loads1)]
    events.append((100 + 5 * j, "multi load " + " ".join(f"{v:.3f}" for v in lj)))
    events += [(100 + 5 * j, f"single{c} load {lj[c]:.3f}") for c in range(C)]
events += [(200, f"multi channel 5 gains {g5}"), (200, f"single4 gains {g5}"),
           (230, "multi channel 9 load 1234"), (230, "single8 load 1234"),
           (260, "multi channel 0 gains 1"), (260, "multi channel 37 load 3"), (260, "multi load 1 2 3"),
           (260, "multi channel 2 bands 32"), (260, "multi status"),
           (300, f"multi gains {gall}")] + [(300, f"single{c} gains {gall}") for c in range(C)]
events += [(400, "multi lowdelay 0")] + [(400, f"single{c} lowdelay 0") for c in range(C)]
rs2 = m.obj(10, 800, "r start")
for j, (ms, text) in enumerate(events):
    recv, _, msg = text.partition(" ")
    box = m.msg(1000, 10 + 3 * j, f"\\; {recv} {msg}")
    if ms < 0:
        m.wire(tb, 1, box)
    else:
        d = m.obj(1000, 10 + 3 * j, f"delay {ms}")
        m.wire(rs2, 0, d)
        m.wire(d, 0, box)
end = m.obj(10, 900, f"delay {1000.0 * seconds + 20}")
m.wire(rs2, 0, end)
writes = [f"w write -wave -bytes 4 {work}/{a}{c}.wav {a}{c}" for c in range(C) for a in "ms"]
m.wire(end, 0, m.msg(10, 930, "\\; " + " \\; ".join(writes + ["pd quit 0"])))
m.wire(m.obj(300, 960, "r w"), 0, m.obj(300, 990, "soundfiler"))
# creation errors
m.obj(700, 900, "niw/fbeq~ -channels 0 64 band 1")
m.obj(700, 930, "niw/fbeq~ -channels 200")
with open(f"{work}/channels.pd", "w") as f:
    f.write(m.render())
p = subprocess.run(["pd", "-nogui", "-batch", "-nosound", "-noprefs", "-stderr", "-r", str(rate), "-path",
                    os.path.join(os.environ["NIW_TOP"], "build", "pd"), "-open", f"{work}/channels.pd"],
                   capture_output=True, text=True, timeout=300, cwd=work)
con = p.stdout + p.stderr
check(f"pd ran the patch (rc {p.returncode})", p.returncode == 0)
ys = {}
for a in "ms":
    ys[a] = np.array([pdrun.read_float_wav(f"{work}/{a}{c}.wav")[0] for c in range(C)])
worst = np.max(np.abs(ys["m"] - ys["s"]))
check(f"every channel equals its single object to 1e-6 (largest difference {worst:.2e})", worst <= 1e-6)
check("the output is not silent", np.min(np.max(np.abs(ys["m"]), axis=1)) > 0.05)
table_lines = [l for l in con.splitlines() if "tile-loads.csv:" in l]
check(f"the table was read and reported once ({len(table_lines) - C} line(s) from the multichannel object)",
      sum(1 for l in table_lines) == C + 1)
for what, pat in [("channel 0", r"channel '0 gains 1': expects C MESSAGE"), ("channel 37", r"channel '37 load 3'"),
                  ("a load list of 3", r"load '1 2 3': newtons, one for every channel or 36"),
                  ("a per-channel bands", r"channel 2 bands: only gains, load, preset and design are per channel"),
                  ("-channels 0", r"-channels '0': a whole number 1..128"),
                  ("-channels 200", r"-channels '200': a whole number 1..128")]:
    check(f"bad input: {what} gives its line", re.search(pat, con) is not None)
ups = re.search(r"multi: loadupdates((?: \d+){36})", con)
check("status: loadupdates as a list of 36", ups is not None)
if ups:
    u = [int(v) for v in ups.group(1).split()]
    moved = [c for c in range(C) if abs(loads1[c] - loads0[c]) > 50]
    check(f"every channel whose load moved by over 50 N made new taps as it moved ({len(moved)} channels, "
          f"{min(u[c] for c in moved)}..{max(u[c] for c in moved)} updates)", min(u[c] for c in moved) >= 3)
check("status: one gains line per channel", len(re.findall(r"multi: gains \d+ ", con)) == C)

# ---- design IR.wav
cli = open(f"{work}/design.txt").read()
want = re.search(r"^method: fbe-lowdelay \((\d+) bands, warp ([0-9.]+)", cli, re.M)
imp = pdrun.save(work, "imp.wav", pdrun.impulses([100], 0.6, rate))  # after the 20 ms ramp
r = pdrun.run(work, [{"name": "auto", "input": imp, "objects": ["niw/fbeq~"]},
                     {"name": "fixed", "input": imp, "objects": ["niw/fbeq~ 64 band 1"]}],
              events=[(-1, "auto lowdelay 1"), (-1, "auto design tile500.wav"), (-1, "fixed design tile500.wav"),
                      (-1, "auto status"), (-1, "fixed status"), (-1, "fixed design nothing.wav")], seconds=0.6, tag="design")
con = r["console"]
got = re.search(r"auto: bands (\d+)", con)
check(f"design on [niw/fbeq~]: the bands niw eq design chose ({want.group(1) if want else '?'}; "
      f"the object: {got.group(1) if got else '?'})", want is not None and got is not None and got.group(1) == want.group(1))
check("design says what it chose and why", re.search(r"design tile500.wav: chose \d+ bands, warp [0-9.]+, low-delay order \d+: the cheapest", con) is not None)
check("design on [niw/fbeq~ 64 band 1]: its 64 bands stay", "fixed: bands 64" in con)
check("design with a missing file: one line", re.search(r"design nothing.wav: no such file", con) is not None)
tile, _ = pdrun.read_float_wav(f"{work}/tile500.wav")
def response(x, f):
    n = 1 << 17
    X = np.fft.rfft(x, n)
    return np.interp(f, np.arange(n // 2 + 1) * rate / n, np.abs(X))
fb = np.geomspace(20, 800, 200)
for name in ("auto", "fixed"):
    y = r[name][int(0.1 * rate):]
    corr = 20 * np.log10(response(tile, fb) * response(y, fb))
    dev = (corr.max() - corr.min()) / 2
    check(f"{name}: the designed gains flatten the tile at 500 N within +-1.5 dB over 20-800 Hz (+-{dev:.2f} dB)", dev <= 1.5)

# with DSP on, in real time: the design on a worker thread, applied when done
m = Canvas("#N canvas 0 50 600 400 10;")
lb = m.obj(10, 10, "loadbang")
m.wire(lb, 0, m.msg(10, 30, "\\; pd dsp 1"))
d1 = m.obj(10, 60, "delay 200")
m.wire(lb, 0, d1)
m.wire(d1, 0, m.msg(10, 80, "\\; rt lowdelay 1 \\; rt design tile500.wav \\; rt design tile500.wav"))
d2 = m.obj(200, 60, "delay 3000")
m.wire(lb, 0, d2)
m.wire(d2, 0, m.msg(200, 80, "\\; rt status \\; pd quit"))
nz = m.obj(10, 120, "noise~")
rt = m.obj(10, 150, "niw/fbeq~")
m.wire(m.obj(100, 120, "r rt"), 0, rt)
m.wire(nz, 0, rt)
m.wire(rt, 1, m.obj(100, 180, "print rt"))
env = m.obj(10, 180, "env~ 4096")
m.wire(rt, 0, env)
m.wire(env, 0, m.obj(10, 210, "print level"))
with open(f"{work}/realtime.pd", "w") as f:
    f.write(m.render())
p = subprocess.run(["pd", "-nogui", "-nosound", "-noprefs", "-stderr", "-r", str(rate), "-path",
                    os.path.join(os.environ["NIW_TOP"], "build", "pd"), "-open", f"{work}/realtime.pd"],
                   capture_output=True, text=True, timeout=60, cwd=work)
con = p.stdout + p.stderr
levels = [float(v) for v in re.findall(r"level: ([0-9.]+)", con)]
check("with DSP on: a second design while the first runs is refused with its line",
      "design tile500.wav: the design of tile500.wav is still running" in con)
got = re.search(r"rt: bands (\d+)", con)
check(f"with DSP on: the design ran on its thread and took over (bands {got.group(1) if got else '?'}, "
      f"niw eq design: {want.group(1) if want else '?'})", got is not None and want is not None and got.group(1) == want.group(1))
check(f"with DSP on: the audio went on throughout ({len(levels)} level readings, none silent)",
      len(levels) > 20 and min(levels) > 40)
done()
EOF2
echo "fbeq_channels_pd: $fails failed"
[ "$fails" -eq 0 ]
