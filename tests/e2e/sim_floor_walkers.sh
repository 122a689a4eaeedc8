#!/usr/bin/env bash
# `niw sim floor`'s walker models, scenario suite and variations as a user meets them
# (docs/tracking-scenarios.md): --walker plate plays every script, --vary draws the
# variation (printed, reproducible, explicit options win), the default model's output is
# the same with and without --walker standard, bad input gives a one-line error and a
# non-zero exit; bench/track_eval.py scores a truth against itself as perfect.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

"$niw" sim floor --help >"$work/help.txt" 2>&1
for opt in --walker --vary --foot-length --gain-error; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done
for s in spin-90 spin-180 side-step backward stop-and-stand step-in-place anywhere random-walk; do
  check "--help lists $s" grep -q "^  $s " "$work/help.txt"
done

sim() { "$niw" sim floor --rate 20 --seconds 4 "$@"; }
sim --script cross -o "$work/a.csv" --truth "$work/ta.csv" 2>"$work/a.err"
sim --script cross --walker standard -o "$work/b.csv" --truth "$work/tb.csv" 2>"$work/b.err"
check "--walker standard is the default, byte for byte" sh -c "cmp -s '$work/a.csv' '$work/b.csv' && cmp -s '$work/ta.csv' '$work/tb.csv' && cmp -s '$work/a.err' '$work/b.err'"

all="cross diagonal turn two-walkers stand shift one-foot crouch jump pivot slide tape arrow slider
     spin-90 spin-180 side-step backward stop-and-stand step-in-place anywhere random-walk"
bad=""
for w in standard plate; do
  for s in $all; do
    sim --walker $w --script $s -o "$work/f.csv" --truth "$work/t.csv" 2>/dev/null &&
      [ "$(wc -l <"$work/f.csv")" -eq 81 ] && [ "$(wc -l <"$work/t.csv")" -eq 81 ] || bad+=" $w/$s"
  done
done
check "both walkers play every script (80 frames + header)${bad:+: failed$bad}" test -z "$bad"

sim --walker plate --script spin-90 -o "$work/p.csv" --truth "$work/tp.csv" 2>/dev/null
sim --script spin-90 -o "$work/s.csv" --truth "$work/ts.csv" 2>/dev/null
check "the plate walker's frames differ from the standard's" sh -c "! cmp -s '$work/p.csv' '$work/s.csv'"

sim --walker plate --script side-step --vary 7 -o "$work/v1.csv" 2>"$work/v1.err"
sim --walker plate --script side-step --vary 7 -o "$work/v2.csv" 2>"$work/v2.err"
sim --walker plate --script side-step --vary 8 -o "$work/v3.csv" 2>"$work/v3.err"
check "--vary: the same seed gives the same frames" cmp -s "$work/v1.csv" "$work/v2.csv"
check "--vary: another seed other frames" sh -c "! cmp -s '$work/v1.csv' '$work/v3.csv'"
check "--vary: the values drawn are printed" grep -q "walker=plate vary=7 mass=" "$work/v1.err"
check "--vary: drawn values in range" /usr/bin/python3 - "$work/v1.err" "$work/v3.err" <<'PY'
import re, sys
for path in sys.argv[1:]:
    v = dict(re.findall(r"(\w+)=([\d.]+)", open(path).read()))
    m, foot, step, cad, gain = (float(v[k]) for k in ("mass", "foot", "step", "cadence", "gain"))
    noise_bw = float(v["noise"]) * 12 / (m * 9.80665)
    assert 40 <= m <= 120 and 0.22 <= foot <= 0.30, v
    assert 0.65 * 0.7 - 1e-3 <= step <= 0.65 * 1.3 + 1e-3 and 105 * 0.7 - 0.1 <= cad <= 105 * 1.3 + 0.1, v
    assert 0 <= gain <= 0.05 and 0.005 - 1e-4 <= noise_bw <= 0.02 + 1e-4, v
PY
sim --walker plate --script stand --vary 7 --mass 70 -o /dev/null 2>"$work/v4.err"
check "--vary: an explicit --mass wins" grep -q "mass=70.0 " "$work/v4.err"
sim --script stand --vary 7 --clean -o "$work/c.csv" 2>"$work/c.err"
check "--vary with --clean: no sensor errors" grep -q "gain=0.0000 noise=0.000 offset=0.000 drift=0.000" "$work/c.err"

"$niw" sim floor --walker plate --script jump --rate 100 --seconds 8 --events "$work/ev.csv" -o /dev/null 2>/dev/null
check "--walker plate --events lists its jumps" test "$(grep -c '^jump,' "$work/ev.csv")" -eq 2

check "track_eval: the truth scored against itself is perfect" /usr/bin/python3 - "$top" "$work/tp.csv" <<'PY'
import json, subprocess, sys
top, truth = sys.argv[1], sys.argv[2]
r = json.loads(subprocess.run(["/usr/bin/python3", f"{top}/bench/track_eval.py", truth, truth, "--json"],
                              check=True, capture_output=True, text=True).stdout)
