#!/usr/bin/env bash
# `niw dtw` as docs/formats.md, the command line states it: --help; the textbook case (X =
# 5,12,6,10,6,5,13, Y = 11,6,9,4, threshold 15 -> rows 0,0,0,12 and 0,1,4,4); every
# reported match against a brute-force Python reference on random signals (each cost is
# the DTW of that subsequence, and it is the best subsequence ending in its
# neighbourhood SPRING weighs: see below); multichannel signals, stdin and -o, a template's own threshold;
# `niw dtw train`; and one-line errors with a non-zero exit for bad input.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

# --- help ------------------------------------------------------------------------------
"$niw" dtw --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
check "--help shows usage" grep -q "^usage: niw dtw --template" "$work/help.txt"
for opt in --template --threshold --normalise --weight --max-stretch --min-length --max-length -o; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done
check "niw --help lists dtw and dtw train" sh -c "'$niw' --help | grep -q '^  niw dtw  ' && '$niw' --help | grep -q '^  niw dtw train '"
"$niw" dtw train --help >"$work/help-train.txt" 2>&1
check "dtw train --help" grep -q "^usage: niw dtw train" "$work/help-train.txt"

# --- the textbook case -------------------------------------------------------------------
printf 'value\n5\n12\n6\n10\n6\n5\n13\n' >"$work/x.csv"
printf '11\n6\n9\n4\n' >"$work/y.csv"
"$niw" dtw --template "$work/y.csv" --threshold 15 "$work/x.csv" >"$work/m.csv" 2>/dev/null
check "textbook: exit 0" test $? -eq 0
check "textbook: exactly the rows 0,0,0,12 and 0,1,4,4" \
  test "$(cat "$work/m.csv")" = "$(printf 'template,start,end,cost\n0,0,0,12\n0,1,4,4')"
check "textbook: stdin and -o" sh -c "'$niw' dtw --template '$work/y.csv' --threshold 15 - -o '$work/m2.csv' <'$work/x.csv' 2>/dev/null && cmp -s '$work/m.csv' '$work/m2.csv'"
for k in scalar sse2; do
  check "textbook: --kernel $k" sh -c "'$niw' dtw --kernel $k --template '$work/y.csv' --threshold 15 '$work/x.csv' 2>/dev/null | cmp -s - '$work/m.csv'"
done
# The threshold from the template's own settings comment.
{ echo "# niw-dtw name=y threshold=15"; cat "$work/y.csv"; } >"$work/y15.csv"
check "textbook: the template's own threshold" sh -c "'$niw' dtw --template '$work/y15.csv' '$work/x.csv' 2>/dev/null | cmp -s - '$work/m.csv'"
check "--threshold overrides the template's" sh -c "'$niw' dtw --template '$work/y15.csv' --threshold 5 '$work/x.csv' 2>/dev/null | grep -qx '0,1,4,4' && ! '$niw' dtw --template '$work/y15.csv' --threshold 5 '$work/x.csv' 2>/dev/null | grep -q '^0,0,0,'"

# --- against brute force -------------------------------------------------------------------
/usr/bin/python3 - "$work" <<'PY'
import random, sys
w = sys.argv[1]
rnd = random.Random(5)
for case in range(6):
    k = 1 if case < 4 else 2
    n, m = rnd.randint(60, 200), rnd.randint(3, 12)
    rows = lambda L: [[rnd.randint(0, 9) for _ in range(k)] for _ in range(L)]
    x, t1, t2 = rows(n), rows(m), rows(rnd.randint(3, 8))
    def write(path, r, header):
        with open(path, 'w') as f:
            if header: f.write(','.join(['value'] if k == 1 else [f'ch{c}' for c in range(k)]) + '\n')
            for v in r: f.write(','.join(map(str, v)) + '\n')
    write(f'{w}/bf{case}.x.csv', x, case % 2 == 0)
    write(f'{w}/bf{case}.t1.csv', t1, True)
    write(f'{w}/bf{case}.t2.csv', t2, False)
    open(f'{w}/bf{case}.threshold', 'w').write(str(rnd.choice([4, 8, 12, 20]) * k))
