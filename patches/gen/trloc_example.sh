#!/usr/bin/env bash
# Writes help/trloc-example/: the small footprint library and walk that trloc~-help.pd
# plays, so that [niw/trloc~] can be tried with nothing but the deken package. From the
# simulated 12 cm slab of `niw sim pavement` (the seed's: 8 accelerometers, the 6 x 4
# tiles of 0.625 x 0.5 m, 8 kHz):
#   - footprints.csv and corner_R_C.wav: a tap at each of the 35 corners, cut to 0.05 s
#     before the tap and 0.2 s after it (enough for the windows Pd's rates give);
#   - walk.wav: 10 steps of 0.5 m towards the boundary (`--script towards`), from 1 m
#     behind line 6 to a step beyond line 1;
#   - walk-truth.csv: its steps, t,x,y,inside,row,col,line,level (a step outside belongs
#     to the nearest edge tile; the levels of docs/pavement.md, 3 3 2 2 1 1 for lines 1-6).
# 16-bit WAVs, samples in g times 3 (the loudest tap at 0.8 of full scale). Deterministic:
# the same niw gives the same bytes. A smaller area (3 x 3 tiles) was tried: a walk
# towards it spends most of its steps outside, where only half land on the nearest edge
# line. Run from the top after `make cli`:   patches/gen/trloc_example.sh
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
niw=$top/build/bin/niw
out=$top/help/trloc-example
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
"$niw" sim pavement --library "$tmp/lib" --rate 8000 --seed 1 >/dev/null
"$niw" sim pavement --script towards --steps 10 --step-length 0.5 --rate 8000 --seed 2 \
  -o "$tmp/walk.wav" --truth "$tmp/truth.csv" >/dev/null
rm -rf "$out"
mkdir -p "$out"
/usr/bin/python3 - "$tmp" "$out" <<'PY'
import csv, sys, wave, warnings
import numpy as np
import scipy.io.wavfile as wavfile
warnings.simplefilter("ignore", wavfile.WavFileWarning)  # the simulator's chunks scipy does not know
tmp, out = sys.argv[1], sys.argv[2]
GAIN, TAP_AT, BEFORE, AFTER = 3.0, 0.2, 0.05, 0.2  # the simulator's taps are 0.2 s in
LEVELS = [3, 3, 2, 2, 1, 1]

def write16(path, rate, x):
    pcm = np.clip(np.round(x * GAIN * 32767.0), -32768, 32767).astype("<i2")
    with wave.open(path, "wb") as w:
        w.setnchannels(x.shape[1]); w.setsampwidth(2); w.setframerate(rate); w.writeframes(pcm.tobytes())

with open(out + "/footprints.csv", "w") as f:
    f.write("file,row,col,x,y\n")
    for r in csv.DictReader(open(tmp + "/lib/footprints.csv")):
        rate, x = wavfile.read(tmp + "/lib/" + r["file"])
        write16(out + "/" + r["file"], rate, x[round((TAP_AT - BEFORE) * rate):round((TAP_AT + AFTER) * rate)])
        f.write("%s,%s,%s,%s,%s\n" % (r["file"], r["row"], r["col"], r["x"], r["y"]))
rate, x = wavfile.read(tmp + "/walk.wav")
write16(out + "/walk.wav", rate, x)
with open(out + "/walk-truth.csv", "w") as f:
    f.write("t,x,y,inside,row,col,line,level\n")
    for s in csv.DictReader(open(tmp + "/truth.csv")):
        f.write("%s,%s,%s,%s,%s,%s,%s,%d\n" % (s["t"], s["x"], s["y"], s["inside"], s["row"], s["col"], s["line"],
                                             LEVELS[int(s["line"]) - 1]))
PY
echo "trloc example: $(ls "$out" | wc -l) files, $(du -sh "$out" | cut -f1) in $out"