assert r["rms_contact"] == 0 and r["rms_all"] == 0 and r["swapped_frames"] == 0, r
assert r["contact_pct"] == 100 and r["off_floor"] == 0 and r["scored"] > 0, r
PY
"$niw" sim floor --script cross --rate 20 --seconds 6 -o /dev/null --truth "$work/cross_t.csv" 2>/dev/null
check "track_eval: the floor rule's bound is the truth clamped to the floor, scored" /usr/bin/python3 - "$top" "$work/cross_t.csv" "$work/clamped.csv" <<'PY'
import json, subprocess, sys
top, truth, clamped = sys.argv[1:4]
rows = open(truth).read().splitlines()
with open(clamped, "w") as f:
    f.write(rows[0] + "\n")
    for r in rows[1:]:
        v = r.split(",")
        for i in (1, 2, 5, 6):
            v[i] = repr(min(max(float(v[i]), 0.0), 6 * 0.3048))
        f.write(",".join(v) + "\n")
run = lambda est: json.loads(subprocess.run(["/usr/bin/python3", f"{top}/bench/track_eval.py", truth, est, "--json"],
                                           check=True, capture_output=True, text=True).stdout)
r, c = run(truth), run(clamped)
assert r["truth_off_floor"] > 0 and r["bound_all"] > 0.05, r  # the walk enters over the edge
assert abs(c["rms_all"] - r["bound_all"]) < 1e-6 and abs(c["rms_contact"] - r["bound_contact"]) < 1e-6, (r, c)
assert c["off_floor"] == 0, c
PY
# labels crossed from the start: swapped in every frame from the second footfall on
/usr/bin/python3 - "$work/tp.csv" "$work/x.csv" <<'PY'
import sys
rows = open(sys.argv[1]).read().splitlines()
with open(sys.argv[2], "w") as f:
    f.write(rows[0] + "\n")
    for r in rows[1:]:
        v = r.split(",")
        f.write(",".join([v[0]] + v[5:9] + v[1:5]) + "\n")
PY
check "track_eval: crossed labels are swaps from the second footfall on, nearer labelling before" /usr/bin/python3 - "$top" "$work/tp.csv" "$work/x.csv" <<'PY'
import json, subprocess, sys
top, truth, est = sys.argv[1:]
r = json.loads(subprocess.run(["/usr/bin/python3", f"{top}/bench/track_eval.py", truth, est, "--json"],
                              check=True, capture_output=True, text=True).stdout)
assert r["labels_from_s"] is not None and r["swapped_frames"] == r["label_frames"] > 0, r
assert r["swap_events"] == 1, r
PY

# the suite script: one row per run, the held-out seeds marked, bad options refused
"$top/bench/track_scenarios.sh" --short --rates 20 --seeds "1 101" --scenarios "stand spin-90" --walkers plate \
  --json "$work/suite.jsonl" >"$work/suite.md" 2>"$work/suite.err"
check "track_scenarios.sh runs" test $? -eq 0
check "track_scenarios.sh: a row per run (2 scenarios x 2 seeds)" test "$(wc -l <"$work/suite.jsonl")" -eq 4
check "track_scenarios.sh: held-out seed marked" grep -q "| 101 (held out) |" "$work/suite.md"
"$top/bench/track_scenarios.sh" --scenarios moonwalk >/dev/null 2>"$work/suite.err"
rc=$?
check "track_scenarios.sh: an unknown scenario is refused" sh -c "[ $rc -ne 0 ] && grep -q 'unknown scenario' '$work/suite.err'"

# bad input: one line, non-zero exit
bad_input() {  # NAME ARGS...: exits non-zero with one line on stderr naming the problem
  local name=$1 pattern=$2; shift 2
  "$niw" sim floor "$@" -o "$work/bad.csv" 2>"$work/bad.err"
  local rc=$?
  check "bad input ($name): non-zero exit" test $rc -ne 0
  check "bad input ($name): one line naming it" sh -c "[ \$(wc -l <'$work/bad.err') -eq 1 ] && grep -q -- '$pattern' '$work/bad.err'"
}
bad_input "unknown walker" "unknown walker .hopper. (standard, plate)" --walker hopper
bad_input "unknown script" "unknown script .moonwalk. (cross,.*random-walk)" --script moonwalk
bad_input "negative --vary" "--vary" --vary -3
bad_input "--vary not a number" "--vary" --vary many
bad_input "foot too long" "foot length" --foot-length 0.6
bad_input "gain error too big" "gain error" --gain-error 0.9
/usr/bin/python3 "$top/bench/track_eval.py" "$work/tp.csv" "$work/p.csv" 2>"$work/bad.err"
rc=$?
check "track_eval: a frames CSV is refused in one line" sh -c "[ $rc -ne 0 ] && [ \$(wc -l <'$work/bad.err') -eq 1 ] && grep -q 'not a feet CSV' '$work/bad.err'"

[ "$fails" -eq 0 ] || { printf '%s' "$failed_checks"; exit 1; }
