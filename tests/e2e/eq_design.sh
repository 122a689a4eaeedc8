#!/usr/bin/env bash
# `niw eq design` and `niw sim tile` as a user meets them (docs/formats.md, the command line; issue
# 7): --help; the simulated tile at every load of the table, designed with the default
# method (fbe-lowdelay): the FILTER.wav is mono at the IR's rate, the corrected magnitude
# stays within +-1.5 dB over 20-800 Hz and the added delay within 2 ms (measured +-0.92 to
# +-1.11 dB, -0.04 to 0.04 ms); every method runs; every guitarix cabinet response
# (/usr/share/gx_head/sounds/amps, Debian guitarix-common) designs and its figures are
# printed; bad input (missing, silent or stereo IR, |warp| >= 1, a bad band, an unstable
# inverse) gives a one-line error, a non-zero exit, and leaves the previous FILTER.wav as
# it was.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

"$niw" eq design --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
check "--help shows usage" grep -q "^usage: niw eq design --ir IR.wav" "$work/help.txt"
for opt in --ir -o --method --band --order --bands --warp --lowdelay-order --gains --response; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done
check "niw --help lists eq design" sh -c "'$niw' --help | grep -q '^  niw eq design '"
check "niw --help lists sim tile" sh -c "'$niw' --help | grep -q '^  niw sim tile '"
"$niw" sim tile --help >/dev/null 2>&1
check "sim tile --help exits 0" test $? -eq 0

# mono and rate of a WAV: prints "CHANNELS RATE".
wavinfo() {
  /usr/bin/python3 - "$1" <<'PY'
import struct, sys
d = open(sys.argv[1], 'rb').read()
assert d[:4] == b'RIFF' and d[8:12] == b'WAVE'
i = 12
while i < len(d):
    cid, size = d[i:i+4], struct.unpack('<I', d[i+4:i+8])[0]
    if cid == b'fmt ':
        fmt, ch, rate = struct.unpack('<HHI', d[i+8:i+16])
        print(ch, rate)
        break
    i += 8 + size + (size & 1)
PY
}

figure() { sed -n "s/^$1: +-\([0-9.]*\) dB.*/\1/p" "$2"; }
delay_ms() { sed -n 's/^added delay: \([-0-9.]*\) ms.*/\1/p' "$1"; }

for load in 0 250 500 750 1000; do
  "$niw" sim tile --load "$load" -o "$work/ir$load.wav"
  check "sim tile --load $load exits 0" test $? -eq 0
  "$niw" eq design --ir "$work/ir$load.wav" -o "$work/f$load.wav" >"$work/d$load.txt" 2>&1
  check "design at $load N exits 0" test $? -eq 0
  cat "$work/d$load.txt" | sed "s/^/  [$load N] /"
  check "FILTER.wav at $load N is mono at 48000 Hz" test "$(wavinfo "$work/f$load.wav")" = "1 48000"
  dev=$(figure "in-band deviation" "$work/d$load.txt")
  check "deviation at $load N within +-1.5 dB ($dev)" awk -v d="$dev" 'BEGIN { exit !(d != "" && d <= 1.5) }'
  del=$(delay_ms "$work/d$load.txt")
  check "added delay at $load N within 2 ms ($del)" awk -v d="$del" 'BEGIN { exit !(d != "" && d <= 2.0) }'
done

for m in fir inverse fbe fbe-lowdelay; do
  "$niw" eq design --ir "$work/ir500.wav" --method "$m" -o "$work/m_$m.wav" >"$work/m_$m.txt" 2>&1
  check "--method $m exits 0" test $? -eq 0
  check "--method $m prints its deviation" grep -q "^in-band deviation: +-" "$work/m_$m.txt"
  echo "  [$m] $(grep '^in-band deviation: ' "$work/m_$m.txt"); $(grep '^added delay' "$work/m_$m.txt")"
done
"$niw" eq design --ir "$work/ir500.wav" --method fbe --gains "$work/g.csv" --response "$work/r.csv" -o "$work/fg.wav" >"$work/fg.txt"
bands=$(sed -n 's/^method: fbe (\([0-9]*\) bands.*/\1/p' "$work/fg.txt")
check "--gains writes one row per band (the $bands chosen)" test "$(tail -n +2 "$work/g.csv" | wc -l)" -eq "${bands:-0}"
check "the size chosen is said, with why" grep -q "^chose: .* bands, warp .*: the cheapest of [0-9]* tried that meets +-1.5 dB" "$work/fg.txt"
"$niw" eq design --ir "$work/ir500.wav" --bands 64 --warp band --gains "$work/g64.csv" -o "$work/f64.wav" >"$work/f64.txt"
check "--bands 64 --warp band: fixed options override (64 bands, warp 0.9665)" \
  grep -q "^method: fbe-lowdelay (64 bands, warp 0.9665, 65 taps)" "$work/f64.txt"
