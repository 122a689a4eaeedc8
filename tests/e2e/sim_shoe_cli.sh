#!/usr/bin/env bash
# `niw sim shoe` as a user meets it: --help, one-line errors for bad input, the same bytes
# for the same walk, ground truth that agrees with the FSR model and with the bytes sent,
# a CSV profile, the calibration press, and the pty paced to real time.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap 'rm -rf "$work"; [ -n "${simpid:-}" ] && kill "$simpid" 2>/dev/null' EXIT

# --- help -----------------------------------------------------------------------------
"$niw" sim shoe --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
for opt in --baud --seconds --protocol --profile --cadence --mass --seed -o --pty --wait-reader \
           --linger --truth --press --press-points --firmware; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done

# --- bad input: non-zero exit, one line on stderr naming the problem, nothing on stdout -
printf 't,left_heel,left_toe,right_heel,right_toe\n0,1,2,3\n' >"$work/short.csv"
printf 't,left_heel,left_toe,right_heel,right_toe\n0,1,2,3,4\n1,1,-2,3,4\n' >"$work/negative.csv"
bad() {  # bad WORD-IN-MESSAGE ARGS...
  local word=$1; shift
  "$niw" sim shoe "$@" >"$work/bad.out" 2>"$work/bad.err"
  local rc=$? lines
  lines=$(grep -c '' "$work/bad.err")
  check "bad input ($*) exits non-zero" test "$rc" -ne 0
  check "bad input ($*) prints one line" test "$lines" -eq 1
  check "bad input ($*) names the problem ($word)" grep -qi -- "$word" "$work/bad.err"
  check "bad input ($*) writes no bytes" test ! -s "$work/bad.out"
}
bad "baud" --baud 12345 --seconds 1
bad "baud" --baud fast --seconds 1
bad "baud" --seconds 1
bad "seconds" --baud 9600 --seconds -1
bad "seconds" --baud 9600 --seconds nan
bad "seconds" --baud 9600
bad "protocol" --baud 9600 --seconds 1 --protocol morse
bad "nope.elf" --baud 9600 --seconds 1 --firmware "$work/nope.elf"
printf 'not an elf' >"$work/junk.elf"
bad "junk.elf" --baud 9600 --seconds 1 --firmware "$work/junk.elf"
bad "115200" --baud 115200 --seconds 1 --firmware "$top/build/firmware/shoe-binary-9600.elf"
bad "line 2" --baud 9600 --seconds 1 --profile "$work/short.csv"
bad "negative" --baud 9600 --seconds 1 --profile "$work/negative.csv"
bad "missing.csv" --baud 9600 --seconds 1 --profile "$work/missing.csv"
bad "--frobnicate" --baud 9600 --seconds 1 --frobnicate
bad "cadence" --baud 9600 --seconds 1 --cadence 0
bad "--pty" --baud 9600 --seconds 1 --pty -o "$work/x.bin"

# --- determinism ------------------------------------------------------------------------
"$niw" sim shoe --baud 115200 --seconds 3 --seed 7 -o "$work/a.bin" 2>/dev/null
"$niw" sim shoe --baud 115200 --seconds 3 --seed 7 >"$work/b.bin" 2>/dev/null
"$niw" sim shoe --baud 115200 --seconds 3 --seed 8 -o "$work/c.bin" 2>/dev/null
check "same seed, same bytes (file and stdout)" cmp -s "$work/a.bin" "$work/b.bin"
check "other seed, other bytes" bash -c "! cmp -s '$work/a.bin' '$work/c.bin'"
check "3 s at 115200 baud is about 32 kB" test "$(wc -c <"$work/a.bin")" -gt 31000

# --- ground truth -----------------------------------------------------------------------
. "$top/tests/e2e/sim_lib.sh"
model=$fsr_model_awk
"$niw" sim shoe --baud 115200 --seconds 3 --seed 7 -o "$work/t.bin" --truth "$work/t.csv" 2>"$work/t.err"
check "truth run gives the same bytes" cmp -s "$work/a.bin" "$work/t.bin"
check "truth header" test "$(head -n 1 "$work/t.csv")" = "t,f0,f1,f2,f3,c0,c1,c2,c3"
frames=$(sed -n 's/.* frames=\([0-9]*\).*/\1/p' "$work/t.err")
check "one truth row per frame sent ($frames)" test "$(($(grep -c '' "$work/t.csv") - 1))" -eq "$frames"
check "truth codes within 1 LSB of the FSR model" awk -F, "$model"'
  NR > 1 { for (ch = 0; ch < 4; ch++) { d = $(6 + ch) - code(ch, $(2 + ch)); if (d > 1 || d < -1) { print NR, ch, d; exit 1 } ; n++; exact += (d == 0) } }
  END { printf "  %d codes, %.1f%% exact\n", n, 100 * exact / n; exit (n > 1000 && exact > 0.9 * n) ? 0 : 1 }' "$work/t.csv"
