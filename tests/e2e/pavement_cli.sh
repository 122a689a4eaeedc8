#!/usr/bin/env bash
# `niw sim pavement` and `niw locate` as a user meets them (docs/formats.md: the pavement
# and the command line): --help; a simulated footprint library and a mixed walk (towards the boundary,
# along it, random; 120 steps, 8 channels, sensor noise 1e-3 m/s^2); the same seed gives
# the same bytes; the CSV; the issue's targets checked from the CSV against the truth:
#   inside the area: line exact >= 90%, within one line 100%, tile exact >= 80%
#   outside the area (beside, behind, beyond): the nearest edge line >= 90% (the issue:
#     "mapped to the nearest edge line"), within 0.5 m of the area >= 88%, and every step
#     beyond the boundary at the highest level
#   recall >= 98% and no false steps; nothing in digital silence or in noise
# and one-line errors for bad libraries and recordings. Measured (library seed 1, walk
# seeds 2-7, 120 steps each): inside line exact 92-100%, within one line 100%, tile exact
# 84-95%; outside the nearest edge line 84-95% (seed 2: 94.9%; 0.5-1 m beside the area
# is the hard part: 58-92%), within 0.5 m 89-97%, beyond the boundary 100%; recall 100%,
# false steps 0.
# Also: a walk at another rate than the library's (the library resampled); the calibration
# cache (docs/cli.md): every run here shares one cache folder, so each library calibrates
# once; a second run takes the calibration from the cache and writes the same CSV, a
# changed WAV misses it, a corrupt entry is ignored with a note, --no-cache bypasses it.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3
export XDG_CACHE_HOME=$work/cache

# --- help --------------------------------------------------------------------------------
"$niw" locate --help >"$work/help.txt" 2>&1
check "locate --help exits 0" test $? -eq 0
check "locate --help shows usage" grep -q "^usage: niw locate --footprints DIR" "$work/help.txt"
for opt in --footprints -o --estimator --truth --band --max-lag --window --levels; do
  check "locate --help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done
"$niw" sim pavement --help >"$work/help-sim.txt" 2>&1
check "sim pavement --help exits 0" test $? -eq 0
for opt in --library -o --truth --script --steps --seed --noise --rate; do
  check "sim pavement --help describes $opt" grep -q -- "^  $opt " "$work/help-sim.txt"
done
check "niw --help lists locate and sim pavement" sh -c "'$niw' --help | grep -q '^  niw locate ' && '$niw' --help | grep -q '^  niw sim pavement '"

# --- the simulator: library and walk, reproducible ----------------------------------------
"$niw" sim pavement --library "$work/lib" --seed 1 2>"$work/sim.txt"
check "library written" test -f "$work/lib/footprints.csv"
check "library: header and 35 corners" sh -c "head -1 '$work/lib/footprints.csv' | grep -qx 'file,row,col,x,y' && test \$(tail -n +2 '$work/lib/footprints.csv' | wc -l) -eq 35"
"$niw" sim pavement --library "$work/lib2" --seed 1 2>/dev/null
check "library: same seed, same bytes" diff -r "$work/lib" "$work/lib2"
"$niw" sim pavement -o "$work/walk.wav" --truth "$work/truth.csv" --seed 2 --steps 120 2>>"$work/sim.txt"
check "walk written" test -s "$work/walk.wav"
"$niw" sim pavement -o "$work/walk2.wav" --truth "$work/truth2.csv" --seed 2 --steps 120 2>/dev/null
check "walk: same seed, same bytes" sh -c "cmp -s '$work/walk.wav' '$work/walk2.wav' && cmp -s '$work/truth.csv' '$work/truth2.csv'"
"$niw" sim pavement -o "$work/walk3.wav" --seed 3 --steps 120 2>/dev/null
check "walk: another seed, other bytes" sh -c "! cmp -s '$work/walk.wav' '$work/walk3.wav'"
check "walk: 8 channels at 8000 Hz" $py -c "
import scipy.io.wavfile as w, sys, warnings; warnings.simplefilter('ignore')
r, x = w.read('$work/walk.wav'); sys.exit(0 if r == 8000 and x.shape[1] == 8 else 1)"
check "truth: 120 steps, some inside, some beyond the boundary" $py -c "
import csv, sys
t = list(csv.DictReader(open('$work/truth.csv')))
sys.exit(0 if len(t) == 120 and any(r['inside'] == '1' for r in t) and any(float(r['y']) < 0 for r in t) else 1)"
cat "$work/sim.txt"

