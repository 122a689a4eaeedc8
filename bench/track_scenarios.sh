#!/usr/bin/env bash
# The tracking scenario suite (docs/tracking-scenarios.md): every scenario x walker model x
# frame rate x variation seed simulated by `niw sim floor --walker W --script S --vary V`,
# tracked by `niw track` with the options after `--`, and scored by bench/track_eval.py
# (not the tracker's own scoring). Prints a Markdown table, one row per run, worst first
# (by RMS over all frames), then the worst row of each scenario.
#
# Usage: bench/track_scenarios.sh [options] [-- NIW_TRACK_OPTIONS...]
#   --seeds LIST        variation seeds (default: the tuning seeds 1 2 3)
#   --held-out          the held-out seeds instead (never tune on them)
#   --all-seeds         tuning and held-out seeds
#   --scenarios LIST    scenarios (default: all, below)
#   --walkers LIST      walker models (default: standard plate)
#   --rates LIST        frame rates (default: 20 100)
#   --short             every scenario at most 6 s (random-walk 20 s): a quick look
#   --jobs N            runs in parallel (default 1; the machine is shared)
#   --json FILE         also keep every run's figures, one JSON object a line
#   --keep DIR          keep the frames, truths and estimates in DIR
# Example: bench/track_scenarios.sh --rates 20 -- --improved
set -euo pipefail
top=$(cd "$(dirname "$0")/.." && pwd)
niw=${NIW:-$top/build/bin/niw}
py=/usr/bin/python3

# The variation seeds. HELD_OUT are never to be tuned on: they are for the final figures.
TUNING="1 2 3"
HELD_OUT="101 102 103"
# Every scenario and its length in seconds (long enough for each script's pattern to play
# at least once; random-walk is the 2-minute walk).
declare -A LENGTH=(
  [cross]=12 [diagonal]=12 [turn]=12 [stand]=8 [one-foot]=12 [crouch]=9 [jump]=8 [shift]=16
  [two-walkers]=10 [pivot]=12 [slide]=12 [tape]=20 [arrow]=12 [slider]=16
  [spin-90]=14 [spin-180]=16 [side-step]=16 [backward]=14 [stop-and-stand]=22 [step-in-place]=14
  [anywhere]=12 [random-walk]=120
)
ALL="cross diagonal turn two-walkers stand shift one-foot crouch jump pivot slide tape arrow slider
     spin-90 spin-180 side-step backward stop-and-stand step-in-place anywhere random-walk"

seeds=$TUNING scenarios=$ALL walkers="standard plate" rates="20 100" short=0 jobs=1 json="" keep=""
while [ $# -gt 0 ]; do
  case $1 in
    --seeds) seeds=$2; shift 2 ;;
    --held-out) seeds=$HELD_OUT; shift ;;
    --all-seeds) seeds="$TUNING $HELD_OUT"; shift ;;
    --scenarios) scenarios=$2; shift 2 ;;
    --walkers) walkers=$2; shift 2 ;;
    --rates) rates=$2; shift 2 ;;
    --short) short=1; shift ;;
    --jobs) jobs=$2; shift 2 ;;
    --json) json=$2; shift 2 ;;
    --keep) keep=$2; shift 2 ;;
    --) shift; break ;;
    -h|--help) sed -n '2,20p' "$0" | sed 's/^# \{0,1\}//'; exit 0 ;;
    *) echo "track_scenarios.sh: unknown option '$1' (--help)" >&2; exit 2 ;;
  esac
done
track_opts=("$@")
for s in $scenarios; do
  [ -n "${LENGTH[$s]:-}" ] || { echo "track_scenarios.sh: unknown scenario '$s'" >&2; exit 2; }
done
[ -x "$niw" ] || { echo "track_scenarios.sh: no $niw (make cli)" >&2; exit 2; }
if [ -n "$keep" ]; then mkdir -p "$keep"; work=$keep; else work=$(mktemp -d); trap 'rm -rf "$work"' EXIT; fi

