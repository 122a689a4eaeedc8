#!/usr/bin/env bash
# Seed Table 5.1 reproduced: the binary shoe firmware in simavr at each of the five rates.
# For each rate: the sample rate reached (samples in the byte stream over the simulated
# time), simavr's limit (it counts 11 bit-times per byte: 10/11 of a real UART's), the
# real-hardware limit (two bytes of ten bit-times per sample), and the seed's F_s. Fails
# if any rate reaches less than 99% of simavr's limit, or if the stream is not every
# conversion once, in channel order 0,1,2,3, with valid parity. Writes build/table51.txt.
# Also runs the ASCII firmware and checks that it prints sane `v0 v1 v2 v3` lines that
# carry exactly the codes the ADC produced.
set -euo pipefail
. "$(dirname "$0")/lib/common.sh"
trap 'rm -rf "$work"' EXIT
seconds=10
fail=0

. "$top/tests/e2e/sim_lib.sh"

seed_fs=(476 961 1923 2778 5882)
bauds=(9600 19200 38400 57600 115200)
table=$work/table.txt
{
  printf 'Seed Table 5.1 reproduced: binary firmware (ATmega328P, 16 MHz) in simavr, %s s simulated per rate\n' "$seconds"
  printf '%-7s %-5s %-4s %-10s %-11s %-13s %-9s %-15s %-9s\n' \
    baud UBRR U2X 'bit/s' 'reached/s' 'simavr limit' 'reached' 'hardware limit' 'seed F_s'
} >"$table"

for i in "${!bauds[@]}"; do
  b=${bauds[$i]}
  "$niw" sim shoe --baud "$b" --seconds "$seconds" -o "$work/s$b.bin" --truth "$work/t$b.csv" 2>"$work/e$b.txt"
  summary=$(tail -n 1 "$work/e$b.txt")
  get() { sed -n "s/.* $1=\([^ ]*\).*/\1/p" <<<"$summary"; }
  ubrr=$(get ubrr) u2x=$(get u2x) bitrate=$(get bit_rate)
  bytes=$(wc -c <"$work/s$b.bin")
  [ "$bytes" = "$(get bytes)" ] || { echo "FAIL $b: summary says $(get bytes) bytes, file has $bytes"; fail=1; }
  shoe_samples "$work/s$b.bin" >"$work/samples$b.txt"
  # Every sample in place, parity right, channels cycling 0,1,2,3 from the start.
  if ! awk '$1 == "bad" || $3 != 1 || $1 != (NR - 1) % 4 { print "sample", NR, $0; bad = 1; exit }
            END { exit bad }' "$work/samples$b.txt"; then
    echo "FAIL $b: malformed binary stream"; fail=1
  fi
  n=$(wc -l <"$work/samples$b.txt")
  # The codes sent are the codes the ADC produced, frame by frame.
  if ! awk -F'[ ,]' 'NR == FNR { v[NR] = $2; next } FNR > 1 {
              for (c = 0; c < 4; c++) if (v[4 * (FNR - 2) + c + 1] != $(6 + c)) { print "frame", FNR - 1; exit 1 } }' \
       "$work/samples$b.txt" "$work/t$b.csv"; then
    echo "FAIL $b: transmitted codes differ from the ADC's"; fail=1
  fi
  awk -v b="$b" -v ubrr="$ubrr" -v u2x="$u2x" -v br="$bitrate" -v n="$n" -v s="$seconds" -v fs="${seed_fs[$i]}" '
    BEGIN {
      reached = n / s; sim = br / 22; hw = br / 20
      printf "%-7d %-5d %-4d %-10.2f %-11.2f %-13.2f %-9s %-15.2f %-9d\n", b, ubrr, u2x, br, reached, sim,
             sprintf("%.2f%%", 100 * reached / sim), hw, fs
      exit (reached >= 0.99 * sim) ? 0 : 1
    }' >>"$table" || { echo "FAIL $b: below 99% of simavr's limit"; fail=1; }
done
{
  echo
  echo 'reached = samples received / simulated time; simavr limit = bit/s / 22 (two bytes of'
  echo '11 bit-times, as simavr 1.6 counts them); hardware limit = bit/s / 20 (two bytes of'
  echo '10 bit-times); bit/s = 16 MHz / (8 or 16 x (UBRR + 1)), U2X as the Arduino core sets it.'
  echo 'A sample counts once its last byte is in the UART, so reached may pass the limit by one'
  echo 'sample over the run.'
} >>"$table"

# The legacy ASCII firmware: every complete line is four decimal codes 0..1023, the codes the
# ADC produced (its truth file), and at most 20 characters (160 bits) long.
for b in 9600 115200; do
  "$niw" sim shoe --baud "$b" --seconds 2 --protocol ascii -o "$work/a$b.txt" --truth "$work/ta$b.csv" 2>"$work/ea$b.txt"
  lines=$(grep -c '' "$work/a$b.txt" || true)
  full=$(tr -cd '\n' <"$work/a$b.txt" | wc -c)
  if ! head -n "$full" "$work/a$b.txt" |
       awk 'NF != 4 || length($0) > 19 || $0 !~ /^[0-9]+ [0-9]+ [0-9]+ [0-9]+$/ { print "line", NR, $0; exit 1 }
            { for (i = 1; i <= 4; i++) if ($i > 1023 || ($i != "0" && $i ~ /^0/)) { print "line", NR, $0; exit 1 } }'; then
    echo "FAIL ascii $b: malformed line"; fail=1
  fi
  if ! head -n "$full" "$work/a$b.txt" | awk -F'[ ,]' 'NR == FNR { l[NR] = $0; next } FNR > 1 {
         if (l[FNR - 1] != $6 " " $7 " " $8 " " $9) { print "line", FNR - 1; bad = 1; exit } ; rows++ }
         END { exit bad }' - "$work/ta$b.csv"; then
    echo "FAIL ascii $b: codes differ from the ADC's"; fail=1
  fi
  [ "$(($(grep -c '' "$work/ta$b.csv") - 1))" -eq "$full" ] || { echo "FAIL ascii $b: $full lines but truth has other rows"; fail=1; }
  rate=$(awk -v n="$full" 'BEGIN { printf "%.1f", n / 2 }')
  echo "ascii $b baud: $full lines in 2 s simulated ($rate frames/s, $lines with the partial last)" >>"$table"
done

cat "$table"
mkdir -p "$top/build"
cp "$table" "$top/build/table51.txt"
exit "$fail"