# --- locate: the CSV and the targets -------------------------------------------------------
"$niw" locate --footprints "$work/lib" "$work/walk.wav" --truth "$work/truth.csv" -o "$work/steps.csv" 2>"$work/table.txt"
check "locate exits 0" test $? -eq 0
cat "$work/table.txt"
check "the first run calibrates (the cache is empty)" sh -c "grep -q '^niw locate: calibrated on 35 corners' '$work/table.txt' && ! grep -q 'from cache' '$work/table.txt'"
check "... and keeps the calibration in \$XDG_CACHE_HOME/niw" test "$(ls "$work/cache/niw" | grep -c '^calibration-.*\.txt$')" -eq 1
check "CSV header" sh -c "head -1 '$work/steps.csv' | grep -qx 't,x,y,row,col,line,level,score'"
check "the four estimators side by side" sh -c "for e in median-of-corner-means median-of-corner-medians mean-of-sensor-medians median-of-sensor-medians; do grep -q \"^\$e \" '$work/table.txt' || exit 1; done"
check "line = row + 1, level from the line (3,3,2,2,1,1), x y inside the tile" $py -c "
import csv, sys
for r in csv.DictReader(open('$work/steps.csv')):
    row, col, line, level = int(r['row']), int(r['col']), int(r['line']), int(r['level'])
    assert line == row + 1 and level == [3, 3, 2, 2, 1, 1][row], r
    assert col * 0.625 - 1e-3 <= float(r['x']) <= (col + 1) * 0.625 + 1e-3 and row * 0.5 - 1e-3 <= float(r['y']) <= (row + 1) * 0.5 + 1e-3, r
    assert 0 < float(r['score']) <= 1.0001, r
"
$py - "$work/truth.csv" "$work/steps.csv" >"$work/targets.txt" <<'PY'
import csv, sys
truth = list(csv.DictReader(open(sys.argv[1])))
found = list(csv.DictReader(open(sys.argv[2])))
used, pairs = set(), []
for t in truth:  # a detection within -0.02..+0.10 s of the true heel strike
    for j, d in enumerate(found):
        if j not in used and float(t['t']) - 0.02 <= float(d['t']) <= float(t['t']) + 0.10:
            used.add(j); pairs.append((t, d)); break
def away(t):  # distance outside the 2.5 m x 3 m area
    x, y = float(t['x']), float(t['y'])
    dx, dy = max(-x, 0, x - 2.5), max(-y, 0, y - 3.0)
    return (dx * dx + dy * dy) ** 0.5
inside = [p for p in pairs if p[0]['inside'] == '1']
near = [p for p in pairs if p[0]['inside'] == '0' and away(p[0]) <= 0.5]
outside = [p for p in pairs if p[0]['inside'] == '0']
beyond = [p for p in pairs if float(p[0]['y']) < 0]
pct = lambda n, m: 100.0 * n / max(m, 1)
v = dict(
    line=pct(sum(t['row'] == d['row'] for t, d in inside), len(inside)),
    within=pct(sum(abs(int(t['row']) - int(d['row'])) <= 1 for t, d in inside), len(inside)),
    tile=pct(sum(t['row'] == d['row'] and t['col'] == d['col'] for t, d in inside), len(inside)),
    edge=pct(sum(t['row'] == d['row'] for t, d in near), len(near)),
    out=pct(sum(t['row'] == d['row'] for t, d in outside), len(outside)),
    alarm=pct(sum(d['level'] == '3' for t, d in beyond), len(beyond)),
    recall=pct(len(pairs), len(truth)), false=len(found) - len(pairs))