# Once the UART's queue (one frame) has filled, each frame starts one frame time (8 bytes of
# 11 bit-times at 117647 bit/s) after the last.
check "truth times rise by one frame period" awk -F, 'NR > 6 { d = $1 - p; if (d < 0.00074 || d > 0.00076) { print NR, d; exit 1 } } { p = $1 }' "$work/t.csv"
check "walking loads every sensor to tens of newtons" awk -F, 'NR > 1 { for (i = 2; i <= 5; i++) if ($i > m[i]) m[i] = $i }
  END { for (i = 2; i <= 5; i++) if (m[i] < 15 || m[i] > 60) exit 1 }' "$work/t.csv"
# The bytes carry the truth's codes, frame by frame.
shoe_samples "$work/t.bin" >"$work/t.samples"
check "bytes sent carry the truth codes" awk -F'[ ,]' 'NR == FNR { ch[NR] = $1; v[NR] = $2; next }
  FNR > 1 { for (c = 0; c < 4; c++) { k = 4 * (FNR - 2) + c + 1; if (ch[k] != c || v[k] != $(6 + c)) { print FNR; exit 1 } } }' \
  "$work/t.samples" "$work/t.csv"

# And `niw fsr decode` reads the same frames out of them (docs/formats.md, the command line).
"$niw" fsr decode "$work/t.bin" >"$work/t.decoded" 2>/dev/null
check "niw fsr decode gives the truth codes" awk -F, 'NR == FNR { c[FNR] = $6 "," $7 "," $8 "," $9; n = FNR; next }
  FNR > 1 { if ($2 "," $3 "," $4 "," $5 != c[FNR]) { print FNR; exit 1 } ; m = FNR } END { exit (m == n) ? 0 : 1 }' \
  "$work/t.csv" "$work/t.decoded"

# --- a CSV profile ----------------------------------------------------------------------
printf 't,left_heel,left_toe,right_heel,right_toe\n0,0,0,0,0\n1,40,20,10,5\n' >"$work/ramp.csv"
"$niw" sim shoe --baud 57600 --seconds 1.5 --profile "$work/ramp.csv" -o /dev/null --truth "$work/r.csv" 2>/dev/null
# t is channel 0's conversion; channel 3's comes up to a frame (1.5 ms) later.
check "CSV profile: forces interpolated and held" awk -F, 'NR > 1 {
  t = $1; e0 = (t < 1 ? 40 * t : 40); e3 = (t < 1 ? 5 * t : 5)
  if ($2 - e0 > 1e-5 || e0 - $2 > 1e-5 || $5 < e3 - 1e-5 || $5 > e3 + 5 * 0.0015) { print NR; exit 1 } }' "$work/r.csv"
check "CSV profile: codes within 1 LSB of the model" awk -F, "$model"'
  NR > 1 { for (ch = 0; ch < 4; ch++) { d = $(6 + ch) - code(ch, $(2 + ch)); if (d > 1 || d < -1) exit 1 } }' "$work/r.csv"

# --- the calibration press --------------------------------------------------------------
"$niw" sim shoe --baud 115200 --press "$work/press.csv" 2>/dev/null
check "press header" test "$(head -n 1 "$work/press.csv")" = "channel,force,adc"
check "press: 60 rows per channel" test "$(awk -F, 'NR > 1 { n[$1]++ } END { print n[0], n[1], n[2], n[3] }' "$work/press.csv")" = "60 60 60 60"
check "press: force up, code never down, model within 1 LSB" awk -F, "$model"'
  NR > 1 { if ($1 == pc && ($2 <= pf || $3 < pa)) exit 1; d = $3 - code($1, $2); if (d > 1 || d < -1) exit 1; pc = $1; pf = $2; pa = $3 }' \
  "$work/press.csv"
check "press: spans most of the ADC range" awk -F, 'NR > 1 { if (!($1 in lo)) lo[$1] = $3; hi[$1] = $3 } END { for (c in lo) if (hi[c] - lo[c] < 700) exit 1 }' "$work/press.csv"
"$niw" sim shoe --baud 9600 --protocol ascii --press "$work/press-ascii.csv" --press-points 20 -o "$work/press.txt" 2>/dev/null
check "press through the ASCII firmware at 9600" test "$(grep -c '' "$work/press-ascii.csv")" -eq 81
check "press bytes go to -o" test -s "$work/press.txt"

# --- the pty: the same bytes as the file, through a real pseudo-terminal --------------
"$niw" sim shoe --baud 115200 --seconds 1 --seed 3 -o "$work/p-file.bin" 2>/dev/null
"$niw" sim shoe --baud 115200 --seconds 1 --seed 3 --pty 2>"$work/pty.err" &
simpid=$!
dev=""
for _ in $(seq 100); do
  dev=$(sed -n 's/^niw sim shoe: pty //p' "$work/pty.err")
  [ -n "$dev" ] && break
  sleep 0.05
done
check "--pty prints its device" test -c "$dev"
timeout 20 cat "$dev" >"$work/p-pty.bin" 2>/dev/null
wait "$simpid"
check "--pty exits 0" test $? -eq 0
simpid=""
check "--pty carries exactly the bytes of the file" cmp -s "$work/p-file.bin" "$work/p-pty.bin"
check "--pty prints the summary" grep -q 'bytes=' "$work/pty.err"

echo "$fails failed"
[ "$fails" -eq 0 ]
