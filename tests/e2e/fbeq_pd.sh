#!/usr/bin/env bash
# [niw/fbeq~] in the real pd (pd -batch at 48 kHz, sample-exact; tests/e2e/lib/pdrun.py
# plays WAVs through the object and records it with [tabwrite~]), its response checked
# with numpy against what it must be:
#   - the linear-phase bank's measured magnitude equals the Löllmann-Vary formula of
#     niw/eq/filterbank.hpp computed here independently (taps = Hann prototype x GDFT of
#     the gains, every delay an allpass), within 0.01 dB over 20 Hz-20 kHz: float32
#     filtering is ~1e-5 dB off; +6 dB in band 8 shows as +6 dB at its centre (the Hann
#     prototype of span 2 interpolates the gains exactly at the centres) and 0 dB at the
#     others, within the same 0.01 dB; every band +6 dB gives a flat +6 dB;
#   - low delay: the impulse response of `bands 64, warp band, lowdelay 1` with the gains
#     `niw eq design --gains` fitted to the simulated tile equals the design's own
#     FILTER.wav (the core's response) to 1e-4 of its peak (the gains pass through Pd's
#     32-bit floats as dB), and corrects the tile to within +-1.5 dB over 20-800 Hz;
#   - `table FILE` + `load N` gives the gains interpolated in dB between the table's loads
#     (the same output as the interpolated gains sent directly); `preset` the same for a
#     user preset table; a load change below 0.05 dB in every band makes no new taps;
#   - a gain change ramps: the output's largest sample-to-sample step during the change
#     stays within that of the two steady filters (no click);
#   - the same output for blocks of 1, 64 and 1024 ([block~]);
#   - bad input (a gains list of the wrong length, |warp| >= 1, bands out of range, a
#     missing or malformed table, load without a table, preset with the wrong count):
#     one error line each, and the impulse response after them is the one before;
#   - two instances are independent.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3

"$niw" sim tile --load 500 -o "$work/tile500.wav" >/dev/null 2>&1
"$niw" eq design --ir "$work/tile500.wav" --bands 64 --warp band --gains "$work/gains500.csv" -o "$work/filter500.wav" >"$work/design.txt" 2>&1
check "niw eq design (fbe-lowdelay, 64 bands) wrote the gains and the filter" test -s "$work/gains500.csv" -a -s "$work/filter500.wav"

NIW_TOP=$top "$py" - "$work" <<'EOF' || fails=$((fails + 1))
import os, re, sys
import numpy as np
import pdrun

work = sys.argv[1]
rate = 48000
from checks import check, done

wav = lambda name, x: pdrun.save(work, name, x, rate)  # noqa: E731
impulses = lambda at_ms, seconds: pdrun.impulses(at_ms, seconds, rate)  # noqa: E731

def bark(r):
    return 1.0674 * np.sqrt(2 / np.pi * np.arctan(0.06583 * r / 1000)) - 0.1916

def unwarp(wt, lam):
    return wt + 2 * np.arctan2(-lam * np.sin(wt), 1 + lam * np.cos(wt))

def formula_response(gains_db, lam, f):
    """The linear-phase bank of niw/eq/filterbank.hpp, from its documented formula."""
    K = len(gains_db); M = 2 * (K - 1); H = M
    m = np.arange(-H, H + 1)
    proto = 0.5 + 0.5 * np.cos(np.pi * m / H)
    c = np.array([1.0 if i in (0, K - 1) else 2.0 for i in range(K)])
    W = 10 ** (np.asarray(gains_db) / 20)
    taps = proto * ((W * c) @ np.cos(2 * np.pi * np.outer(np.arange(K), m) / M) / M)
    z = np.exp(-2j * np.pi * np.asarray(f) / rate)
    D = (z - lam) / (1 - lam * z)
    return np.array([np.sum(taps * d ** np.arange(len(taps))) for d in D])

def response(y, f):
    n = np.arange(len(y))
    return np.array([np.sum(y * np.exp(-2j * np.pi * f0 / rate * n)) for f0 in f])

def db(v):
    return 20 * np.log10(np.abs(v))

def gains_msg(g):
    return "gains " + " ".join(f"{v:.6f}" for v in g)

# ---- 1. linear phase, Bark warp (the default): the formula, +6 dB in band 8, all +6 dB
K = 32
lam = bark(rate)
one = [0.0] * K; one[8] = 6.0
allsix = [6.0] * K
imp = wav("imp.wav", impulses([100], 0.6))
r = pdrun.run(work, [
    {"name": "one", "input": imp, "objects": ["niw/fbeq~"]},
    {"name": "all", "input": imp, "objects": ["niw/fbeq~ 32 bark 0"]},
], events=[(-1, "one " + gains_msg(one)), (-1, "all " + gains_msg(allsix))], seconds=0.6, tag="formula")
check("pd ran the formula patch", r["rc"] == 0 and r["one"] is not None)
f = np.geomspace(20, 20000, 240)
y1 = r["one"][4800:]
err = np.max(np.abs(db(response(y1, f)) - db(formula_response(one, lam, f))))
check(f"+6 dB in band 8: the measured response is the formula's within 0.01 dB over 20 Hz-20 kHz (largest {err:.5f} dB)",
      err < 0.01)
