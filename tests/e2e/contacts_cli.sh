#!/usr/bin/env bash
# `niw contacts` as a user meets it: --help, frames from `niw sim floor` in, contacts out
# (one id per stance of each foot, never one id for two stances or feet, positions at the
# simulator's exact pressure centroids), stdin and -o, the options, and one-line errors
# naming the line for bad input.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

# --- help -----------------------------------------------------------------------------
"$niw" contacts --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
check "--help shows usage" grep -q "^usage: niw contacts" "$work/help.txt"
for opt in -o --rate --median --lowpass --gate --no-rezero --threshold --gate-m --max-missing; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done
check "niw --help lists contacts" sh -c "'$niw' --help | grep -q '^  niw contacts '"

# --- simulated walks: ids per stance, positions against the exact centroids ----------
judge() {  # judge NAME FEET: contacts.csv against truth*.csv and centroids.csv in $work/NAME
  /usr/bin/python3 - "$work/$1" "$2" <<'PY'
import csv, math, sys
d, feet = sys.argv[1], int(sys.argv[2])
truth = {}                                 # t -> [(x, y, contact)] per foot
for k, name in enumerate(['truth.csv', 'truth2.csv'][:feet // 2]):
    for r in csv.DictReader(open(f'{d}/{name}')):
        t = round(float(r['t']), 6)
        row = truth.setdefault(t, [None] * feet)
        for s, side in enumerate(('left', 'right')):
            row[2 * k + s] = (float(r[side + '_x']), float(r[side + '_y']), r[side + '_contact'] == '1')
times = sorted(truth)
cent = {}                                  # (t, foot) -> (x, y, force)
for r in csv.DictReader(open(f'{d}/centroids.csv')):
    cent[(round(float(r['t']), 6), int(r['foot']))] = (float(r['x']), float(r['y']), float(r['force']))
# Stances: maximal runs of a foot's contact flag.
stance, count = {}, [0] * feet
for k in range(feet):
    on = False
    for t in times:
        c = truth[t][k][2]
        if c and not on: count[k] += 1
        on = c
        if c: stance[(t, k)] = count[k] - 1
rows = {}
for r in csv.DictReader(open(f'{d}/contacts.csv')):
    rows.setdefault(round(float(r['t']), 6), []).append((int(r['id']), float(r['x']), float(r['y']), float(r['force'])))
errors, id_st, st_id, peak = [], {}, {}, {}
for (t, k), s in stance.items():
    if (t, k) in cent: peak[(k, s)] = max(peak.get((k, s), 0.0), cent[(t, k)][2])
side = 0.13 + 0.02                         # half a sole and a margin: fully on the floor
for i, t in enumerate(times):
    for (cid, x, y, f) in rows.get(t, []):
        if not (0 <= cid < 2 ** 24): errors.append(f't={t}: id {cid} out of range')
        best = None                        # the foot in stance nearest, frames i-2 .. i
        for j in range(max(0, i - 2), i + 1):
            for k in range(feet):
                tj = times[j]
                if (tj, k) not in stance or (tj, k) not in cent: continue
                cx, cy, _ = cent[(tj, k)]
                dist = math.hypot(x - cx, y - cy)
                if dist < 0.15 and (best is None or dist < best[0]): best = (dist, k, stance[(tj, k)])
        if best is None:
            errors.append(f't={t}: contact {cid} at ({x:.3f}, {y:.3f}) is near no foot'); continue
        id_st.setdefault(cid, set()).add(best[1:])
        st_id.setdefault(best[1:], set()).add(cid)
    if i < 2: continue
    tm = times[i - 1]                      # the median of three: one frame behind
    for k in range(feet):
        ok = all((times[j], k) in stance and (times[j], k) in cent and cent[(times[j], k)][2] > 100
                 and stance[(times[j], k)] == stance.get((tm, k)) for j in (i - 2, i - 1, i))
        fx, fy, _ = truth[tm][k]
        if not ok or not (side <= fx <= 1.8288 - side and side <= fy <= 1.8288 - side): continue
        cx, cy, _ = cent[(tm, k)]
        ids = st_id.get((k, stance[(tm, k)]), set())
        dist = min([math.hypot(x - cx, y - cy) for (cid, x, y, f) in rows.get(t, []) if cid in ids] or [9])
        if dist > 0.02: errors.append(f't={t}: foot {k} is {dist:.3f} m from its contact')
for cid, s in id_st.items():
    if len(s) != 1: errors.append(f'id {cid} covers {sorted(s)}')
seen = 0
for ks, p in peak.items():
    if p <= 100: continue
    seen += 1
    if len(st_id.get(ks, ())) != 1: errors.append(f'foot {ks[0]} stance {ks[1]} has ids {sorted(st_id.get(ks, ()))}')
if seen < 6: errors.append(f'only {seen} stances')
for e in errors[:10]: print('   ', e)
sys.exit(1 if errors else 0)
PY
}

for script in cross diagonal two-walkers; do
  d=$work/$script; mkdir -p "$d"
  extra=(); feet=2
  [ "$script" = two-walkers ] && { extra=(--truth2 "$d/truth2.csv"); feet=4; }
  "$niw" sim floor --script "$script" --seconds 8 --seed 3 -o "$d/frames.csv" --truth "$d/truth.csv" \
    --centroids "$d/centroids.csv" "${extra[@]}" 2>/dev/null
  "$niw" contacts "$d/frames.csv" -o "$d/contacts.csv" 2>"$d/err.txt"
  check "$script: exits 0" test $? -eq 0
  check "$script: header" test "$(head -n 1 "$d/contacts.csv")" = "t,id,x,y,force"
  check "$script: summary line on stderr" grep -q "^niw contacts: frames 800," "$d/err.txt"
  check "$script: one id per stance, positions within 2 cm" judge "$script" "$feet"
done

# --- stdin, stdout and options --------------------------------------------------------
d=$work/cross
"$niw" contacts - <"$d/frames.csv" >"$work/stdin.csv" 2>/dev/null
check "stdin and stdout give what a file and -o give" cmp -s "$work/stdin.csv" "$d/contacts.csv"
"$niw" contacts --rate 100 --median 3 --gate 0.5 --threshold 20 --gate-m 0.35 --max-missing 2 \
  "$d/frames.csv" >"$work/defaults.csv" 2>/dev/null
check "the defaults spelt out change nothing" cmp -s "$work/defaults.csv" "$d/contacts.csv"
"$niw" contacts --threshold 400 "$d/frames.csv" >"$work/high.csv" 2>/dev/null
check "--threshold drops lightly loaded tiles" test "$(wc -l <"$work/high.csv")" -lt "$(wc -l <"$d/contacts.csv")"
"$niw" contacts --median 1 --lowpass 10 --no-rezero --gate 0 --max-missing 0 "$d/frames.csv" >"$work/opts.csv" 2>/dev/null
check "filter options run" test "$(wc -l <"$work/opts.csv")" -gt 100
# An empty floor: header only.
/usr/bin/python3 -c "
print('t,' + ','.join('s%d' % i for i in range(144)))
for n in range(5): print('%g,' % (n / 50) + ','.join(['0'] * 144))" >"$work/empty.csv"
"$niw" contacts "$work/empty.csv" >"$work/empty.out" 2>"$work/empty.err"
check "empty floor: header only" test "$(cat "$work/empty.out")" = "t,id,x,y,force"
check "empty floor: the rate from the t column" grep -q "rate 50 Hz" "$work/empty.err"

# --- bad input: non-zero exit, one line on stderr naming the problem ------------------
bad() {  # bad WORD-IN-MESSAGE ARGS...
  local word=$1; shift
  "$niw" contacts "$@" >"$work/bad.out" 2>"$work/bad.err"
  local rc=$?
  check "bad input ($word) exits non-zero" test "$rc" -ne 0
  check "bad input ($word) prints one line" test "$(grep -c '' "$work/bad.err")" -eq 1
  check "bad input ($word) names the problem" grep -q -- "$word" "$work/bad.err"
}
head -n 4 "$d/frames.csv" >"$work/short.csv"
sed -n "5,7p" "$d/frames.csv" | sed "3s/,[^,]*$//" >>"$work/short.csv"
bad "short.csv line 7" "$work/short.csv"
head -n 3 "$d/frames.csv" >"$work/long.csv"; head -n 3 "$d/frames.csv" | tail -n 1 | sed 's/$/,1/' >>"$work/long.csv"
bad "long.csv line 4" "$work/long.csv"
head -n 5 "$d/frames.csv" | sed '5s/,[^,]*,/,oops,/' >"$work/word.csv"
bad "word.csv line 5" "$work/word.csv"
head -n 6 "$d/frames.csv" | sed '6s/,[^,]*$/,nan/' >"$work/nan.csv"
bad "nan.csv line 6" "$work/nan.csv"
head -n 6 "$d/frames.csv" | sed '2s/^[^,]*,/inf,/' >"$work/inf.csv"
bad "inf.csv line 2" "$work/inf.csv"
printf 't,ch0,ch1\n0,1,2\n' >"$work/header.csv"
bad "header" "$work/header.csv"
: >"$work/none.csv"
bad "empty" "$work/none.csv"
bad "cannot open" "$work/missing.csv"
bad "no input"
bad "unknown option" --frobnicate "$d/frames.csv"
bad "--median" --median 4 "$d/frames.csv"
bad "--rate" --rate -5 "$d/frames.csv"
bad "lowpass" --lowpass 60 "$d/frames.csv"
bad "--max-missing" --max-missing x "$d/frames.csv"
bad "gate_m" --gate-m 0 "$d/frames.csv"
bad "tile_threshold" --threshold -1 "$d/frames.csv"

[ "$fails" -eq 0 ] && echo "contacts_cli: all passed" || echo "contacts_cli: $fails failed"
exit $((fails > 0))
