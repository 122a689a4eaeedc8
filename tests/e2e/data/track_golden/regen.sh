#!/usr/bin/env bash
# Regenerates the golden outputs of the SIR filters that tests/e2e/track_golden.sh checks
# byte for byte: simulated walks (inputs, kept here xz-compressed so that a change of the
# simulator cannot change them) and the sha256 of `niw track`'s feet CSV on each.
# Run it only from a build whose SIR filters are known good (it was first run on the
# commit before dsp/track was rebuilt around niw/track/tracker.hpp); then commit.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
top=$(cd "$here/../../../.." && pwd)
niw=${NIW:-$top/build/bin/niw}
# name script rate seconds sim-seed: the inputs
inputs="cross20 cross 20 10 1
turn20 turn 20 8 2
tape100 tape 100 4 1
stand100 stand 100 3 3
pivot20 pivot 20 6 4
diagonal100 diagonal 100 4 5
slide20 slide 20 6 6"
# input | tracker options (SEED stands for the option that selects the seed's filter)
cases="cross20|SEED
cross20|--improved
turn20|SEED
turn20|--improved
tape100|SEED
tape100|--improved --seed 3
stand100|SEED
pivot20|SEED --seed 3 --particles 500
pivot20|--improved --particles 1000
diagonal100|--improved --seed 2
slide20|SEED --seed 7"
seed_flag=${SEED_FLAG-}
if [ "${1:-}" = --inputs ]; then
  while read -r name script rate seconds seed; do
    "$niw" sim floor --script "$script" --rate "$rate" --seconds "$seconds" --seed "$seed" | xz -9 >"$here/$name.csv.xz"
  done <<<"$inputs"
fi
: >"$here/expected.txt"
while IFS='|' read -r input opts; do
  args=${opts/SEED/$seed_flag}
  # shellcheck disable=SC2086
  sum=$(xz -dc "$here/$input.csv.xz" | "$niw" track $args - 2>/dev/null | sha256sum | cut -d' ' -f1)
  echo "$input|$opts|$sum" >>"$here/expected.txt"
done <<<"$cases"
cat "$here/expected.txt"
