#!/usr/bin/env bash
# Foot navigation (seed 2.1, 2.2.1) as a user meets it: scripted sequences from the floor
# simulator (default sensor noise, offsets and drift) through the data server's contacts
# (`niw contacts`) into `niw navigate`, one paradigm each, and the pan and zoom they must
# give: stand, establish a pivot, step out to the north-east (bezel); slide a foot and lift
# it while moving (sliding, with inertia); walk past the magic tape; press the north arrow
# and drag the zoom slider (classic); walking across the floor sets no pivot. Bad input
# gives one line and exit 2.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3

"$niw" navigate --help >"$work/help.txt" 2>&1
check "--help exits 0 and shows usage" sh -c "test $? -eq 0 && grep -q '^usage: niw navigate' '$work/help.txt'"
check "niw --help lists navigate" sh -c "'$niw' --help | grep -q '^  niw navigate '"

run() {  # run SCRIPT PARADIGM SECONDS: frames -> contacts -> navigation
  "$niw" sim floor --script "$1" --rate 100 --seconds "$3" --seed 4 -o "$work/$1.frames.csv" 2>/dev/null &&
    "$niw" contacts "$work/$1.frames.csv" -o "$work/$1.contacts.csv" 2>/dev/null &&
    "$niw" navigate --paradigm "$2" "$work/$1.contacts.csv" -o "$work/$1.$2.csv" 2>"$work/$1.$2.log"
}
for spec in "pivot bezel 6" "slide sliding 6" "tape magic-tape 10" "arrow classic 6" "slider classic 8" \
            "cross bezel 10" "cross sliding 10"; do
  set -- $spec
  run "$1" "$2" "$3"
  check "$1 -> niw navigate --paradigm $2 runs" test $? -eq 0
done
check "one row per frame with contacts" \
  test "$(wc -l <"$work/pivot.bezel.csv")" -eq $(($(cut -d, -f1 "$work/pivot.contacts.csv" | sort -u | wc -l)))
check "bezel: the pivot was set once" grep -q "pivots set 1" "$work/pivot.bezel.log"
check "walking across the floor sets no pivot (bezel)" grep -q "pivots set 0" "$work/cross.bezel.log"
check "walking across the floor sets no pivot (sliding)" grep -q "pivots set 0" "$work/cross.sliding.log"

"$py" - "$work" <<'EOF' || fails=$((fails + 1))
import csv, math, sys
work = sys.argv[1]
from checks import check, done
def rows(name):
    return [[float(v) for v in r] for r in list(csv.reader(open(f"{work}/{name}.csv")))[1:]]
def between(rs, a, b):
    return [r for r in rs if a <= r[0] <= b]

# bezel: nothing while standing; the foot 0.43 m north-east of the pivot (0.18 m beyond
# the 0.25 m area at 4 m/s per m): 0.72 m/s at 45 degrees
b = rows("pivot.bezel")
check("bezel: no pan while standing", all(r[1] == 0 and r[2] == 0 for r in between(b, 0, 1.8)))
out = between(b, 2.2, 3.6)
ang = [math.degrees(math.atan2(r[2], r[1])) for r in out]
spd = [math.hypot(r[1], r[2]) for r in out]
check(f"bezel: pans north-east while the foot is out ({min(ang):.0f}..{max(ang):.0f} degrees)",
      out and all(35 <= a <= 55 for a in ang))
check(f"bezel: at 4 m/s per metre beyond the area ({min(spd):.2f}..{max(spd):.2f} m/s, 0.72 expected)",
      out and all(0.55 <= v <= 0.9 for v in spd))
check("bezel: stops when the foot comes back", all(r[1] == 0 and r[2] == 0 for r in between(b, 4.4, 6)))

# sliding: the foot drags east at 0.61 m/s (from 2.3 s; the drag starts after 3 cm and its
# speed estimate settles in about 0.2 s): the view moves west as fast; lifted while moving
# (from 2.8 s), the map glides on and slows with the 0.8 s time constant
s = rows("slide.sliding")
drag = between(s, 2.55, 2.72)
check(f"sliding: dragging east moves the view west ({min(r[1] for r in drag):.2f}..{max(r[1] for r in drag):.2f} m/s, 0.61 expected)",
      drag and all(-0.72 <= r[1] <= -0.50 and abs(r[2]) < 0.1 for r in drag))
