#!/usr/bin/env bash
# The seed's SIR filter and its improved configuration give, byte for byte, the feet they
# gave before dsp/track was rebuilt around named configurations (niw/track/tracker.hpp):
# `niw track` on simulated walks kept in tests/e2e/data/track_golden (20 and 100 Hz, seven
# scripts, several sim and tracker seeds; regen.sh there made them) against their sha256.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
data=$top/tests/e2e/data/track_golden
seed_flag=--seed-filter
n=0
while IFS='|' read -r input opts sum; do
  args=${opts/SEED/$seed_flag}
  xz -dc "$data/$input.csv.xz" >"$work/in.csv"
  # shellcheck disable=SC2086
  got=$("$niw" track $args "$work/in.csv" 2>"$work/err.txt" | sha256sum | cut -d' ' -f1)
  check "$input niw track $args: the same feet as before" test "$got" = "$sum"
  n=$((n + 1))
done <"$data/expected.txt"
check "all $n golden cases ran" test "$n" -ge 10
echo "$fails failed"
exit $((fails > 0))