"$niw" eq design --ir "$work/ir500.wav" --target 0.5 -o "$work/f05.wav" >"$work/f05.txt"
check "--target 0.5 tries larger banks than the default target" \
  test "$(sed -n 's/^method: fbe-lowdelay (\([0-9]*\) bands.*/\1/p' "$work/f05.txt")" -gt "$(sed -n 's/^method: fbe-lowdelay (\([0-9]*\) bands.*/\1/p' "$work/d500.txt")"
echo "  [target 0.5] $(grep '^chose' "$work/f05.txt")"
check "--gains header" sh -c "head -1 '$work/g.csv' | grep -qx 'band,centre_hz,gain'"
check "--response header" sh -c "head -1 '$work/r.csv' | grep -qx 'f_hz,tile_db,compensation_db,corrected_db'"
"$niw" eq design --ir "$work/ir500.wav" --warp bark -o "$work/fb.wav" >"$work/bark.txt"
check "--warp bark runs" test $? -eq 0
echo "  [bark warp] $(grep '^in-band deviation: ' "$work/bark.txt")"

# The guitarix cabinet responses, read where the package installs them.
amps=/usr/share/gx_head/sounds/amps
if [ -d "$amps" ]; then
  n=0
  for f in "$amps"/*.wav; do
    "$niw" eq design --ir "$f" -o "$work/amp.wav" >"$work/amp.txt" 2>&1
    check "guitarix $(basename "$f") designs" test $? -eq 0
    printf '  %-42s before +-%s dB, after +-%s dB, added delay %s ms\n' "$(basename "$f")" \
      "$(figure 'in-band deviation before' "$work/amp.txt")" "$(figure 'in-band deviation' "$work/amp.txt")" "$(delay_ms "$work/amp.txt")"
    n=$((n + 1))
  done
  check "guitarix responses found" test "$n" -gt 0
else
  echo "skip guitarix responses: $amps missing (guitarix-common, mk/deps.sh)"
fi

# Bad input: one line on stderr, non-zero exit, the previous filter untouched.
cp "$work/f500.wav" "$work/keep.wav"
bad() {  # bad NAME ARGS...: the design must fail and leave f500.wav as it was
  local name=$1; shift
  "$niw" eq design "$@" -o "$work/f500.wav" >/dev/null 2>"$work/err.txt"
  local rc=$?
  check "$name: non-zero exit" test $rc -ne 0
  check "$name: one-line error" test "$(wc -l <"$work/err.txt")" -eq 1
  check "$name: previous filter stays" cmp -s "$work/f500.wav" "$work/keep.wav"
  echo "  [$name] $(cat "$work/err.txt")"
}
bad "missing IR" --ir "$work/nope.wav"
/usr/bin/python3 -c "
import wave, sys
w = wave.open(sys.argv[1], 'wb'); w.setnchannels(1); w.setsampwidth(2); w.setframerate(48000); w.writeframes(b'\0\0' * 4800); w.close()
w = wave.open(sys.argv[2], 'wb'); w.setnchannels(2); w.setsampwidth(2); w.setframerate(48000); w.writeframes(b'\1\0' * 9600); w.close()
" "$work/silent.wav" "$work/stereo.wav"
bad "silent IR" --ir "$work/silent.wav"
check "silent IR: says silent" grep -q "silent" "$work/err.txt"
bad "stereo IR" --ir "$work/stereo.wav"
bad "warp 1" --ir "$work/ir500.wav" --warp 1
bad "warp -1.2" --ir "$work/ir500.wav" --warp -1.2
bad "band beyond Nyquist" --ir "$work/ir500.wav" --band 20,30000
bad "band reversed" --ir "$work/ir500.wav" --band 800,20
bad "unknown method" --ir "$work/ir500.wav" --method magic
bad "unstable inverse" --ir "$work/ir0.wav" --method inverse --order 200
check "unstable inverse: says unstable" grep -q "unstable" "$work/err.txt"
"$niw" eq design --ir "$work/ir500.wav" >/dev/null 2>"$work/err.txt"
check "no -o: refused" test $? -ne 0
"$niw" sim tile --load -5 -o "$work/x.wav" 2>"$work/err.txt"
check "sim tile: negative load refused" test $? -ne 0

echo "eq_design: $fails failed"
[ "$fails" -eq 0 ]
