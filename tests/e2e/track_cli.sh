#!/usr/bin/env bash
# `niw track` as a user meets it: --help, a simulated walk at 20 Hz with sensor noise of
# ~1% of body weight (0.57 N per sensor: 6.8 N rms over 144 sensors, 70 kg), the feet CSV
# (one row per frame), seed Table 3.1 with --truth, seeded runs identical, one-line errors.
# The faithful filter (Table 3.2's values) loses the walking feet: all-frames average RMS
# measured 1.28 to 1.38 m over sim seeds 1-3 and tracker seeds 1-5 (the seed reported
# 0.17 m on real walks); the bound below is a regression guard at 1.6 m, not a target.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

"$niw" track --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
check "--help shows usage" grep -q "^usage: niw track" "$work/help.txt"
for opt in -o --truth --particles --seed --seed-filter --tracker --smoothed --lag; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done
check "niw --help lists track" sh -c "'$niw' --help | grep -q '^  niw track '"

"$niw" sim floor --script cross --rate 20 --seconds 10 --noise 0.57 --seed 1 \
  -o "$work/frames.csv" --truth "$work/truth.csv" 2>/dev/null
"$niw" track "$work/frames.csv" --seed-filter --truth "$work/truth.csv" -o "$work/feet.csv" 2>"$work/table.txt"
check "track exits 0" test $? -eq 0
cat "$work/table.txt"
check "one row per frame" test "$(wc -l <"$work/feet.csv")" -eq "$(wc -l <"$work/frames.csv")"
check "feet header" sh -c "head -1 '$work/feet.csv' | grep -qx 't,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact'"
for row in "Right (no contact)" "Left (no contact)" "Average (no contact)" "Right (contact)" "Left (contact)" \
           "Average (contact)" "Right (all)" "Left (all)" "Average (all)"; do
  check "table row $row" grep -q "^$row " "$work/table.txt"
done
check "labelling accuracy printed" grep -q "^left/right labels right in" "$work/table.txt"
check "contact accuracy printed" grep -q "^contact state right in" "$work/table.txt"
check "figures finite, all-frames average below the 1.6 m guard" /usr/bin/python3 - "$work/table.txt" <<'PY'
import math, sys
rows = {}
for line in open(sys.argv[1]):
    if '(' in line and line.split('(')[0].strip() in ('Right', 'Left', 'Average'):
        name, rest = line.split(')', 1)
        vals = [float(v) for v in rest.split()[:2]]
        rows[name + ')'] = vals
assert len(rows) == 9, rows
assert all(math.isfinite(v) and v >= 0 for vs in rows.values() for v in vs), rows
assert rows['Average (all)'][0] < 1.6, rows['Average (all)']
assert rows['Average (all)'][1] <= rows['Average (all)'][0] + 1e-9
PY
# The improvements: --improved runs, --compare prints both tables side by side.
# Measured (sim seed 1): all-frames average RMS faithful 1.29 m, improved 0.40 m (sim
# seeds 2, 3: 1.29 / 0.35 and 1.38 / 0.36 m); with contact 0.81 / 0.29 m (0.46 and
# 0.27 m before the exit step; sim seeds 1-6 x tracker seeds 1-4: all frames 0.46 ->
# 0.37 m, with contact 0.25 m either way). The extended footprint (--footprint) is not in
# --improved: it measured no better. The guards
# below (improved under 0.7 m and under half the faithful figure) are regression guards,
# not the issue's targets (0.10 m all frames), which are not met yet.
"$niw" track "$work/frames.csv" --truth "$work/truth.csv" --improved -o "$work/feet_i.csv" 2>"$work/table_i.txt"
check "--improved exits 0" test $? -eq 0
check "--improved: one row per frame" test "$(wc -l <"$work/feet_i.csv")" -eq "$(wc -l <"$work/frames.csv")"
check "--improved differs from the faithful filter" sh -c "! cmp -s '$work/feet.csv' '$work/feet_i.csv'"
"$niw" track "$work/frames.csv" --seed-filter --truth "$work/truth.csv" --compare -o "$work/feet_c.csv" 2>"$work/table_c.txt"
check "--compare exits 0" test $? -eq 0
cat "$work/table_c.txt"
check "--compare writes the selected (faithful) filter's CSV" cmp -s "$work/feet.csv" "$work/feet_c.csv"
check "--compare names both filters" sh -c "grep -q 'faithful (Table 3.2)' '$work/table_c.txt' && grep -q 'improved' '$work/table_c.txt'"
check "--compare: both columns finite, the same as the single runs" /usr/bin/python3 - "$work/table.txt" "$work/table_i.txt" "$work/table_c.txt" <<'PY'
import math, sys
def avg_all(path, col):
    for line in open(path):
        if line.startswith('Average (all)'):
            return [float(v) for v in line.split(')', 1)[1].split()][col]
