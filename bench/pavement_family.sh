#!/usr/bin/env bash
# Every slab of the simulated family (docs/pavement-slabs.md): its footprint library and a
# tour walk into build/pavement-family/NAME/, `niw locate` on the walk with default
# settings, and one row per slab scored against the truth (bench/pavement_score.py),
# worst first (by tile exact inside, then line exact).
#
# usage: bench/pavement_family.sh [--role dev|heldout] [--slab NAME]... [--fresh] [--markdown]
# --markdown: the rows as the table of docs/pavement.md (slab, inside steps, line exact,
# within one line, tile exact, error median and 90th percentile, steps beyond/behind and
# their share on the edge line, steps beside and theirs, recall, false steps).
# Environment: SEED (library and tour, default 1), SEEDS (several, e.g. "1 2 3": each
# seed's library and tour, seed N > 1 under SIM_TAG seedN, pooled into one row a slab:
# percentages over all their steps, errors the seeds' median), STEPS (the tour's, default 100: ~55 inside, ~45 outside), SIM_ARGS (more `niw sim pavement` options, e.g. "--tap-at 0" for taps
# trimmed to sample 0, "--units counts --dc 0.01"; the files go to a folder named by
# SIM_TAG: build/pavement-family/NAME/VARIANT/), LOCATE_ARGS (more `niw locate` options), NIW (default build/bin/niw).
# The library and walk are kept and made again only when the simulator's options change
# or with --fresh. A slab takes 5-30 s of one core to simulate, a second to locate.
set -uo pipefail
cd "$(dirname "$0")/.."
niw=${NIW:-build/bin/niw}
py=/usr/bin/python3
role= fresh= only=() markdown=
while [ $# -gt 0 ]; do
  case $1 in
    --role) role=$2; shift 2 ;;
    --slab) only+=("$2"); shift 2 ;;
    --fresh) fresh=1; shift ;;
    --markdown) markdown=1; shift ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "pavement_family.sh: unknown option '$1'" >&2; exit 2 ;;
  esac
done
[ -x "$niw" ] || { echo "pavement_family.sh: $niw not built (make -j2 cli)" >&2; exit 2; }
out=build/pavement-family
mkdir -p "$out"
rows=$(mktemp)
trap 'rm -f "$rows"' EXIT
for seed in ${SEEDS:-${SEED:-1}}; do
if [ -n "${SEEDS:-}" ]; then tag=$([ "$seed" = 1 ] || echo "seed$seed")${SIM_TAG:+-$SIM_TAG}; else tag=${SIM_TAG:-}; fi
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
  sim="--slab $name --seed $seed --steps ${STEPS:-100} ${SIM_ARGS:-}"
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
done
$py - "$rows" "$markdown" <<'PY'
import sys
markdown = sys.argv[2] == '1'
rows = []
for line in open(sys.argv[1]):
    line, _, error = line.rstrip('\n').partition(' error=')  # the error message: the rest of the line
    rows.append(dict(kv.split('=', 1) for kv in line.split()))
    if error:
        rows[-1]['error'] = error
# Several seeds: one row a slab, the shares pooled over every seed's steps.
pooled = {}
for r in rows:
    if 'error' in r or r['slab'] not in pooled:
        pooled.setdefault(r['slab'], []).append(r)
    else:
        pooled[r['slab']].append(r)
def pool(rs):
    if len(rs) == 1 or any('error' in r for r in rs):
        return next((r for r in rs if 'error' in r), rs[0])
    out = dict(rs[0])
    for n, keys in (('inside', ('line', 'within', 'tile')), ('out_n', ('out_line',)), ('beside_n', ('beside_line',))):
        tot = sum(int(r[n]) for r in rs)
        out[n] = str(tot)
        for k in keys:
            out[k] = f"{sum(float(r[k]) * int(r[n]) for r in rs) / tot:.1f}" if tot else 'nan'
    for k in ('err50', 'err90'):
        v = sorted(float(r[k]) for r in rs)
        out[k] = f"{v[len(v) // 2]:.1f}"
    out['recall'] = f"{min(float(r['recall']) for r in rs):.1f}"
    for k in ('false', 'false_quiet'):
        out[k] = str(sum(int(r[k]) for r in rs))
    out['sim_cpu'] = f"{sum(float(r['sim_cpu']) for r in rs if r['sim_cpu'] != '?'):.1f}"
    return out
rows = [pool(rs) for rs in pooled.values()]
def key(r):
    return (float(r.get('tile', -1)), float(r.get('line', -1))) if 'error' not in r else (-2, -2)
if markdown:
    print('| slab | in | line | +-1 | tile | err50 | err90 | out | edge | beside | edge beside | recall | false |')
    print('|---|---|---|---|---|---|---|---|---|---|---|---|---|')
    pc = lambda v: f"{float(v):.1f}%".replace('100.0%', '100%')
    for r in sorted(rows, key=key):
        if 'error' in r:
            print(f"| {r['slab']} | error: {r['error']} |")
            continue
        print(f"| {r['slab']} | {r['inside']} | {pc(r['line'])} | {pc(r['within'])} | {pc(r['tile'])} | {r['err50']} | {r['err90']} | "
              f"{r['out_n']} | {pc(r['out_line'])} | {r['beside_n']} | {pc(r['beside_line'])} | {pc(r['recall'])} | {r['false']} |")
    sys.exit(0)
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