print(f"inside ({len(inside)} steps): line exact {v['line']:.1f}%, within one line {v['within']:.1f}%, tile exact {v['tile']:.1f}%")
print(f"outside ({len(outside)}): nearest edge line {v['out']:.1f}%; within 0.5 m ({len(near)}): {v['edge']:.1f}%; beyond the boundary ({len(beyond)}): level 3 {v['alarm']:.1f}%")
print(f"recall {v['recall']:.1f}% ({len(pairs)} of {len(truth)}), false steps {v['false']}")
for k, x in v.items(): print(f"{k}={x}")
PY
cat "$work/targets.txt" | grep -v =
val() { sed -n "s/^$1=//p" "$work/targets.txt"; }
ge() { $py -c "import sys; sys.exit(0 if float('$1') >= float('$2') else 1)"; }
check "inside: line exact >= 90%" ge "$(val line)" 90
check "inside: within one line for all" ge "$(val within)" 100
check "inside: tile exact >= 80%" ge "$(val tile)" 80
check "outside: nearest edge line >= 90%" ge "$(val out)" 90
check "outside within 0.5 m: nearest edge line >= 88%" ge "$(val edge)" 88
check "beyond the boundary: all at level 3" ge "$(val alarm)" 100
check "recall >= 98%" ge "$(val recall)" 98
check "no false steps" test "$(val false)" = 0

# --- the same through stdin, other estimators, options ---------------------------------------
"$niw" locate --footprints "$work/lib" - <"$work/walk.wav" >"$work/steps-stdin.csv" 2>/dev/null
check "stdin gives the same CSV" cmp -s "$work/steps.csv" "$work/steps-stdin.csv"
"$niw" locate --footprints "$work/lib" "$work/walk.wav" >"$work/steps-again.csv" 2>"$work/again.txt"
check "the same input, the same CSV" cmp -s "$work/steps.csv" "$work/steps-again.csv"
check "... its calibration from the cache (no calibration run)" grep -q "^niw locate: calibration: from cache ($work/cache/niw/calibration-" "$work/again.txt"
check "... reported as the first run reported it" sh -c "grep '^niw locate: calibrated on' '$work/table.txt' | sed 's/ ([0-9]* settings.*//' >'$work/c1.txt'; grep '^niw locate: calibrated on' '$work/again.txt' | sed 's/ ([0-9]* settings.*//' | cmp -s - '$work/c1.txt'"
# The cache's other cases with the band, lags, window and whitening fixed, so that their
# calibrations (the estimator and outside threshold only) are quick.
fixed="--band 40,400 --max-lag 0.005 --window 4096 --whiten 0"
n_entries() { ls "$work/cache/niw" | grep -c '^calibration-.*\.txt$'; }
"$niw" locate --footprints "$work/lib" $fixed --calibrate 2>"$work/f1.txt"
check "other options, another entry" sh -c "! grep -q 'from cache' '$work/f1.txt' && test $(n_entries) -eq 2"
n=$(n_entries)
"$niw" locate --footprints "$work/lib" $fixed --calibrate --no-cache 2>"$work/nocache.txt"
check "--no-cache: calibrated afresh, nothing written" sh -c "! grep -q 'from cache' '$work/nocache.txt' && grep -q '^niw locate: calibrated on' '$work/nocache.txt' && test $(n_entries) -eq $n"
# A changed WAV (one corner 2 dB louder: other bytes) misses.
cp -r "$work/lib" "$work/lib-changed"
$py -c "
import numpy as np, scipy.io.wavfile as w, warnings; warnings.simplefilter('ignore')
r, x = w.read('$work/lib/corner_2_2.wav'); w.write('$work/lib-changed/corner_2_2.wav', r, (x * 1.26).astype(np.float32))"
"$niw" locate --footprints "$work/lib-changed" $fixed --calibrate 2>"$work/changed.txt"
check "a changed WAV misses the cache" sh -c "! grep -q 'from cache' '$work/changed.txt' && grep -q '^niw locate: calibrated on' '$work/changed.txt'"
# A corrupt entry: ignored with a one-line note, calibrated again and rewritten.
"$niw" locate --footprints "$work/lib" $fixed --calibrate 2>"$work/c-before.txt"
check "--calibrate alone takes it from the cache too" grep -q "from cache" "$work/c-before.txt"
hit=$(sed -n 's/^niw locate: calibration: from cache (\(.*\))$/\1/p' "$work/c-before.txt")
sed -i 's/^outside_below .*/outside_below 0.5x/' "$hit"
"$niw" locate --footprints "$work/lib" $fixed --calibrate 2>"$work/corrupt.txt"
check "a corrupt entry: one note, calibrated again" sh -c "test \$(grep -c 'note: ignoring the calibration cache entry .*corrupt' '$work/corrupt.txt') -eq 1 && grep -q '^niw locate: calibrated on' '$work/corrupt.txt' && ! grep -q 'from cache' '$work/corrupt.txt'"
"$niw" locate --footprints "$work/lib" $fixed --calibrate 2>"$work/c-after.txt"
check "... and rewritten: the next run hits it" grep -q "from cache" "$work/c-after.txt"