centres = unwarp(np.pi * np.arange(K) / (K - 1), lam) * rate / (2 * np.pi)
at = db(response(y1, centres[1:-1]))  # DC and Nyquist ends excluded from the DFT sum
want = np.array(one[1:-1])
check(f"band 8's centre ({centres[8]:.0f} Hz) at +6 dB, the other centres at 0 dB, within 0.01 dB "
      f"(band 8 {at[7]:+.4f} dB, largest error {np.max(np.abs(at - want)):.5f} dB)", np.max(np.abs(at - want)) < 0.01)
ya = db(response(r["all"][4800:], f))
check(f"every band +6 dB: flat +6 dB within 0.01 dB ({ya.min():.4f} to {ya.max():.4f})", np.max(np.abs(ya - 6.0)) < 0.01)

# ---- 2. low delay against the core's own design (niw eq design's FILTER.wav)
design_gains = [float(l.split(",")[2]) for l in open(f"{work}/gains500.csv").read().split("\n")[1:] if l]
gd = [20 * np.log10(g) for g in design_gains]
filt, _ = pdrun.read_float_wav(f"{work}/filter500.wav")
imp2 = wav("imp2.wav", impulses([100], 0.4))
r = pdrun.run(work, [{"name": "ld", "input": imp2, "objects": ["niw/fbeq~ 64 band 1"]}],
              events=[(-1, "ld " + gains_msg(gd))], seconds=0.4, tag="lowdelay")
y = r["ld"][4800:]
n = min(len(y), len(filt))
e = np.max(np.abs(y[:n] - filt[:n])) / np.max(np.abs(filt))
check(f"64 bands, warp band, low delay, the design's gains: the impulse response is niw eq design's FILTER.wav "
      f"within 1e-4 of its peak (largest {e:.2e})", e < 1e-4)
tile, _ = pdrun.read_float_wav(f"{work}/tile500.wav")
fb = np.geomspace(20, 800, 200)
corr = db(response(tile, fb) * response(y, fb))
dev = (corr.max() - corr.min()) / 2
check(f"the tile at 500 N through [niw/fbeq~]: within +-1.5 dB over 20-800 Hz (+-{dev:.2f} dB)", dev <= 1.5)

# ---- 3. tables: load and presets, the load step threshold
lo = [0.0] * K; hi = [0.0] * K; hi[8] = 12.0; hi[20] = -6.0
with open(f"{work}/loads.csv", "w") as t:
    t.write("# a load table\nload_n," + ",".join(f"db_{i}" for i in range(K)) + "\n")
    t.write("0," + ",".join(map(str, lo)) + "\n1000," + ",".join(map(str, hi)) + "\n")
with open(f"{work}/presets.csv", "w") as t:
    t.write("mass_kg,area_m2," + ",".join(f"db_{i}" for i in range(K)) + "\n")
    t.write("50,0.02," + ",".join(map(str, lo)) + "\n90,0.03," + ",".join(map(str, hi)) + "\n")
mid = [(a + b) / 2 for a, b in zip(lo, hi)]
r = pdrun.run(work, [
    {"name": "direct", "input": imp, "objects": ["niw/fbeq~"]},
    {"name": "byload", "input": imp, "objects": ["niw/fbeq~"]},
    {"name": "bypreset", "input": imp, "objects": ["niw/fbeq~"]},
    {"name": "exact", "input": imp, "objects": ["niw/fbeq~"]},
], events=[(-1, "direct " + gains_msg(mid)), (-1, "byload table loads.csv"), (-1, "byload load 500"),
           (-1, "byload load 500.5"), (-1, "bypreset table presets.csv"), (-1, "bypreset preset 70 0.025"),
           (-1, "exact table presets.csv"), (-1, "exact preset 90 0.03"), (50, "byload status")],
           seconds=0.6, tag="tables")
con = r["console"]
check("the load table was read (2 loads, 0-1000 N, 32 bands)", "loads.csv: 2 loads, 0-1000 N, 32 bands" in con)
check("the preset table was read (2 presets by mass_kg,area_m2)", "presets.csv: 2 presets by mass_kg,area_m2, 32 bands" in con)
d, bl, bp, ex = (r[k][4800:] for k in ("direct", "byload", "bypreset", "exact"))
check(f"load 500 between loads 0 and 1000: the gains halfway in dB (largest difference {np.max(np.abs(bl - d)):.2e})",
      np.max(np.abs(bl - d)) < 1e-6)
check(f"a user halfway between two presets gets the mean preset in dB (largest difference {np.max(np.abs(bp - d)):.2e})",
      np.max(np.abs(bp - d)) < 1e-6)
eh = np.max(np.abs(db(response(ex, centres[1:-1])) - np.array(hi[1:-1])))
check(f"a user matching a preset gets that preset (centres within 0.01 dB: {eh:.5f})", eh < 0.01)
check("load 500.5 changed every band by under 0.05 dB: no new taps (loadupdates 1)", "byload: loadupdates 1" in con)
check("status reports the load", "byload: load 500.5" in con)

