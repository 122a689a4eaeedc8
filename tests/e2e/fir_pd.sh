#!/usr/bin/env bash
# [niw/fir~] in the real pd (pd -batch at 48 kHz; tests/e2e/lib/pdrun.py), checked with
# numpy:
#   - `coeffs c0 c1 ...` and a plain list: the impulse response is the coefficients (as
#     32-bit floats, the precision Pd's messages carry), then zeros;
#   - `open FILE.wav`: the 15 taps `niw eq design --method fir` writes (the seed's 14th-
#     order FIR), and a long one (the fbe-lowdelay design, thousands of taps): the impulse
#     response is the file's samples (float32 WAV: exact to rounding, 1e-6 of the peak);
#   - new coefficients mid-stream keep the input's history: after the change the output
#     is the full input convolved with the new taps (numpy's convolution), not a restart;
#   - bad input (a missing, silent or stereo file, a text file, a list with a symbol, no
#     coefficients, all zeros): one error line each, the impulse response after them is
#     the one before;
#   - two instances are independent.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3

"$niw" sim tile --load 250 -o "$work/tile.wav" >/dev/null 2>&1
"$niw" eq design --ir "$work/tile.wav" --method fir -o "$work/fir15.wav" >/dev/null 2>&1
"$niw" eq design --ir "$work/tile.wav" -o "$work/long.wav" >/dev/null 2>&1
check "niw eq design wrote a 15-tap FIR and a long filter" test -s "$work/fir15.wav" -a -s "$work/long.wav"

NIW_TOP=$top "$py" - "$work" <<'EOF' || fails=$((fails + 1))
import os, re, sys
import numpy as np
import pdrun

work = sys.argv[1]
rate = 48000
from checks import check, done

wav = lambda name, x: pdrun.save(work, name, x, rate)  # noqa: E731
impulses = lambda at_ms, seconds: pdrun.impulses(at_ms, seconds, rate)  # noqa: E731

imp = wav("imp.wav", impulses([100], 0.3))
c = [0.5, 0.25, -0.125, 0.0625, 0.3]
f15, _ = pdrun.read_float_wav(f"{work}/fir15.wav")
longf, _ = pdrun.read_float_wav(f"{work}/long.wav")
r = pdrun.run(work, [
    {"name": "msg", "input": imp, "objects": ["niw/fir~"]},
    {"name": "list", "input": imp, "objects": ["niw/fir~"]},
    {"name": "file", "input": imp, "objects": ["niw/fir~"]},
    {"name": "long", "input": imp, "objects": ["niw/fir~"]},
    {"name": "arg", "input": imp, "objects": [f"niw/fir~ {work}/fir15.wav"]},
], events=[(-1, "msg coeffs " + " ".join(map(str, c))), (-1, "list " + " ".join(map(str, c))),
           (-1, f"file open {work}/fir15.wav"), (-1, f"long open {work}/long.wav"), (10, "long status")],
   seconds=0.3, tag="ir")
check("pd ran", r["rc"] == 0 and r["msg"] is not None)
want = np.zeros(200); want[:len(c)] = np.float32(c)
check("coeffs c0 c1 ...: the impulse response is the coefficients, then zeros",
      np.array_equal(r["msg"][4800:5000], want) and not np.any(r["msg"][:4800]))
check("a plain list: the same", np.array_equal(r["list"][4800:5000], want))
check(f"open fir15.wav (niw eq design --method fir, {len(f15)} taps): the impulse response is the file",
      len(f15) == 15 and np.max(np.abs(r["file"][4800:4800 + 15] - f15)) <= 1e-6 * np.max(np.abs(f15))
      and not np.any(r["file"][4815:6000]))
check("a file as the creation argument: the same", np.array_equal(r["arg"], r["file"]))
n = len(longf)
el = np.max(np.abs(r["long"][4800:4800 + n] - longf)) / np.max(np.abs(longf))
check(f"open long.wav ({n} taps): the impulse response is the file within 1e-6 of its peak ({el:.1e})",
      n > 500 and el < 1e-6)