# --- a walk at another rate: the library resampled to it ----------------------------------------
"$niw" sim pavement -o "$work/walk16.wav" --truth "$work/truth16.csv" --rate 16000 --seed 5 --steps 30 2>/dev/null
"$niw" locate --footprints "$work/lib" "$work/walk16.wav" --truth "$work/truth16.csv" -o "$work/steps16.csv" 2>"$work/table16.txt"
check "a 16 kHz walk with the 8 kHz library: located" test $? -eq 0
grep -v "^ " "$work/table16.txt" | head -n 4
check "... the library resampled to the walk's rate" grep -q "^niw locate: the footprints resampled from 8000 Hz to the recording's 16000 Hz" "$work/table16.txt"
# ... as well as a library simulated at 16 kHz itself (within a step of 18 inside), every
# step inside within one line.
"$niw" sim pavement --library "$work/lib16" --rate 16000 --seed 1 2>/dev/null
"$niw" locate --footprints "$work/lib16" "$work/walk16.wav" --truth "$work/truth16.csv" >/dev/null 2>"$work/native16.txt"
check "... inside: as good as a 16 kHz library, every step within one line, recall >= 98%" $py -c "
import re, sys
def figures(path):
    t = open(path).read()
    m = re.search(r'^median-of-corner-means +([0-9.]+)% +([0-9.]+)% +([0-9.]+)%', t, re.M)
    return [float(v) for v in m.groups()] + [float(re.search(r'recall ([0-9.]+)%', t).group(1))]
a, b = figures('$work/table16.txt'), figures('$work/native16.txt')
print('    line exact, within one line, tile exact, recall: resampled %s, simulated at 16 kHz %s' % (a, b))
step = 100.0 / 18 + 0.05  # one step of 18, and the 0.1% the figures are printed to
sys.exit(0 if a[0] >= b[0] - step and a[2] >= b[2] - step and a[1] >= 100 and a[3] >= 98 else 1)"

for e in median-of-means mean-of-medians median-of-corner-medians median-of-sensor-medians; do
  "$niw" locate --footprints "$work/lib" --no-calibrate --estimator $e "$work/walk.wav" >"$work/steps-$e.csv" 2>/dev/null
  check "--estimator $e: one row per step" test "$(wc -l <"$work/steps-$e.csv")" -eq "$(wc -l <"$work/steps.csv")"