PY
bf_ok=1
for case in 0 1 2 3 4 5; do
  "$niw" dtw --template "$work/bf$case.t1.csv" --template "$work/bf$case.t2.csv" --threshold "$(cat "$work/bf$case.threshold")" \
    --reported "$work/bf$case.x.csv" >"$work/bf$case.m.csv" 2>/dev/null || bf_ok=0
done
check "random signals: niw dtw runs" test $bf_ok -eq 1
/usr/bin/python3 - "$work" >"$work/bf.txt" <<'PY'
import csv, sys
w = sys.argv[1]
def rows(path):
    out = []
    for line in open(path).read().split('\n'):
        line = line.strip()
        if not line: continue
        try: out.append([float(v) for v in line.split(',')])
        except ValueError: pass
    return out
def dtw(a, b):   # full DTW, both ends anchored, cost sum_c |a - b|, steps of weight 1
    INF = float('inf'); n, m = len(a), len(b)
    D = [[INF] * (m + 1) for _ in range(n + 1)]; D[0][0] = 0
    for i in range(1, n + 1):
        for j in range(1, m + 1):
            D[i][j] = min(D[i-1][j], D[i][j-1], D[i-1][j-1]) + sum(abs(p - q) for p, q in zip(a[i-1], b[j-1]))
    return D[n][m]
def best_from(a, b):   # min over ends of DTW(a[0..end], b), the start anchored at a[0]
    INF = float('inf'); m = len(b)
    prev = [0.0] + [INF] * m; best = INF
    for i in range(1, len(a) + 1):
        cur = [INF] * (m + 1)
        for j in range(1, m + 1):
            cur[j] = min(prev[j], cur[j-1], prev[j-1]) + sum(abs(p - q) for p, q in zip(a[i-1], b[j-1]))
        best = min(best, cur[m]); prev = cur
    return best
bad = checked = 0
for case in range(6):
    x = rows(f'{w}/bf{case}.x.csv'); ts = [rows(f'{w}/bf{case}.t1.csv'), rows(f'{w}/bf{case}.t2.csv')]
    thr = float(open(f'{w}/bf{case}.threshold').read())
    last_end, last_at = [-1, -1], [0, 0]
    for r in csv.DictReader(open(f'{w}/bf{case}.m.csv')):
        ti, s, e, c, at = int(r['template']), int(r['start']), int(r['end']), float(r['cost']), int(r['at'])
        checked += 1
        ref = dtw(x[s:e + 1], ts[ti])
        if abs(ref - c) > 1e-3 or c > thr: bad += 1; print(f'case {case}: {r} brute force {ref}')
        if s <= last_end[ti]: bad += 1; print(f'case {case}: overlap {r}')
        # the SPRING rule's neighbourhood: no subsequence that starts after the previous
        # match, overlaps this one and ends while it was the candidate (from its start, and
        # from the previous report on, until it was reported) costs less
        worse = [(s0, e0) for s0 in range(last_end[ti] + 1, e + 1)
                 for e0 in range(max(s0, s, last_at[ti]), min(at, len(x)))
                 if dtw(x[s0:e0 + 1], ts[ti]) < c - 1e-3]
        if worse:
            bad += 1; print(f'case {case}: x{list(worse[0])} beats the match {r}')
        last_end[ti], last_at[ti] = e, at
print(f'checked={checked} bad={bad}')
PY
check "random signals: every match is exact against brute force ($(tail -n 1 "$work/bf.txt"))" \
  sh -c "grep -q '^checked=[1-9][0-9]* bad=0$' '$work/bf.txt'"

# --- multichannel -------------------------------------------------------------------
printf 'a,b\n0,0\n5,1\n6,2\n0,0\n' >"$work/mc.x.csv"
printf 'a,b\n5,1\n6,2\n' >"$work/mc.t.csv"
check "multichannel: 0,1,2,0" sh -c "'$niw' dtw --template '$work/mc.t.csv' --threshold 1 '$work/mc.x.csv' 2>/dev/null | grep -qx '0,1,2,0'"
check "multichannel: channel count must agree" sh -c "! '$niw' dtw --template '$work/y.csv' --threshold 1 '$work/mc.x.csv' 2>/dev/null"