run_one() {  # scenario walker rate seed -> $work/NAME.json
  local s=$1 w=$2 r=$3 v=$4 name="$1.$2.$3.$4" len=${LENGTH[$1]}
  if [ "$short" = 1 ]; then
    if [ "$s" = random-walk ]; then len=20; elif [ "$len" -gt 6 ]; then len=6; fi
  fi
  "$niw" sim floor --walker "$w" --script "$s" --rate "$r" --seconds "$len" --vary "$v" --seed "$v" \
    -o "$work/$name.frames.csv" --truth "$work/$name.truth.csv" 2>"$work/$name.sim.txt" || {
    echo "track_scenarios.sh: niw sim floor failed for $name: $(tail -1 "$work/$name.sim.txt")" >&2; return 1; }
  "$niw" track "$work/$name.frames.csv" "${track_opts[@]}" -o "$work/$name.feet.csv" 2>"$work/$name.track.txt" || {
    echo "track_scenarios.sh: niw track failed for $name: $(tail -1 "$work/$name.track.txt")" >&2; return 1; }
  "$py" "$top/bench/track_eval.py" "$work/$name.truth.csv" "$work/$name.feet.csv" --json --label "$name" >"$work/$name.json"
  [ -n "$keep" ] || rm -f "$work/$name.frames.csv"
}

running=0 failed=0
for s in $scenarios; do for w in $walkers; do for r in $rates; do for v in $seeds; do
  run_one "$s" "$w" "$r" "$v" &
  running=$((running + 1))
  if [ "$running" -ge "$jobs" ]; then wait -n || failed=$((failed + 1)); running=$((running - 1)); fi
done; done; done; done
while [ "$running" -gt 0 ]; do wait -n || failed=$((failed + 1)); running=$((running - 1)); done
[ "$failed" -eq 0 ] || { echo "track_scenarios.sh: $failed runs failed" >&2; exit 1; }

cat "$work"/*.json >"$work/all.jsonl"
[ -z "$json" ] || cp "$work/all.jsonl" "$json"
"$py" - "$work/all.jsonl" "${track_opts[*]:-(default)}" "$seeds" "$HELD_OUT" <<'PY'
import json, math, sys
rows = [json.loads(l) for l in open(sys.argv[1])]
opts, seeds, held = sys.argv[2], sys.argv[3].split(), set(sys.argv[4].split())
def key(r):
    a = r["rms_all"]
    return (-(a if math.isfinite(a) else 1e9), -r["swapped_frames"])
def fmt(r):
    s, w, rate, v = r["label"].split(".")
    tag = " (held out)" if v in held else ""
    lab = "n/a" if r["labels_from_s"] is None else f'{r["swapped_frames"]} ({r["swap_events"]})'
    return (f'| {s} | {w} | {rate} | {v}{tag} | {r["rms_contact"]:.3f} | {r["rms_all"]:.3f} | {lab} | '
            f'{r["contact_pct"]:.1f} | {r["off_floor"]} ({r["truth_off_floor"]}) |')
head = ("| scenario | walker | Hz | vary | RMS contact (m) | RMS all (m) | swapped frames (times) | "
        "contact right (%) | estimate off floor (truth) |\n|---|---|---|---|---|---|---|---|---|")
print(f"niw track {opts}; variation seeds {' '.join(seeds)}; {len(rows)} runs, worst first")
print()
print(head)
for r in sorted(rows, key=key):
    print(fmt(r))
print()
print("Worst run of each scenario:")
print()
print(head)
worst = {}
for r in rows:
    s = r["label"].split(".")[0]
    if s not in worst or key(r) < key(worst[s]):
        worst[s] = r
for r in sorted(worst.values(), key=key):
    print(fmt(r))
ok = lambda r: (r["rms_contact"] <= 0.05 and r["rms_all"] <= 0.15 and r["swapped_frames"] == 0
                and r["contact_pct"] >= 95 and r["off_floor"] == 0)
print()
print(f"runs meeting every causal target (RMS <= 5 cm contact, <= 15 cm all, no swap, contact >= 95%, "
      f"never off the floor): {sum(map(ok, rows))} of {len(rows)}")
PY