g0, g1 = between(s, 3.0, 3.0)[0], between(s, 3.8, 3.8)[0]
ratio = g1[1] / g0[1] if g0[1] else 0
check(f"sliding: lifted, it glides on and slows (x {ratio:.3f} in 0.8 s, e^-1 = 0.368)",
      g0[1] < -0.2 and 0.30 <= ratio <= 0.44)
check("sliding: no pan before the slide", all(r[1] == 0 and r[2] == 0 for r in between(s, 0, 2.2)))

# magic tape: nothing inside; standing at x = 1.68 (0.2 m past the tape at 3 m/s per m)
# pans east at about 0.6 m/s
m = rows("tape.magic-tape")
check("magic tape: no pan inside the tape", all(r[1] == 0 and r[2] == 0 for r in between(m, 0, 1.5)))
beyond = between(m, 3.6, 6.2)
check(f"magic tape: beyond it, pans east ({min(r[1] for r in beyond):.2f}..{max(r[1] for r in beyond):.2f} m/s)",
      beyond and all(0.4 <= r[1] <= 0.75 and abs(r[2]) < 0.1 for r in beyond))
check("magic tape: back inside, it stops", all(r[1] == 0 for r in between(m, 8.5, 10)))

# classic: the north arrow pans north at 0.5 m/s while pressed; the zoom slider dragged
# to y = 1.35 leaves the zoom at 4^(2 v - 1), v = (1.35 - 0.256) / 1.317: 2.51
a = rows("arrow.classic")
check("classic: nothing before the arrow", all(r[1] == 0 and r[2] == 0 for r in between(a, 0, 1.8)))
check("classic: the north arrow pans north at 0.5 m/s", all(r[1] == 0 and r[2] == 0.5 for r in between(a, 2.2, 3.2)))
check("classic: released, it stops", all(r[2] == 0 for r in between(a, 4.0, 6)))
z = rows("slider.classic")
zend = between(z, 4.5, 4.5)[0][3]
check(f"classic: the zoom slider dragged up zooms in (zoom {zend:.2f}, 2.51 expected)", abs(zend - 2.51) < 0.15)
check("classic: zoom 1 until the slider is touched", all(r[3] == 1 for r in between(z, 0, 1.8)))
c = rows("cross.bezel")
check("walking across (bezel): no pan", all(r[1] == 0 and r[2] == 0 for r in c))
done()
EOF

# --- bad input: one line, exit 2 --------------------------------------------------------
bad() {  # bad NAME FILE [ARGS...]
  local name=$1 file=$2; shift 2
  "$niw" navigate "$file" "$@" >/dev/null 2>"$work/err.txt"
  local rc=$?
  check "$name: exit 2" test $rc -eq 2
  check "$name: one line" test "$(wc -l <"$work/err.txt")" -eq 1
}
c="$work/pivot.contacts.csv"
bad "unknown paradigm" "$c" --paradigm teleport
bad "no paradigm" "$c"
{ head -3 "$c"; echo "1,2,nan,0.5,300"; } >"$work/nan.csv"
bad "NaN position" "$work/nan.csv" --paradigm bezel
{ head -3 "$c"; echo "1,-4,0.5,0.5,300"; } >"$work/id.csv"
bad "negative id" "$work/id.csv" --paradigm bezel
{ head -1 "$c"; echo "1,1,0.5,0.5,300"; echo "0.5,1,0.5,0.5,300"; } >"$work/back.csv"
bad "time going backwards" "$work/back.csv" --paradigm sliding
{ head -1 "$c"; echo "1,1,0.5,0.5"; } >"$work/short.csv"
bad "a row of 4 values" "$work/short.csv" --paradigm classic
bad "bad --radius" "$c" --paradigm bezel --radius 0
bad "missing file" "$work/none.csv" --paradigm bezel

echo "navigate_cli: $fails failed"
[ "$fails" -eq 0 ]
