#!/usr/bin/env bash
# Trains the shipped weight-gesture templates, patches/templates/crouch.csv and jump.csv
# (seed section 2.2.2): examples of each gesture from `niw sim floor` (several
# speeds, depths, body masses and seeds; each cut from the floor's total normal force
# with the simulator's true events, plus a little standing still on either side),
# rejected data (walking, standing, shifting weight, standing on one foot, and the other
# gesture), then `niw dtw train` with body-weight normalisation. Deterministic: the same
# binary writes the same templates.
#
# Usage: patches/gen/train_weight_gestures.sh [OUTDIR]   (default patches/templates)
# Retraining from your own recordings: see README, "Weight gestures".
set -euo pipefail
top=$(cd "$(dirname "$0")/../.." && pwd)
niw=${NIW:-$top/build/bin/niw}
out=${1:-$top/patches/templates}
rate=100          # frames per second of the floor (the templates are at this rate)
margin=0.3        # seconds of standing kept before and after each example
stretch=1.6         # warping limit stored with the templates
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$out"

# cut TOTAL EVENTS OUT: the first event of EVENTS, with $margin s either side, from the
# one-value-per-line TOTAL (header `value`).
cut_event() {
  /usr/bin/python3 - "$1" "$2" "$3" "$rate" "$margin" <<'PY'
import csv, sys
total, events, out, rate, margin = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), float(sys.argv[5])
values = open(total).read().split()[1:]
e = next(csv.DictReader(open(events)))
a = max(0, round((float(e['start']) - margin) * rate))
b = min(len(values), round((float(e['end']) + margin) * rate) + 1)
open(out, 'w').write('value\n' + '\n'.join(values[a:b]) + '\n')
PY
}

# Examples: speed, depth, mass and seed vary together over a small design (no pause:
# pauses are left to the warping, and to the tests). The force of a crouch scales as
# depth / duration^2, so one waveform cannot cover a crouch twice as fast and one half
# as fast: crouches get three templates (crouch, crouch-fast, crouch-slow: one gesture,
# named by what comes before the dash), one per tempo.
examples() {  # examples SCRIPT TAG DESIGN -> --example args on stdout
  local script=$1 tag=$2 n=0
  while read -r speed depth mass seed; do
    [ -n "$speed" ] || continue
    local base=$work/$script-$tag-$n
    "$niw" sim floor --script "$script" --seconds 6 --rate $rate --seed "$seed" --mass "$mass" \
      --gesture-speed "$speed" --gesture-depth "$depth" --total "$base-total.csv" --events "$base-events.csv" \
      -o /dev/null 2>/dev/null
    cut_event "$base-total.csv" "$base-events.csv" "$base.csv"
    printf -- '--example %s ' "$base.csv"
    n=$((n + 1))
  done <<<"$3"
}
normal="1.0 1.0 70 101
0.8 1.0 60 102
1.25 1.0 85 103
1.0 0.85 90 104
1.0 1.15 65 105
0.85 1.15 80 106
1.2 0.85 55 107
0.9 0.9 95 108
1.15 1.1 75 109"
mid="1.0 1.0 70 131
0.9 1.0 60 132
1.1 1.0 85 133
1.0 0.85 90 134
1.0 1.15 65 135
0.9 1.1 80 136
1.1 0.9 55 137
0.95 0.9 95 138
1.05 1.1 75 139"
fast="0.7 1.0 70 111
0.6 0.9 60 112
0.75 1.1 85 113
0.65 1.0 90 114
0.8 1.15 55 115
0.7 0.85 95 116"
slow="1.5 1.0 70 121
1.35 1.1 60 122
1.65 0.9 85 123
1.45 1.2 90 124
1.55 0.85 55 125
1.4 1.0 95 126"

# Rejected data, all by a 70 kg walker (standing weight 686.47 N, given to the trainer:
# a walk has no still stretch to estimate it from).
weight70=686.4655
for spec in "cross 20 201" "turn 20 202" "two-walkers 20 203" "stand 10 204" "shift 16 205" "one-foot 12 206"; do
  set -- $spec
  "$niw" sim floor --script "$1" --seconds "$2" --rate $rate --seed "$3" --total "$work/reject-$1.csv" \
    -o /dev/null 2>/dev/null
done
rejects=$(for f in "$work"/reject-*.csv; do printf -- '--reject %s ' "$f"; done)
jump_examples=$(examples jump normal "$normal")
# The other gesture is rejected data too (so a jump never fires the crouch template).
"$niw" sim floor --script jump --seconds 9 --rate $rate --seed 301 --total "$work/jumps.csv" -o /dev/null 2>/dev/null
"$niw" sim floor --script crouch --seconds 9 --rate $rate --seed 302 --total "$work/crouches.csv" -o /dev/null 2>/dev/null

for tempo in mid fast slow; do
  name=crouch
  [ $tempo = mid ] || name=crouch-$tempo
  file=$out/$name.csv
  # shellcheck disable=SC2086
  "$niw" dtw train --name $name --still 25 --normalise body-weight --max-stretch $stretch \
    $(examples crouch $tempo "${!tempo}") $rejects --reject "$work/jumps.csv" --reject-weight $weight70 -o "$file"
done
# shellcheck disable=SC2086
"$niw" dtw train --name jump --still 25 --normalise body-weight --max-stretch $stretch $jump_examples \
  $rejects --reject "$work/crouches.csv" --reject-weight $weight70 -o "$out/jump.csv"