f, i = avg_all(sys.argv[1], 0), avg_all(sys.argv[2], 0)
cf, ci = avg_all(sys.argv[3], 0), avg_all(sys.argv[3], 2)
assert all(math.isfinite(v) for v in (f, i, cf, ci)), (f, i, cf, ci)
assert abs(cf - f) < 1e-9 and abs(ci - i) < 1e-9, (f, i, cf, ci)
assert i < 0.7 and i < f / 2, (f, i)
PY
"$niw" track "$work/frames.csv" --seed-filter -o "$work/feet2.csv" 2>/dev/null
check "seeded runs identical" cmp -s "$work/feet.csv" "$work/feet2.csv"
"$niw" track "$work/frames.csv" --seed-filter --seed 2 -o "$work/feet3.csv" 2>/dev/null
check "another seed differs" sh -c "! cmp -s '$work/feet.csv' '$work/feet3.csv'"
"$niw" track --seed-filter - <"$work/frames.csv" >"$work/feet4.csv" 2>/dev/null
check "stdin and stdout" cmp -s "$work/feet.csv" "$work/feet4.csv"

# Only frames with the walker on the floor are scored; the rest are counted apart.
check "the table says what it scored" grep -q "scored: the [0-9]* frames with a foot on the floor; not scored: [0-9]* frames with the walker off the floor" "$work/table.txt"
check "label swaps counted" grep -q "swapped [0-9]* times" "$work/table.txt"
# --plot: seed Figure 3.7 as a PNG (gnuplot); --filter: the data server's filters first.
"$niw" track "$work/frames.csv" --truth "$work/truth.csv" --compare --plot "$work/fig.png" -o /dev/null 2>/dev/null
check "--plot writes a PNG" sh -c "head -c 8 '$work/fig.png' | od -An -tx1 | grep -q '89 50 4e 47 0d 0a 1a 0a'"
"$niw" track "$work/frames.csv" --seed-filter --filter -o "$work/feet_f.csv" 2>/dev/null
check "--filter: one row per frame, other feet than unfiltered" \
  sh -c "test \$(wc -l <'$work/feet_f.csv') -eq \$(wc -l <'$work/frames.csv') && ! cmp -s '$work/feet.csv' '$work/feet_f.csv'"

# The default: the stance tracker (docs/tracking.md), its smoother, and the side-by-side
# table. On this walk (20 Hz, sim seed 1) it measured all-frames average RMS 0.34 m causal
# (the faithful filter 1.29 m): guarded below half the faithful figure, not the targets.
"$niw" track "$work/frames.csv" --truth "$work/truth.csv" -o "$work/feet_s.csv" 2>"$work/table_s.txt"
check "default: the stance tracker, one row per frame" sh -c "grep -q 'stance tracker' '$work/table_s.txt' && test \$(wc -l <'$work/feet_s.csv') -eq \$(wc -l <'$work/frames.csv')"
check "default: a targets line" grep -q "^targets stance: rms_contact [0-9.]* m, rms_all [0-9.]* m, wrong_labels_from_second_footfall [0-9]*, contact_state [0-9.]*%, off_floor_with_load 0, frames [0-9]*" "$work/table_s.txt"
"$niw" track "$work/frames.csv" --smoothed --truth "$work/truth.csv" -o "$work/feet_sm.csv" 2>"$work/table_sm.txt"
check "--smoothed: same header, one row per frame" sh -c "head -1 '$work/feet_sm.csv' | grep -qx 't,left_x,left_y,left_theta,left_contact,right_x,right_y,right_theta,right_contact' && test \$(wc -l <'$work/feet_sm.csv') -eq \$(wc -l <'$work/frames.csv')"
check "--smoothed: the same times as the frames" bash -c "cut -d, -f1 '$work/feet_s.csv' | cmp -s - <(cut -d, -f1 '$work/feet_sm.csv')"
"$niw" track "$work/frames.csv" --smoothed --lag 0.2 -o "$work/feet_lag.csv" 2>/dev/null
check "--lag: another lag, other feet" sh -c "! cmp -s '$work/feet_sm.csv' '$work/feet_lag.csv'"
check "stance beats the faithful filter, smoothed beats causal (all frames)" /usr/bin/python3 - "$work/table.txt" "$work/table_s.txt" "$work/table_sm.txt" <<'PY'
import sys
def avg_all(path):
    for line in open(path):
        if line.startswith('Average (all)'):
            return float(line.split(')', 1)[1].split()[0])
