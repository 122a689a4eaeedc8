#!/usr/bin/env bash
# `niw sim pavement` beyond the seed's slab (docs/pavement-slabs.md): the family table
# (--list-slabs: at least ten slabs, both simulators in both roles, 6-25 cm, concrete,
# asphalt and wood, 8-48 kHz), the plate simulator's library, tour walk, truth and
# stretches, reproducible; the library variants as real ones come (taps at sample 0,
# any length, volts and ADC counts, DC offsets, clipped samples, several takes, a
# scattered library) and the bad ones (a silent channel, differing rates), each checked
# in the files; and one-line errors for bad options.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3

"$niw" sim pavement --help >"$work/help.txt" 2>&1
for opt in --slab --model --material --joint --outline --tap-at --tap-seconds --units --dc --clip --scattered --bad --stretches; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done

# --- the family ------------------------------------------------------------------------------
"$niw" sim pavement --list-slabs >"$work/family.csv"
check "--list-slabs exits 0" test $? -eq 0
check "the family: >= 10 slabs, both models in both roles, about half each, the ranges" $py - "$work/family.csv" <<'PY'
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
assert len(rows) >= 10, len(rows)
assert len({r['name'] for r in rows}) == len(rows)
for role in ('dev', 'heldout'):
    for model in ('modal', 'plate'):
        assert any(r['role'] == role and r['model'] == model for r in rows), (role, model)
dev = sum(r['role'] == 'dev' for r in rows)
assert abs(2 * dev - len(rows)) <= 2, dev
assert {r['material'] for r in rows} >= {'concrete', 'asphalt', 'wood'}
th = [float(r['thickness_cm']) for r in rows]; rate = [float(r['rate_hz']) for r in rows]
assert min(th) <= 6 and max(th) >= 25 and min(rate) <= 8000 and max(rate) >= 48000, (th, rate)
assert all(4 <= int(r['sensors']) <= 8 for r in rows)
assert len({(r['lines'], r['cols'], r['width_m'], r['depth_m']) for r in rows}) >= 5
assert len({r['layout'] for r in rows}) == 3
PY

# --- the plate: library, tour, truth, stretches ------------------------------------------------
plate="--model plate --thickness 0.2 --max-hz 300 --sensors 4 --rate 4000 --tap-seconds 0.6"
"$niw" sim pavement $plate --library "$work/plib" -o "$work/pwalk.wav" --truth "$work/ptruth.csv" \
  --stretches "$work/pst.csv" --steps 40 2>"$work/psim.txt"
check "plate: exits 0" test $? -eq 0
cat "$work/psim.txt"
check "plate: summary names the grid" grep -q "plate grid .* nodes" "$work/psim.txt"
check "plate: library of 35 corners, 4 channels at 4000 Hz, 0.6 s" $py - "$work/plib" <<'PY'
import csv, sys, warnings, scipy.io.wavfile as w
warnings.simplefilter('ignore')
rows = list(csv.DictReader(open(sys.argv[1] + '/footprints.csv')))
assert list(rows[0].keys()) == ['file', 'row', 'col', 'x', 'y'] and len(rows) == 35
for r in rows:
    rate, x = w.read(sys.argv[1] + '/' + r['file'])
    assert rate == 4000 and x.shape == (2400, 4), (r, x.shape)
    assert abs(x).max() > 20 * abs(x[:400]).std(), r  # the tap at 0.2 s stands out of the noise
PY
check "plate: the tour has steps inside, beyond, behind and beside, and both stretches" $py - "$work/ptruth.csv" "$work/pst.csv" <<'PY'
import csv, sys
t = list(csv.DictReader(open(sys.argv[1])))
assert len(t) == 40 and {r['zone'] for r in t} == {'inside', 'beyond', 'behind', 'beside'}, {r['zone'] for r in t}
for r in t:
    x, y = float(r['x']), float(r['y'])
    assert -1.1 <= x <= 3.6 and -1.1 <= y <= 4.1, r  # at most 1 m (and the 3 cm scatter) out
