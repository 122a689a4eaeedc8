#!/usr/bin/env bash
# [niw/feet]'s smoothed outlet in the real pd: a simulated walk (the magic-tape script, 20
# Hz) fed frame by frame from a [text] into [niw/feet] (the stance tracker, `lag 0.25`):
# the first outlet gives the same feet as `niw track`, the third the same feet as `niw track
# --smoothed --lag 0.25`, each frame's once the tracker is 0.25 s past it (5 frames later).
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
cd "$work" || exit 1
"$niw" sim floor --script tape --rate 20 --seconds 4 --seed 2 -o f.csv 2>/dev/null
tail -n +2 f.csv | cut -d, -f2- | tr ',' ' ' >frames.txt
"$niw" track f.csv -o causal.csv 2>/dev/null
"$niw" track f.csv --smoothed --lag 0.25 -o smoothed.csv 2>/dev/null
cat >feet.pd <<'PD'
#N canvas 0 0 600 400 12;
#X obj 10 10 loadbang;
#X obj 10 40 t b b b;
#X msg 120 70 read -c frames.txt;
#X obj 120 100 text define frames;
#X obj 10 130 text size frames;
#X obj 10 160 until;
#X obj 10 190 f;
#X obj 60 190 + 1;
#X obj 10 220 text get frames;
#X obj 10 250 niw/feet;
#X obj 10 290 print causal;
#X obj 200 290 print smoothed;
#X msg 300 40 \; pd quit 0;
#X msg 250 220 rate 20 \, lag 0.25;
#X connect 0 0 1 0;
#X connect 1 0 12 0;
#X connect 1 1 4 0;
#X connect 1 2 2 0;
#X connect 1 2 13 0;
#X connect 2 0 3 0;
#X connect 4 0 5 0;
#X connect 5 0 6 0;
#X connect 6 0 7 0;
#X connect 7 0 6 1;
#X connect 6 0 8 0;
#X connect 8 0 9 0;
#X connect 9 0 10 0;
#X connect 9 2 11 0;
#X connect 13 0 9 0;
PD
timeout 60 pd -nogui -nosound -batch -stderr -path "$top/build/pd" feet.pd >pd.txt 2>&1
check "pd ran the patch" test $? -eq 0
/usr/bin/python3 - <<'PY' || { fails=$((fails + 1)); failed_checks+="FAIL the outlets (above)"$'\n'; }
import csv
from checks import check, done
def stream(kind):
    m = [l.split() for l in open("pd.txt") if l.startswith(kind + ":")]
    return [[float(v) for v in a[2:6]] + [float(v) for v in b[2:6]] for a, b in zip(m[0::2], m[1::2])
            if a[1] == "left" and b[1] == "right"]
def rows(path):
    return [[float(v) for v in r[1:9]] for r in list(csv.reader(open(path)))[1:]]
causal, smoothed = stream("causal"), stream("smoothed")
c_rows, s_rows = rows("causal.csv"), rows("smoothed.csv")
check(f"first outlet: one pair per frame ({len(causal)} of {len(c_rows)})", len(causal) == len(c_rows))
check(f"third outlet: one pair per frame from 5 frames on ({len(smoothed)} of {len(s_rows)})",
      len(smoothed) == len(s_rows) - 5)
worst = lambda a, b: max((abs(x - y) for p, q in zip(a, b) for x, y in zip(p, q)), default=1e9)
check(f"first outlet = niw track (largest difference {worst(causal, c_rows):.1g})", worst(causal, c_rows) < 1e-4)
check(f"third outlet = niw track --smoothed --lag 0.25 (largest difference {worst(smoothed, s_rows):.1g})",
      worst(smoothed, s_rows) < 1e-4)
check("the smoothed feet are not the causal ones", worst(smoothed, c_rows) > 1e-3)
done()
PY
echo "feet_smoothed: $fails failed"
[ "$fails" -eq 0 ]