# --- training ------------------------------------------------------------------------
printf 'value\n0\n0\n3\n9\n3\n0\n0\n' >"$work/e1.csv"
printf 'value\n0\n3\n8\n8\n3\n0\n' >"$work/e2.csv"
printf 'value\n0\n4\n9\n4\n0\n0\n' >"$work/e3.csv"
printf 'value\n0\n1\n0\n1\n0\n1\n0\n' >"$work/r1.csv"
"$niw" dtw train --example "$work/e1.csv" --example "$work/e2.csv" --example "$work/e3.csv" --reject "$work/r1.csv" \
  --name bump -o "$work/bump.csv" 2>"$work/train.log"
check "train: exit 0" test $? -eq 0
check "train: settings comment" grep -q '^# niw-dtw name=bump threshold=' "$work/bump.csv"
check "train: the template finds the examples" sh -c "'$niw' dtw --template '$work/bump.csv' '$work/e2.csv' 2>/dev/null | grep -q '^0,'"
check "train: not the rejected" sh -c "test \$('$niw' dtw --template '$work/bump.csv' '$work/r1.csv' 2>/dev/null | wc -l) -eq 1"
for m in dba medoid; do
  check "train: --method $m" "$niw" dtw train --method $m --example "$work/e1.csv" --example "$work/e2.csv" -o "$work/b-$m.csv" 2>/dev/null
done
err1() {  # err1 NAME CMD...: fails with exit != 0 and one line on stderr
  local name=$1; shift
  "$@" >/dev/null 2>"$work/err.txt"
  local rc=$?
  check "$name: non-zero exit" test $rc -ne 0
  check "$name: one-line reason" test "$(wc -l <"$work/err.txt")" -eq 1
}
err1 "train: one example" "$niw" dtw train --example "$work/e1.csv" -o "$work/b.csv"

# --- bad input -------------------------------------------------------------------------
printf 'value\n' >"$work/empty.csv"
printf 'value\n1\nnan\n2\n' >"$work/nan.csv"
printf 'value\n1\n2\nx7\n3\n' >"$work/badrow.csv"
err1 "empty template" "$niw" dtw --template "$work/empty.csv" --threshold 1 "$work/x.csv"
err1 "NaN in a template" "$niw" dtw --template "$work/nan.csv" --threshold 1 "$work/x.csv"
check "NaN in a template: names the line" grep -q 'line 3' "$work/err.txt"
err1 "threshold 0" "$niw" dtw --template "$work/y.csv" --threshold 0 "$work/x.csv"
err1 "threshold -1" "$niw" dtw --template "$work/y.csv" --threshold -1 "$work/x.csv"
err1 "no threshold anywhere" "$niw" dtw --template "$work/y.csv" "$work/x.csv"
err1 "a bad signal row" "$niw" dtw --template "$work/y.csv" --threshold 1 "$work/badrow.csv"
check "a bad signal row: names line 4" grep -q 'line 4' "$work/err.txt"
err1 "no template" "$niw" dtw --threshold 1 "$work/x.csv"
err1 "missing signal file" "$niw" dtw --template "$work/y.csv" --threshold 1 "$work/nope.csv"
err1 "unknown option" "$niw" dtw --template "$work/y.csv" --threshold 1 --frob "$work/x.csv"
err1 "bad --normalise" "$niw" dtw --template "$work/y.csv" --threshold 1 --normalise huh "$work/x.csv"
err1 "body-weight with no still stretch" "$niw" dtw --template "$work/y.csv" --threshold 1 --normalise body-weight "$work/x.csv"
check "NaN in the signal is skipped, counted" sh -c "'$niw' dtw --template '$work/y.csv' --threshold 15 '$work/nan.csv' 2>&1 >/dev/null | grep -q 'skipped=1'"
[ "$fails" -eq 0 ]