s = list(csv.DictReader(open(sys.argv[2])))
assert {r['kind'] for r in s} == {'silence', 'noise'}
for r in s:  # no step inside a stretch
    assert not any(float(r['t0']) <= float(x['t']) <= float(r['t1']) for x in t), r
PY
"$niw" sim pavement $plate -o "$work/pwalk2.wav" --truth "$work/ptruth2.csv" --steps 40 2>/dev/null
check "plate: the same options, the same bytes" sh -c "cmp -s '$work/pwalk.wav' '$work/pwalk2.wav' && cmp -s '$work/ptruth.csv' '$work/ptruth2.csv'"
"$niw" sim pavement $plate -o "$work/pwalk3.wav" --steps 40 --inhomogeneity 0.3 --joint 1,-1,1,4,0.1 2>/dev/null
check "plate: another field and joint, other bytes" sh -c "! cmp -s '$work/pwalk.wav' '$work/pwalk3.wav'"

# --- library variants (the seed's modal slab: quick) -------------------------------------------
v="--slab c12-modal-seed --seed 3"
"$niw" sim pavement $v --library "$work/g" 2>/dev/null
"$niw" sim pavement $v --library "$work/trim" --tap-at 0 --tap-seconds 0.4 2>/dev/null
"$niw" sim pavement $v --library "$work/long" --tap-at 5 --tap-seconds 8 2>/dev/null
"$niw" sim pavement $v --library "$work/volts" --units volts 2>/dev/null
"$niw" sim pavement $v --library "$work/counts" --units counts 2>/dev/null
"$niw" sim pavement $v --library "$work/dc" --dc 0.02 2>/dev/null
"$niw" sim pavement $v --library "$work/clip" --clip 3 2>/dev/null
"$niw" sim pavement $v --library "$work/takes" --takes 3 2>/dev/null
"$niw" sim pavement $v --library "$work/scat" --scattered 6 2>/dev/null
"$niw" sim pavement $v --library "$work/silent" --bad silent-channel 2>/dev/null
"$niw" sim pavement $v --library "$work/rates" --bad differing-rates 2>/dev/null
check "variants: each as described in its files" $py - "$work" <<'PY'
import csv, os, sys, warnings
import numpy as np, scipy.io.wavfile as w
warnings.simplefilter('ignore')
d = sys.argv[1]
def lib(name):
    rows = list(csv.DictReader(open(f'{d}/{name}/footprints.csv')))
    return rows, [w.read(f'{d}/{name}/{r["file"]}') for r in rows]
g_rows, g = lib('g')
# taps at sample 0, 0.4 s files: the first 5 ms already carry the tap
_, trim = lib('trim')
for (rate, x), (_, y) in zip(trim, g):
    assert x.shape == (3200, 8)
    assert abs(x[:40]).max() > 10 * abs(y[:1500]).std()
# late in a long file: 8 s, nothing but noise before 5 s, the tap after
_, late = lib('long')
for rate, x in late:
    assert x.shape == (64000, 8)
    assert abs(x[:39900]).max() < 6 * x[:39900].std() and abs(x[40000:41000]).max() > 20 * x[:39900].std()
# volts: 0.1 of g; counts: whole numbers, 83886 per g
_, volts = lib('volts'); _, counts = lib('counts')
for (_, x), (_, y), (_, c) in zip(g, volts, counts):
    assert np.allclose(y, 0.1 * x, rtol=1e-5, atol=1e-9)
    assert np.all(c == np.round(c)) and np.allclose(c, 83886.08 * x, atol=0.51)
# DC: channel c offset 0.02 (1 + c / 4), alternating sign
_, dc = lib('dc')
for (_, x), (_, y) in zip(g, dc):
    off = (y.astype(np.float64) - x).mean(axis=0)
    want = [0.02 * (1 + c / 4) * (-1 if c % 2 else 1) for c in range(8)]
    assert np.allclose(off, want, atol=1e-5), off