check(f"status: taps {n}", f"long: taps {n}" in r["console"])

# new taps mid-stream: the history carries over
x = np.random.default_rng(2).standard_normal(int(0.2 * rate)).astype(np.float32) * 0.3
noise = wav("noise.wav", x)
a, b = [0.2, -0.4, 0.6, 0.1], list(np.float32(np.random.default_rng(3).standard_normal(40) * 0.2))
r = pdrun.run(work, [{"name": "swap", "input": noise, "objects": ["niw/fir~"]}],
              events=[(-1, "swap coeffs " + " ".join(map(str, a))), (100, "swap coeffs " + " ".join(f"{v:.9g}" for v in b))],
              seconds=0.2, tag="swap")
y = r["swap"]
s = 4800
ya, yb = np.convolve(x, np.float32(a))[:len(x)], np.convolve(x, np.float32(b))[:len(x)]
check(f"before the change the output is the input through the first taps (largest error {np.max(np.abs(y[:s] - ya[:s])):.1e})",
      np.max(np.abs(y[:s] - ya[:s])) < 1e-6)
check(f"after it, the input's whole past through the new taps, from the first sample (largest error "
      f"{np.max(np.abs(y[s:] - yb[s:])):.1e})", np.max(np.abs(y[s:] - yb[s:])) < 1e-6)

# bad input
wav("silent.wav", np.zeros(64))
with open(f"{work}/stereo.wav", "wb") as fw:  # a 2-channel float WAV
    d = np.zeros(128, dtype="<f4").tobytes()
    fmt = (3).to_bytes(2, "little") + (2).to_bytes(2, "little") + rate.to_bytes(4, "little") + \
        (rate * 8).to_bytes(4, "little") + (8).to_bytes(2, "little") + (32).to_bytes(2, "little")
    body = b"WAVEfmt " + len(fmt).to_bytes(4, "little") + fmt + b"data" + len(d).to_bytes(4, "little") + d
    fw.write(b"RIFF" + len(body).to_bytes(4, "little") + body)
open(f"{work}/notes.txt", "w").write("not a sound file\n")
imp2 = wav("imp2.wav", impulses([100, 300], 0.4))
badmsgs = [f"open {work}/missing.wav", f"open {work}/silent.wav", f"open {work}/stereo.wav", f"open {work}/notes.txt",
           "coeffs 1 x 2", "coeffs", "coeffs 0 0 0"]
r = pdrun.run(work, [
    {"name": "p", "input": imp2, "objects": ["niw/fir~"]},
    {"name": "q", "input": imp2, "objects": ["niw/fir~"]},
], events=[(-1, "p coeffs " + " ".join(map(str, c))), (-1, "q coeffs " + " ".join(map(str, c)))] +
          [(200, "p " + m) for m in badmsgs] + [(200, "q coeffs 1 -1")], seconds=0.4, tag="bad")
con = r["console"]
p1, p2 = r["p"][4800:4900], r["p"][14400:14500]
check("after the bad input the impulse response is the one before", np.array_equal(p1, p2) and np.array_equal(p1[:5], np.float32(c)))
for pat in [r"open .*missing.wav: no such file .*; keeping the previous filter",
            r"open: .*silent.wav: the impulse response is silent .*; keeping the previous filter",
            r"open: .*stereo.wav: 2 channels; an impulse response is mono; keeping the previous filter",
            r"open: .*notes.txt: .*; keeping the previous filter",
            r"coeffs: coefficient 2 'x' is not a number", r"coeffs: no coefficients",
            r"coeffs: every coefficient is 0"]:
    check(f"one error line: {pat}", len(re.findall("error: niw/fir~: " + pat, con)) == 1)
check(f"exactly {len(badmsgs)} error lines", con.count("error:") == len(badmsgs))
q2 = r["q"][14400:14500]
check("the second instance took its own new taps", q2[0] == 1 and q2[1] == -1 and not np.any(q2[2:]))
done()
EOF
echo "fir_pd: $fails failed"
[ "$fails" -eq 0 ]
