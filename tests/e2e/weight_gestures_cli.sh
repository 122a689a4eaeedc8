#!/usr/bin/env bash
# Weight gestures end to end (seed sections 2.1.5 and 2.2.2): sessions from
# `niw sim floor` (the floor's total normal force, --total), matched by `niw dtw` with
# the shipped templates patches/templates/crouch.csv and jump.csv. Crouches and jumps
# performed faster, slower, deeper, shallower, with pauses, by lighter and heavier users
# and with more sensor noise must be detected (each true gesture, from --events, matched
# by the right template within it; the other template silent); walking, standing and
# shifting weight must be rejected. Prints precision and recall per gesture and requires
# both >= 0.9 overall. TEMPLATES=DIR tries other templates.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
templates=${TEMPLATES:-$top/patches/templates}
crouch=$templates/crouch.csv jump=$templates/jump.csv
check "shipped crouch template" test -s "$crouch"
check "shipped jump template" test -s "$jump"
check "templates carry body-weight settings" sh -c "grep -q '^# niw-dtw name=crouch .*normalisation=body_weight' '$crouch' &&
  grep -q '^# niw-dtw name=jump .*normalisation=body_weight' '$jump'"
# Every template in the folder (crouch.csv, its fast and slow tempos, jump.csv), matched
# together; a match counts for the gesture its template names (crouch-fast: crouch).
tpl_args=() tpl_names=()
for f in "$templates"/*.csv; do
  tpl_args+=(--template "$f")
  tpl_names+=("$(sed -n 's/^# niw-dtw name=\([^ ]*\).*/\1/p' "$f")")
done
echo "${tpl_names[*]}" >"$work/names"

# session NAME SCRIPT SECONDS [sim options...]: total force, events and matches in $work.
# The standing weight is estimated by niw dtw from the first still second, except for the
# walks (no still stretch): there the user's weight, 70 kg, is given as a user would.
session() {
  local name=$1 script=$2 seconds=$3; shift 3
  "$niw" sim floor --script "$script" --seconds "$seconds" "$@" --total "$work/$name.total.csv" \
    --events "$work/$name.events.csv" -o /dev/null 2>/dev/null || { echo "sim failed: $name"; return 1; }
  local weight=()
  case $script in cross | diagonal | two-walkers | turn) weight=(--weight 686.4655) ;; esac
  "$niw" dtw "${tpl_args[@]}" "${weight[@]}" "$work/$name.total.csv" \
    -o "$work/$name.matches.csv" 2>"$work/$name.log" || { echo "dtw failed: $name: $(cat "$work/$name.log")"; return 1; }
  echo "$name" >>"$work/sessions"
}

: >"$work/sessions"
for g in crouch jump; do
  session "$g-faster" $g 14 --gesture-speed 0.7 --seed 11
  session "$g-slower" $g 18 --gesture-speed 1.5 --seed 12
  session "$g-deeper" $g 14 --gesture-depth 1.3 --seed 13
  session "$g-shallower" $g 14 --gesture-depth 0.7 --seed 14
  session "$g-pause" $g 16 --gesture-pause 0.5 --seed 15
  session "$g-50kg" $g 14 --mass 50 --seed 16
  session "$g-100kg" $g 14 --mass 100 --seed 17
  session "$g-noise2" $g 14 --noise 2 --seed 18
done
session walk-cross cross 30 --seed 21
session walk-diagonal diagonal 30 --seed 22
session walk-two two-walkers 30 --seed 23
session stand stand 20 --seed 24
session shift shift 24 --seed 25

/usr/bin/python3 - "$work" "$top/README.md" <<'PY' >"$work/verdict.txt"
import csv, sys
work = sys.argv[1]
# template index -> gesture: the name before any dash (crouch-fast is a crouch)
tnames = [n.split('-')[0] for n in open(f'{work}/names').read().split()]
names = ['crouch', 'jump']
rate = 100.0
tp = {g: 0 for g in names}; fp = {g: 0 for g in names}; events_n = {g: 0 for g in names}; found_n = {g: 0 for g in names}
rows = []
for s in open(f'{work}/sessions').read().split():
    n = len(open(f'{work}/{s}.total.csv').read().split()) - 1
    ev = [(r['name'], float(r['start']) * rate, float(r['end']) * rate) for r in csv.DictReader(open(f'{work}/{s}.events.csv'))]
    full = [e for e in ev if e[2] < n]           # gestures the session holds whole
    part = [e for e in ev if e[2] >= n]
    found = [False] * len(full)
    ses_fp = 0
    # Several templates of one gesture (the crouch's tempos) may match one performance:
    # overlapping matches of the same gesture are one detection, as a spotter reports it.
    merged = []
    for r in sorted(csv.DictReader(open(f'{work}/{s}.matches.csv')), key=lambda r: int(r['start'])):
        g, a, b = tnames[int(r['template'])], int(r['start']), int(r['end'])
        same = [m for m in merged if m[0] == g and a <= m[2] and m[1] <= b]
        if same: same[0][1], same[0][2] = min(a, same[0][1]), max(b, same[0][2])
        else: merged.append([g, a, b])
    for g, a, b in merged:
        mid = (a + b) / 2
        # the right gesture's event holds the match's middle, and the match covers at
        # least half of the event
        hit = [i for i, (name, s0, e0) in enumerate(full)
               if name == g and s0 <= mid <= e0 and min(b, e0) - max(a, s0) >= 0.5 * (e0 - s0)]
        if hit and not found[hit[0]]:
            found[hit[0]] = True; tp[g] += 1
        elif any(s0 - 50 <= b and a <= e0 + 50 for (_, s0, e0) in part):
            pass                                   # a gesture cut short by the session's end
        else:
            fp[g] += 1; ses_fp += 1
    for (name, _, _), f in zip(full, found):
        events_n[name] += 1; found_n[name] += f
    rows.append((s, len(full), sum(found), ses_fp))
print('session,gestures,detected,false_matches')
for r in rows: print(','.join(map(str, r)))
print()
print('| gesture | gestures | detected | false matches | recall | precision |')
print('|---|---|---|---|---|---|')
T = E = F = 0
for g in names:
    rec = found_n[g] / events_n[g] if events_n[g] else 1.0
    prec = tp[g] / (tp[g] + fp[g]) if tp[g] + fp[g] else 1.0
    print(f'| {g} | {events_n[g]} | {found_n[g]} | {fp[g]} | {rec:.3f} | {prec:.3f} |')
    T += tp[g]; E += events_n[g]; F += fp[g]
print(f'| all | {E} | {T} | {F} | {T / E:.3f} | {T / (T + F) if T + F else 1.0:.3f} |')
print(f'OVERALL recall={T / E:.4f} precision={T / (T + F) if T + F else 1.0:.4f}')
PY
cat "$work/verdict.txt"
recall=$(sed -n 's/^OVERALL recall=\([0-9.]*\) .*/\1/p' "$work/verdict.txt")
precision=$(sed -n 's/^OVERALL .*precision=\([0-9.]*\)$/\1/p' "$work/verdict.txt")
check "overall recall >= 0.9 ($recall)" /usr/bin/python3 -c "import sys; sys.exit(not float('${recall:-0}') >= 0.9)"
check "overall precision >= 0.9 ($precision)" /usr/bin/python3 -c "import sys; sys.exit(not float('${precision:-0}') >= 0.9)"
for s in walk-cross walk-diagonal walk-two stand shift; do
  check "$s rejected" sh -c "grep -q '^$s,0,0,0$' '$work/verdict.txt'"
done
[ "$fails" -eq 0 ]