# clipped: the largest magnitude is held by at least 4 samples (3 clipped + the level's own)
_, clip = lib('clip')
for (_, x), (_, y) in zip(g, clip):
    m = abs(y).max()
    assert (abs(y) >= m * (1 - 1e-7)).sum() >= 4 and m < abs(x).max()
    assert (x != y).sum() <= 3
# takes: three rows per corner, differing takes
t_rows, takes = lib('takes')
assert len(t_rows) == 105 and len({(r['row'], r['col']) for r in t_rows}) == 35
assert not np.array_equal(takes[0][1], takes[1][1])
# scattered: file,x,y, 6 points inside the area, a tile apart
s_rows, _ = lib('scat')
assert list(s_rows[0].keys()) == ['file', 'x', 'y'] and len(s_rows) == 6
pts = [(float(r['x']), float(r['y'])) for r in s_rows]
assert all(0 <= x <= 2.5 and 0 <= y <= 3.0 for x, y in pts)
assert min(((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2) ** 0.5 for i, a in enumerate(pts) for b in pts[i + 1:]) >= 0.5 - 1e-4
# bad: one file's middle channel silent; one file at another rate
_, silent = lib('silent')
assert sum(np.all(x[:, 4] == 0) for _, x in silent) == 1
_, rates = lib('rates')
assert sorted({r for r, _ in rates}) == [8000, 16000] and sum(r == 16000 for r, _ in rates) == 1
PY
"$niw" locate --footprints "$work/rates" "$work/pwalk.wav" >/dev/null 2>"$work/err.txt"
check "differing rates: niw locate refuses the library in one line" sh -c "test \$(wc -l <'$work/err.txt') -eq 1 && grep -q 'Hz' '$work/err.txt'"

# --- bad options: one line, non-zero exit ------------------------------------------------------
fails_one_line() {  # fails_one_line NAME EXPECTED-TEXT ARGS...
  local name=$1 want=$2; shift 2
  "$niw" sim pavement "$@" >/dev/null 2>"$work/err.txt"
  local rc=$?
  check "$name: non-zero exit" test $rc -ne 0
  check "$name: one line naming '$want'" sh -c "test \$(wc -l <'$work/err.txt') -eq 1 && grep -qF -- '$want' '$work/err.txt'"
  cat "$work/err.txt"
}
o="-o $work/x.wav"
fails_one_line "unknown slab" "granite" --slab granite $o
fails_one_line "unknown model" "--model" --model fem $o
fails_one_line "slab and model disagree" "is modal" --slab c12-modal-seed --model plate $o
fails_one_line "a joint of three numbers" "--joint" --model plate --joint 1,2,3 $o
fails_one_line "a joint's ratio above 1" "RATIO" --model plate --joint 1,2,3,4,2 $o
fails_one_line "an outline of two corners" "--outline" --model plate --outline 0,0,1,1 $o
fails_one_line "sensors off the outline" "sensor is off the slab" --model plate --outline 0,0,2.5,0,2.5,3,0,3 $o
fails_one_line "plate options on the modal slab" "--model plate" --slab c12-modal-seed --inhomogeneity 0.2 $o
fails_one_line "too few scattered points" "--scattered" --scattered 3 --library "$work/s3"
fails_one_line "unknown units" "--units" --units furlongs --library "$work/u"
fails_one_line "unknown bad library" "--bad" --bad noisy --library "$work/b"
fails_one_line "the tour without a slab" "--script tour" --script tour $o
fails_one_line "stretches without the tour" "--stretches" --slab c12-modal-seed --script mixed --stretches "$work/s.csv" $o
fails_one_line "too many sensors" "--sensors" --model plate --sensors 40 $o
fails_one_line "a tap after its file's end" "--tap-at" --tap-at 2 --tap-seconds 1 --library "$work/late"
fails_one_line "an outline too small for the grid" "fewer than 16 grid nodes" --model plate --outline 0,0,1,0,0.5,0.001 $o

echo "$fails failed"
[ "$fails" -eq 0 ]