# ---- 4. no clicks: a 0 -> +12 dB change in band 8 on a 1 kHz-ish tone during the ramp
tone = 0.5 * np.sin(2 * np.pi * centres[8] / rate * np.arange(int(0.5 * rate)))
sig = wav("tone.wav", tone)
r = pdrun.run(work, [{"name": "ramp", "input": sig, "objects": ["niw/fbeq~"]}],
              events=[(200, "ramp " + gains_msg([12.0 if i == 8 else 0.0 for i in range(K)]))], seconds=0.5, tag="ramp")
y = r["ramp"]
before, during, after = y[4800:9600], y[9600:11520], y[12000:24000]
step = lambda v: np.max(np.abs(np.diff(v)))
check(f"the change ramps: the largest step during it ({step(during):.4f}) is within the steady filters' "
      f"({step(before):.4f} before, {step(after):.4f} after)", step(during) <= max(step(before), step(after)) * 1.001)
rise = np.max(np.abs(after)) / np.max(np.abs(before))
check(f"and the tone ends 12 dB louder ({20 * np.log10(rise):.2f} dB)", abs(20 * np.log10(rise) - 12) < 0.05)

# ---- 5. block sizes 1, 64, 1024: a noise input, gains set before DSP and changed at 64 ms
noise = wav("noise.wav", np.random.default_rng(1).standard_normal(int(0.3 * rate)) * 0.3)
ev = []
for b in ("b1", "b64", "b1024"):
    ev += [(-1, f"{b} lowdelay 1"), (-1, f"{b} " + gains_msg(one)), (64, f"{b} " + gains_msg(hi))]
r = pdrun.run(work, [
    {"name": "b1", "input": noise, "objects": ["niw/fbeq~"], "block": 1},
    {"name": "b64", "input": noise, "objects": ["niw/fbeq~"]},
    {"name": "b1024", "input": noise, "objects": ["niw/fbeq~"], "block": 1024},
], events=ev, seconds=0.3, tag="blocks")
d1 = np.max(np.abs(r["b1"] - r["b64"])); d2 = np.max(np.abs(r["b1024"] - r["b64"]))
check(f"blocks of 1, 64 and 1024 give the same output, a gain change included (largest differences {d1:.1e}, {d2:.1e})",
      d1 == 0 and d2 == 0 and np.max(np.abs(r["b64"])) > 0.1)

# ---- 6. bad input: error lines, the filter as it was; two instances independent
with open(f"{work}/bad.csv", "w") as t:
    t.write("load_n,db_0,db_1\n0,1,2\n100,1\n")
imp3 = wav("imp3.wav", impulses([100, 400], 0.7))
badmsgs = ["gains 1 2 3", "warp 1.5", "warp -1", "warp fast", "bands 1", "bands 300", "lowdelay 2", "load 100",
           "table missing.csv", "table bad.csv", "preset 1 2", "order -1"]
r = pdrun.run(work, [
    {"name": "a", "input": imp3, "objects": ["niw/fbeq~"]},
    {"name": "b", "input": imp3, "objects": ["niw/fbeq~"]},
], events=[(-1, "a " + gains_msg(one)), (-1, "b " + gains_msg(one))] + [(250, "a " + m) for m in badmsgs] +
          [(250, "b " + gains_msg(hi))], seconds=0.7, tag="bad")
con = r["console"]
a1, a2 = r["a"][4800:4800 + 12000], r["a"][19200:19200 + 12000]
check(f"after {len(badmsgs)} bad messages the impulse response is the one before (largest difference "
      f"{np.max(np.abs(a1 - a2)):.1e})", np.max(np.abs(a1 - a2)) < 1e-7 and np.max(np.abs(a1)) > 0.1)
for pat in [r"gains: expected 32 gains in dB .*got 3; keeping the previous gains",
            r"warp 1.5: \|warp\| must be below 1 .*keeping warp 0.766", r"warp -1: \|warp\| must be below 1",
            r"warp 'fast': bark, band or a number", r"bands '1': a whole number 2..257; keeping 32 bands",
            r"bands '300'", r"lowdelay '2': 0 \(linear phase\) or 1", r"load: no load table yet",
            r"table missing.csv: no such file", r"bad.csv:3: 2 fields, the header has 3; keeping the previous table",
            r"preset: no preset table yet", r"order '-1'"]:
    check(f"one error line: {pat}", len(re.findall("error: niw/fbeq~: .*" + pat, con)) == 1)
check(f"exactly {len(badmsgs)} error lines", con.count("error:") == len(badmsgs))
b2 = r["b"][19200:19200 + 12000]
check("the second instance took its own new gains (its response differs from the first's)", np.max(np.abs(b2 - a2)) > 0.01)
eb = np.max(np.abs(db(response(b2, centres[1:-1])) - np.array(hi[1:-1])))
check(f"and they are its gains at the band centres within 0.01 dB ({eb:.5f})", eb < 0.01)
done()
EOF
echo "fbeq_pd: $fails failed"
[ "$fails" -eq 0 ]
