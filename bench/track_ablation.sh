#!/usr/bin/env bash
# Each improvement of the improved tracker measured against the faithful filter:
# `niw track --improved --without NAME` switches one off. Walks from `niw sim floor`
# (cross, diagonal, turn; sim seeds 1-3; 10 s at 20 Hz, the seed's rate; sensor noise 1% of
# body weight, 0.57 N), tracker seed 1; the figures are the means over the nine walks of
# niw track's Table 3.1 averages (contact frames / all scored frames), label and contact
# accuracy; then each filter with one of its parts swapped (--sir-part). Prints a Markdown table. Usage: bench/track_ablation.sh [RATE] [SECONDS]
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
niw=${NIW:-$top/build/bin/niw}
rate=${1:-20} seconds=${2:-10}
work=$(mktemp -d); trap 'rm -rf "$work"' EXIT
walks=()
for script in cross diagonal turn; do
  for seed in 1 2 3; do
    "$niw" sim floor --script $script --seconds "$seconds" --rate "$rate" --noise 0.57 --seed $seed \
      -o "$work/$script$seed.f.csv" --truth "$work/$script$seed.t.csv" 2>/dev/null
    walks+=("$script$seed")
  done
done
variants=("faithful|--seed-filter" "improved|--improved")
for w in gait-model rolling-sole tile-likelihood landing-proposal label-groups limits mean restart resampling; do
  variants+=("without $w|--improved --without $w")
done
# One part of a filter swapped (niw/track/sir_parts.hpp), the rest as it is.
for part in resampler=systematic estimator=map estimator=mean observation=similarity; do
  variants+=("improved, $part|--improved --sir-part $part")
done
for part in resampler=systematic estimator=mean; do
  variants+=("faithful, $part|--seed-filter --sir-part $part")
done
for v in "${variants[@]}"; do
  name=${v%%|*} args=${v#*|}
  for walk in "${walks[@]}"; do
    # shellcheck disable=SC2086
    "$niw" track "$work/$walk.f.csv" $args --truth "$work/$walk.t.csv" -o /dev/null 2> "$work/$walk.$name.txt"
  done
done
/usr/bin/python3 - "$work" "$rate" "${walks[@]}" -- "${variants[@]}" <<'PY'
import re, sys
work, rate = sys.argv[1], sys.argv[2]
rest = sys.argv[3:]
k = rest.index("--")
walks, variants = rest[:k], [v.split("|")[0] for v in rest[k + 1:]]
def figures(path):
    t = open(path).read()
    c = float(re.search(r"Average \(contact\)\s+([\d.]+)", t).group(1))
    a = float(re.search(r"Average \(all\)\s+([\d.]+)", t).group(1))
    l = float(re.search(r"labels right in ([\d.]+)%", t).group(1))
    s = float(re.search(r"contact state right in ([\d.]+)%", t).group(1))
    return c, a, l, s
print(f"| {rate} Hz, means over {len(walks)} walks | with contact | all frames | labels right | contact state right |")
print("|---|---|---|---|---|")
for v in variants:
    f = [figures(f"{work}/{w}.{v}.txt") for w in walks]
    m = [sum(x[i] for x in f) / len(f) for i in range(4)]
    print(f"| {v} | {m[0]:.3f} m | {m[1]:.3f} m | {m[2]:.1f}% | {m[3]:.1f}% |")
PY