done
"$niw" locate --footprints "$work/lib" --levels 9,8,7,6,5,4 --confidence "$work/walk.wav" >"$work/steps-levels.csv" 2>/dev/null
check "--levels and --confidence" $py -c "
import csv, sys
rows = list(csv.DictReader(open('$work/steps-levels.csv')))
assert rows and all(int(r['level']) == 9 - int(r['row']) and 0 <= float(r['confidence']) <= 1 for r in rows)"

# --- nothing in silence or noise -------------------------------------------------------------
"$niw" sim pavement -o "$work/silence.wav" --steps 0 --seconds 20 --noise 0 2>/dev/null
"$niw" locate --footprints "$work/lib" "$work/silence.wav" >"$work/silence.csv" 2>/dev/null
check "digital silence: no steps" test "$(wc -l <"$work/silence.csv")" -eq 1
for n in 0.001 0.01 0.1; do
  "$niw" sim pavement -o "$work/noise.wav" --steps 0 --seconds 20 --noise $n --seed 4 2>/dev/null
  "$niw" locate --footprints "$work/lib" "$work/noise.wav" >"$work/noise.csv" 2>/dev/null
  check "noise $n m/s^2: no steps" test "$(wc -l <"$work/noise.csv")" -eq 1
done

# --- bad input: one line naming the file or corner, non-zero exit -------------------------------
fails_one_line() {  # fails_one_line NAME EXPECTED-TEXT COMMAND...
  local name=$1 want=$2; shift 2
  "$@" >/dev/null 2>"$work/err.txt"
  local rc=$?
  check "$name: non-zero exit" test $rc -ne 0
  check "$name: one line naming '$want'" sh -c "test \$(wc -l <'$work/err.txt') -eq 1 && grep -qF -- '$want' '$work/err.txt'"
  cat "$work/err.txt"
}
cp -r "$work/lib" "$work/bad"
"$niw" sim pavement -o "$work/rate16.wav" --rate 16000 --steps 0 --seconds 1 2>/dev/null
cp "$work/rate16.wav" "$work/bad/corner_3_2.wav"
fails_one_line "library, differing rates" "corner_3_2.wav: 16000 Hz" "$niw" locate --footprints "$work/bad" "$work/walk.wav"
cp "$work/lib/corner_3_2.wav" "$work/bad/corner_3_2.wav"
$py -c "
import numpy as np, scipy.io.wavfile as w
w.write('$work/bad/corner_1_1.wav', 8000, np.zeros((8000, 4), np.float32))"
fails_one_line "library, differing channels" "corner_1_1.wav: 4 channels" "$niw" locate --footprints "$work/bad" "$work/walk.wav"
cp "$work/lib/corner_1_1.wav" "$work/bad/corner_1_1.wav"
cp "$work/lib/footprints.csv" "$work/footprints.csv"
echo "gone.wav,2,2,1.25,1.0" >>"$work/bad/footprints.csv"
fails_one_line "library, a missing file" "gone.wav" "$niw" locate --footprints "$work/bad" "$work/walk.wav"
grep -v "^corner_4_3.wav," "$work/footprints.csv" >"$work/bad/footprints.csv"
fails_one_line "library, a hole in the grid" "corner (row 4, col 3)" "$niw" locate --footprints "$work/bad" "$work/walk.wav"
$py -c "
import numpy as np, scipy.io.wavfile as w
w.write('$work/ch4.wav', 8000, np.zeros((8000, 4), np.float32))"
fails_one_line "recording, other channels" "4 channels, but the footprints have 8" "$niw" locate --footprints "$work/lib" "$work/ch4.wav"
fails_one_line "no library" "--footprints" "$niw" locate "$work/walk.wav"
fails_one_line "unknown estimator" "--estimator" "$niw" locate --footprints "$work/lib" --estimator mode "$work/walk.wav"
fails_one_line "sim: nothing to write" "nothing to write" "$niw" sim pavement
fails_one_line "sim: bad script" "--script" "$niw" sim pavement -o "$work/x.wav" --script jog

echo "$fails failed"
[ "$fails" -eq 0 ]
