#!/usr/bin/env bash
# A long shoe stream with about 1% of its bytes corrupted (bit flips, lost and inserted
# bytes, spaced so that each one's effect is known from the protocol alone) through
# `niw fsr decode`, from a file and from stdin in small writes: the decoder resynchronises
# within one frame, every frame the corruption left intact comes out exactly, the
# counters are exactly the predicted ones, and nothing crashes. The stream and the
# prediction come from the unit test that checks the same on the core
# (FsrDecoder.SpacedCorruptionGivesExactlyThePredictedFramesAndCounters); a second,
# dense corruption is checked for survival and consistent counters.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap 'rm -rf "$work"' EXIT

NIW_CORRUPT_STREAM_DIR=$work "$top/build/tests/unit_tests_asan" \
  --gtest_filter=FsrDecoder.SpacedCorruptionGivesExactlyThePredictedFramesAndCounters >"$work/gtest.log" 2>&1
check "the generator (unit test) passes" test $? -eq 0
check "a stream was written" test -s "$work/stream.bin"
frames_want=$(($(grep -c '' "$work/expected.csv") - 1))
check "most frames survive ($frames_want)" test "$frames_want" -gt 50000

counters() { sed -n 's/^niw fsr decode: \(frames .*\)$/\1/p' "$1"; }

# --- from the file --------------------------------------------------------------------
"$niw" fsr decode "$work/stream.bin" >"$work/out.csv" 2>"$work/err.txt"
check "decode exits 0" test $? -eq 0
check "header" test "$(head -n 1 "$work/out.csv")" = "t,ch0,ch1,ch2,ch3"
check "every intact frame decodes exactly, nothing else comes out" \
  cmp -s <(tail -n +2 "$work/out.csv" | cut -d, -f2-) <(tail -n +2 "$work/expected.csv")
check "counters are the predicted ones" test "$(counters "$work/err.txt")" = "$(cat "$work/expected_counters.txt")"
check "stderr is the counters line only" test "$(grep -c '' "$work/err.txt")" -eq 1
# t is the frame's index over the default rate (117647 bit/s / 10 / 8 frames per second).
check "t = index / 1470.588" awk -F, 'NR > 1 { want = (NR - 2) / (16e6 / 136 / 80)
  if ($1 - want > 0.0000006 || want - $1 > 0.0000006) { print "row " NR ": " $1 " != " want; bad = 1; exit } }
  END { exit bad }' "$work/out.csv"

# --- the same bytes through stdin, written in odd-sized pieces ------------------------
dd if="$work/stream.bin" bs=13 status=none | "$niw" fsr decode - >"$work/stdin.csv" 2>"$work/stdin.err"
check "stdin decode exits 0" test $? -eq 0
check "stdin gives the same CSV" cmp -s "$work/out.csv" "$work/stdin.csv"
check "stdin gives the same counters" test "$(counters "$work/stdin.err")" = "$(cat "$work/expected_counters.txt")"

# --- dense corruption (every ~20th byte hit, events overlapping): survives, consistent -
/usr/bin/python3 - "$work/stream.bin" "$work/dense.bin" <<'PY'
import random, sys
data = bytearray(open(sys.argv[1], 'rb').read())
rng = random.Random(17)
out = bytearray()
for b in data:
    r = rng.random()
    if r < 0.017: continue                                   # lost
    if r < 0.034: out.append(rng.randrange(256))             # inserted
    out.append(b ^ (1 << rng.randrange(8)) if r > 0.983 else b)  # flipped
open(sys.argv[2], 'wb').write(out)
PY
"$niw" fsr decode "$work/dense.bin" >"$work/dense.csv" 2>"$work/dense.err"
check "dense corruption: exits 0" test $? -eq 0
read -r f b d p bl r < <(counters "$work/dense.err" | sed 's/[a-z ]*\([0-9][0-9]*\)/\1 /g; s/,//g')
size=$(stat -c %s "$work/dense.bin")
rows=$(($(grep -c '' "$work/dense.csv") - 1))
check "dense corruption: bytes counted ($b = $size)" test "$b" -eq "$size"
check "dense corruption: one row per frame ($rows = $f)" test "$rows" -eq "$f"
check "dense corruption: 8 x frames + dropped = bytes" test $((8 * f + d)) -eq "$b"
check "dense corruption: parity errors seen ($p)" test "$p" -gt 100
check "dense corruption: codes are 10-bit" awk -F, 'NR > 1 && ($2 > 1023 || $3 > 1023 || $4 > 1023 || $5 > 1023) { exit 1 }' "$work/dense.csv"

echo "$fails failed"
[ "$fails" -eq 0 ]