f, s, m = (avg_all(p) for p in sys.argv[1:4])
print(f"faithful {f:.3f} m, stance {s:.3f} m, smoothed {m:.3f} m")
assert s < f / 2 and m < s, (f, s, m)
PY
check "--compare prints the stance tracker's columns too" grep -q "stance smoothed" "$work/table_c.txt"
"$niw" track "$work/frames.csv" --ablate labellings,heel-anchor -o "$work/feet_ab.csv" 2>"$work/ab.txt"
check "--ablate: named on stderr, other feet" sh -c "grep -q 'ablated: labellings, heel-anchor' '$work/ab.txt' && ! cmp -s '$work/feet_s.csv' '$work/feet_ab.csv'"

# --without: one improvement off, named in the summary, other feet
"$niw" track "$work/frames.csv" --improved --particles 500 -o "$work/imp.csv" 2>/dev/null
"$niw" track "$work/frames.csv" --improved --particles 500 --without landing-proposal,label-groups \
  -o "$work/imp_wo.csv" 2>"$work/wo.txt"
check "--without: said on stderr" grep -q "improved without landing-proposal, label-groups" "$work/wo.txt"
check "--without: other feet than the whole improved filter" sh -c "! cmp -s '$work/imp.csv' '$work/imp_wo.csv'"

# --sir-part: one part of a SIR filter swapped (an ablation): other feet, its name said
"$niw" track "$work/frames.csv" --improved --particles 500 --sir-part resampler=systematic -o "$work/imp_sys.csv" 2>"$work/part.txt"
check "--sir-part: other feet than the whole improved filter" sh -c "! cmp -s '$work/imp.csv' '$work/imp_sys.csv'"
check "--sir-part: its parts said on stderr" grep -q "parts: motion=gait observation=tiles resampler=systematic estimator=groups" "$work/part.txt"

# --- bad input: one line, exit 2 ------------------------------------------------------
bad() {  # bad NAME FILE [ARGS...]
  local name=$1 file=$2; shift 2
  "$niw" track "$file" "$@" >/dev/null 2>"$work/err.txt"
  local rc=$?
  check "$name: exit 2" test $rc -eq 2
  check "$name: one line" test "$(wc -l <"$work/err.txt")" -eq 1
}
head -3 "$work/frames.csv" >"$work/short.csv"
sed -i '3s/,[^,]*$//' "$work/short.csv"
bad "wrong frame width" "$work/short.csv"
head -3 "$work/frames.csv" | sed '3s/^\([^,]*\),[^,]*,/\1,nan,/' >"$work/nan.csv"
bad "NaN value" "$work/nan.csv"
bad "missing file" "$work/none.csv"
bad "bad particles" "$work/frames.csv" --particles 0
bad "unknown option" "$work/frames.csv" --frobnicate
bad "--compare without --truth" "$work/frames.csv" --compare
bad "--plot without --truth" "$work/frames.csv" --plot "$work/x.png"
bad "--without an unknown improvement" "$work/frames.csv" --improved --without bogus
bad "--without before --improved" "$work/frames.csv" --without mean
bad "an SIR option with the stance tracker" "$work/frames.csv" --particles 100
bad "--smoothed with an SIR filter" "$work/frames.csv" --seed-filter --smoothed
bad "--lag out of range" "$work/frames.csv" --lag 3
bad "unknown tracker" "$work/frames.csv" --tracker bogus
bad "--ablate an unknown part" "$work/frames.csv" --ablate bogus
bad "--ablate with an SIR filter" "$work/frames.csv" --seed-filter --ablate side
bad "--sir-part an unknown part" "$work/frames.csv" --improved --sir-part weights=log
bad "--sir-part a part needing another" "$work/frames.csv" --seed-filter --sir-part estimator=groups
bad "--sir-part with the stance tracker" "$work/frames.csv" --sir-part resampler=systematic
{ head -1 "$work/frames.csv"; sed -n 30p "$work/frames.csv"; sed -n 20p "$work/frames.csv"; sed -n 31p "$work/frames.csv"; } >"$work/back.csv"
"$niw" track "$work/back.csv" --seed-filter -o "$work/back_out.csv" 2>"$work/err.txt"
check "time going backwards: exit 0, frame skipped" sh -c "test \$? -eq 0 && grep -q 'skipped 1' '$work/err.txt'"
check "time going backwards: one row per frame" test "$(wc -l <"$work/back_out.csv")" -eq 4

echo "track_cli: $fails failed"
[ "$fails" -eq 0 ]
