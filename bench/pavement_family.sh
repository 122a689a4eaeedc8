#!/usr/bin/env bash
# Every slab of the simulated family (docs/pavement-slabs.md): its footprint library and a
# tour walk into build/pavement-family/NAME/, `niw locate` on the walk with default
# settings, and one row per slab scored against the truth (bench/pavement_score.py),
# worst first (by tile exact inside, then line exact).
#
# usage: bench/pavement_family.sh [--role dev|heldout] [--slab NAME]... [--fresh]
# Environment: SEED (library and tour, default 1), STEPS (the tour's, default 100: ~55 inside, ~45 outside), SIM_ARGS (more `niw sim pavement` options, e.g. "--tap-at 0" for taps
# trimmed to sample 0, "--units counts --dc 0.01"; the files go to a folder named by
# SIM_TAG: build/pavement-family/NAME/VARIANT/), LOCATE_ARGS (more `niw locate` options), NIW (default build/bin/niw).
# The library and walk are kept and made again only when the simulator's options change
# or with --fresh. A slab takes 5-30 s of one core to simulate, a second to locate.
set -uo pipefail
cd "$(dirname "$0")/.."
niw=${NIW:-build/bin/niw}
py=/usr/bin/python3
role= fresh= only=()
while [ $# -gt 0 ]; do
  case $1 in
    --role) role=$2; shift 2 ;;
    --slab) only+=("$2"); shift 2 ;;
    --fresh) fresh=1; shift ;;
    -h|--help) sed -n '2,14p' "$0"; exit 0 ;;
    *) echo "pavement_family.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$niw" ] || { echo "pavement_family.sh: $niw not built (make -j2 cli)" >&2; exit 2; }
out=build/pavement-family
mkdir -p "$out"
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
tag=${SIM_TAG:-}
"$niw" sim pavement --list-slabs | tail -n +2 | while IFS=, read -r name r model rest; do
  [ -n "$role" ] && [ "$r" != "$role" ] && continue
  if [ ${#only[@]} -gt 0 ]; then
    keep=; for n in "${only[@]}"; do [ "$n" = "$name" ] && keep=1; done
    [ -n "$keep" ] || continue
  fi
  d=$out/$name${tag:+/$tag}; mkdir -p "$d"
  lib=$d/lib
  # Library and walk (the same seed's tap and walk draws: other streams) in one run: the
  # plate simulates its grid once per sensor for both.
  sim="--slab $name --seed ${SEED:-1} --steps ${STEPS:-100} ${SIM_ARGS:-}"
  if [ -n "$fresh" ] || [ "$(cat "$d/sim.cmd" 2>/dev/null)" != "$sim" ] || [ ! -f "$lib/footprints.csv" ] || [ ! -f "$d/walk.wav" ]; then
    rm -rf "$lib"
    TIMEFORMAT=%U  # CPU seconds (user) of the simulation, for the table
    if ! { time nice "$niw" sim pavement $sim --library "$lib" -o "$d/walk.wav" --truth "$d/truth.csv" \
             --stretches "$d/stretches.csv" 2>"$d/sim.txt"; } 2>"$d/sim.cpu"; then
      echo "$name: niw sim pavement failed: $(cat "$d/sim.txt")" >&2; continue
    fi
    echo "$sim" >"$d/sim.cmd"
  fi
  if ! nice "$niw" locate --footprints "$lib" ${LOCATE_ARGS:-} "$d/walk.wav" -o "$d/steps.csv" 2>"$d/locate.txt"; then
    echo "slab=$name role=$r error=$(head -1 "$d/locate.txt")" >>"$rows"
    continue
  fi
  echo "$($py bench/pavement_score.py "$name" "$r" "$d/truth.csv" "$d/steps.csv" "$d/stretches.csv" "$lib/footprints.csv") sim_cpu=$(cat "$d/sim.cpu" 2>/dev/null || echo ?)" >>"$rows"
done
$py - "$rows" <<'PY'
import sys
rows = []
for line in open(sys.argv[1]):
    line, _, error = line.rstrip('\n').partition(' error=')  # the error message: the rest of the line
    rows.append(dict(kv.split('=', 1) for kv in line.split()))
    if error:
        rows[-1]['error'] = error
def key(r):
    return (float(r.get('tile', -1)), float(r.get('line', -1))) if 'error' not in r else (-2, -2)
print(f"{'slab':<20} {'role':<8} {'in':>3} {'line':>6} {'+-1':>6} {'tile':>6} {'err50':>6} {'err90':>6} "
      f"{'out':>3} {'edge':>6} {'bes':>3} {'beside':>6} {'recall':>6} {'false':>5} {'quiet':>5}")
for r in sorted(rows, key=key):
    if 'error' in r:
        print(f"{r['slab']:<20} {r['role']:<8} error: {r['error']}")
        continue
    print(f"{r['slab']:<20} {r['role']:<8} {r['inside']:>3} {r['line']:>5}% {r['within']:>5}% {r['tile']:>5}% "
          f"{r['err50']:>6} {r['err90']:>6} {r['out_n']:>3} {r['out_line']:>5}% {r['beside_n']:>3} {r['beside_line']:>5}% "
          f"{r['recall']:>5}% {r['false']:>5} {r['false_quiet']:>5} {r['sim_cpu']:>6}" + (f" {r['nearest']:>6}%" if 'nearest' in r else ""))
print("in: steps inside; line/+-1/tile: line exact, within one line, tile exact (inside); err50/err90: "
      "distance of (x, y) from the step, cm; out/edge: steps beyond or behind the boundary (<= 1 m) and "
      "the share on the nearest edge line; bes/beside: the same beside the area; false: false steps, "
      "quiet: of them in silence or noise stretches; sim s: CPU seconds to simulate library and walk; "
      "nearest (a scattered library): steps inside reported at their nearest library point")
PY
