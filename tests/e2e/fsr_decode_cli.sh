#!/usr/bin/env bash
# `niw fsr decode` as a user meets it: --help, one-line errors for bad input, raw codes
# and newtons for frames encoded here independently of the core (Python, from
# docs/formats.md, the shoes), stdin, -o, --rate and the default rate per --baud, ASCII, a
# real pty (socat) set raw, SIGINT, and a device that goes away.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
pids=()
trap 'for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done; rm -rf "$work"' EXIT

# --- inputs made here: frames, their bytes, and the CSV they must give ---------------
/usr/bin/python3 - "$work" <<'PY'
import sys
w = sys.argv[1]
def byte0(ch, v):
    ones = bin((ch << 10) | v).count('1')
    return 0x80 | (ch << 4) | ((ones & 1) << 3) | (v >> 7)
frames = [((i * 37) % 1024, (i * 91 + 5) % 1024, 1023 - (i % 1024), (i * i) % 1024) for i in range(300)]
frames += [(0, 0, 0, 0), (1023, 1023, 1023, 1023), (1000, 1001, 1, 1023)]
with open(f'{w}/frames.bin', 'wb') as f:
    for fr in frames:
        for ch, v in enumerate(fr):
            f.write(bytes([byte0(ch, v), v & 0x7F]))
with open(f'{w}/frames.txt', 'w') as f:          # the legacy ASCII sketch's lines
    for i, fr in enumerate(frames):
        f.write(' '.join(map(str, fr)) + ('\r\n' if i % 2 else '\n'))
rate = 16e6 / (8 * 17) / 80                       # 115200 baud: UBRR 16, U2X
with open(f'{w}/want_raw.csv', 'w') as f:
    f.write('t,ch0,ch1,ch2,ch3\n')
    for i, fr in enumerate(frames):
        f.write('%.6f,%d,%d,%d,%d\n' % ((i / rate,) + fr))
with open(f'{w}/codes.csv', 'w') as f:
    for fr in frames:
        f.write('%d,%d,%d,%d\n' % fr)
# A linear calibration per channel: force = k * adc up to 1000, through (0, 0).
with open(f'{w}/cal.csv', 'w') as f:
    f.write('channel,force,adc\n')
    for ch in range(4):
        k = 0.05 * (ch + 1)
        for adc in (0, 250, 500, 1000):
            f.write('%d,%g,%d\n' % (ch, k * adc, adc))
PY
printf 'channel,force,adc\n0,1,10\n0,2,oops\n' >"$work/badcal.csv"

# --- help -----------------------------------------------------------------------------
"$niw" fsr decode --help >"$work/help.txt" 2>&1
check "--help exits 0" test $? -eq 0
check "--help shows usage" grep -q "^usage: niw fsr decode" "$work/help.txt"
for opt in --protocol --calibration --rate --baud --seconds -o; do
  check "--help describes $opt" grep -q -- "^  $opt " "$work/help.txt"
done

# --- bad input: non-zero exit, one line on stderr naming the problem, no CSV ---------
bad() {  # bad WORD-IN-MESSAGE ARGS...
  local word=$1; shift
  "$niw" fsr decode "$@" >"$work/bad.out" 2>"$work/bad.err"
  local rc=$?
  check "bad input ($*) exits non-zero" test "$rc" -ne 0
  check "bad input ($*) prints one line" test "$(grep -c '' "$work/bad.err")" -eq 1
  check "bad input ($*) names the problem ($word)" grep -q -- "$word" "$work/bad.err"
  check "bad input ($*) writes no CSV" test ! -s "$work/bad.out"
}
bad "unknown protocol 'morse'" --protocol morse "$work/frames.bin"
bad "no input" --protocol binary
bad "cannot open '$work/missing.bin': No such file" "$work/missing.bin"
bad "cannot open '/dev/ttyNIWnone': No such file" /dev/ttyNIWnone
bad "is a directory" "$work"
bad "badcal.csv:3: adc 'oops' is not a number" --calibration "$work/badcal.csv" "$work/frames.bin"
bad "cannot read calibration '$work/nocal.csv'" --calibration "$work/nocal.csv" "$work/frames.bin"
bad "--rate" --rate 0 "$work/frames.bin"
bad "--rate" --rate fast "$work/frames.bin"
bad "--baud: 12345" --baud 12345 "$work/frames.bin"
bad "--seconds" --seconds -2 "$work/frames.bin"
bad "unknown option '--frobnicate'" --frobnicate "$work/frames.bin"
bad "one input only" "$work/frames.bin" "$work/frames.txt"
bad "needs a value" "$work/frames.bin" --calibration

# --- raw codes, exactly; stdin; -o -----------------------------------------------------
"$niw" fsr decode "$work/frames.bin" >"$work/raw.csv" 2>"$work/raw.err"
check "raw: exits 0" test $? -eq 0
check "raw: exactly the encoded frames with t = index / 1470.588" cmp -s "$work/raw.csv" "$work/want_raw.csv"
check "raw: counters" grep -qx "niw fsr decode: frames 303, bytes 2424, dropped bytes 0, parity errors 0, bad lines 0, resyncs 0" "$work/raw.err"
"$niw" fsr decode - <"$work/frames.bin" >"$work/stdin.csv" 2>/dev/null
check "stdin (-) gives the same" cmp -s "$work/stdin.csv" "$work/want_raw.csv"
cat "$work/frames.bin" | "$niw" fsr decode --protocol binary - >"$work/pipe.csv" 2>/dev/null
check "a pipe on stdin gives the same" cmp -s "$work/pipe.csv" "$work/want_raw.csv"
"$niw" fsr decode -o "$work/o.csv" "$work/frames.bin" >"$work/o.stdout" 2>/dev/null
check "-o writes the file" cmp -s "$work/o.csv" "$work/want_raw.csv"
check "-o leaves stdout empty" test ! -s "$work/o.stdout"

# --- t: --rate, and the default rate at another --baud ---------------------------------
"$niw" fsr decode --rate 100 "$work/frames.bin" 2>/dev/null >"$work/r100.csv"
check "--rate 100: row 11 at t = 0.1" test "$(sed -n 12p "$work/r100.csv" | cut -d, -f1)" = "0.100000"
"$niw" fsr decode --baud 9600 "$work/frames.bin" 2>/dev/null >"$work/b9600.csv"
# 9600 baud: UBRR 207 with U2X, 9615.38 bit/s, 120.19 frames/s.
check "--baud 9600: default rate 120.19 frames/s" test "$(sed -n 3p "$work/b9600.csv" | cut -d, -f1)" = "0.008320"
"$niw" fsr decode --baud 57600 "$work/frames.bin" 2>/dev/null >"$work/b57600.csv"
# 57600 baud: no U2X (as Arduino), UBRR 16, 58823.5 bit/s, 735.29 frames/s.
check "--baud 57600: default rate 735.29 frames/s" test "$(sed -n 3p "$work/b57600.csv" | cut -d, -f1)" = "0.001360"

# --- newtons ---------------------------------------------------------------------------
"$niw" fsr decode --calibration "$work/cal.csv" "$work/frames.bin" >"$work/cal_out.csv" 2>/dev/null
check "calibrated: exits 0" test $? -eq 0
check "calibrated: same t and rows as raw" cmp -s <(cut -d, -f1 "$work/cal_out.csv") <(cut -d, -f1 "$work/want_raw.csv")
check "calibrated: newtons = k x code (k = 0.05 x (ch+1)), held above 1000" \
  awk -F, 'NR == FNR { if (FNR > 0) code[FNR] = $0; next }
    FNR > 1 { split(code[FNR - 1], c, ",")
      for (ch = 0; ch < 4; ch++) { k = 0.05 * (ch + 1); x = c[ch + 1] > 1000 ? 1000 : c[ch + 1]
        want = k * x; got = $(ch + 2); d = got - want; if (d < 0) d = -d
        if (d > 1e-4 * (1 + want)) { print "row " FNR " ch" ch ": " got " != " want; bad = 1; exit } } }
    END { exit bad }' "$work/codes.csv" "$work/cal_out.csv"
"$niw" fsr decode --calibration default "$work/frames.bin" >"$work/phys.csv" 2>/dev/null
check "physical default: code 0 is 0 N" grep -q "^[0-9.]*,0,0,0,0$" "$work/phys.csv"
check "physical default: differs from raw" test "$(cmp -s "$work/phys.csv" "$work/want_raw.csv"; echo $?)" -ne 0
"$niw" fsr decode --calibration none "$work/frames.bin" >"$work/none.csv" 2>/dev/null
check "--calibration none is raw codes" cmp -s "$work/none.csv" "$work/want_raw.csv"

# --- ASCII -----------------------------------------------------------------------------
"$niw" fsr decode --protocol ascii "$work/frames.txt" >"$work/ascii.csv" 2>"$work/ascii.err"
check "ascii: same frames as binary" cmp -s "$work/ascii.csv" "$work/want_raw.csv"
check "ascii: no bad lines" grep -q "bad lines 0," "$work/ascii.err"
"$niw" fsr decode --protocol ascii "$work/frames.bin" >"$work/mismatch.csv" 2>"$work/mismatch.err"
check "binary read as ascii: exits 0, no frames" test "$(grep -c '' "$work/mismatch.csv")" -eq 1
check "binary read as ascii: all bytes dropped" grep -q "frames 0, bytes 2424, dropped bytes 2424" "$work/mismatch.err"

# --- a real pty, set raw at 115200 by the decoder (socat links two ptys) --------------
pty_pair() {  # starts socat linking $work/$1 (writer) and $work/$2 (reader)
  # The reader side is left cooked (canonical, CR -> NL, echo): the decoder must set it raw.
  socat pty,raw,echo=0,link="$work/$1" pty,link="$work/$2" 2>"$work/socat.err" &
  socat_pid=$!
  pids+=("$socat_pid")
  for _ in $(seq 100); do [ -e "$work/$1" ] && [ -e "$work/$2" ] && return 0; sleep 0.05; done
  return 1
}
# The decoder has set the reader's side raw (so bytes written now arrive untranslated).
wait_raw() {
  for _ in $(seq 200); do stty -F "$work/r1" -a 2>/dev/null | grep -q -- '-icanon' && return 0; sleep 0.05; done
  echo "the decoder never set $work/r1 raw"; return 1
}
# The decoder has written at least N lines to FILE (rows are flushed per read from a tty).
wait_rows() {
  for _ in $(seq 200); do [ "$(grep -c '' "$2" 2>/dev/null)" -ge "$1" ] && return 0; sleep 0.05; done
  echo "only $(grep -c '' "$2") lines in $2"; return 1
}
if pty_pair w1 r1; then
  "$niw" fsr decode --seconds 4 "$work/r1" >"$work/pty.csv" 2>"$work/pty.err" &
  dec=$!
  wait_raw
  cat "$work/frames.bin" >"$work/w1"
  wait "$dec"
  check "pty: --seconds ends with exit 0" test $? -eq 0
  check "pty: same frames as the file" cmp -s "$work/pty.csv" "$work/want_raw.csv"
  check "pty: counters" grep -qx "niw fsr decode: frames 303, bytes 2424, dropped bytes 0, parity errors 0, bad lines 0, resyncs 0" "$work/pty.err"

  # SIGINT: stops cleanly, keeps what was read.
  "$niw" fsr decode "$work/r1" >"$work/int.csv" 2>"$work/int.err" &
  dec=$!
  wait_raw
  cat "$work/frames.bin" >"$work/w1"
  wait_rows 303 "$work/int.csv"  # all but the last frame, held for its confirmation
  kill -INT "$dec"
  wait "$dec"
  check "pty: SIGINT ends with exit 0" test $? -eq 0
  check "pty: SIGINT keeps every frame" cmp -s "$work/int.csv" "$work/want_raw.csv"
  check "pty: the decoder restored the tty's settings" sh -c "stty -F '$work/r1' -a | grep -q -- ' icanon'"

  # The device goes away before --seconds: one line naming it, non-zero exit.
  "$niw" fsr decode --seconds 30 "$work/r1" >"$work/gone.csv" 2>"$work/gone.err" &
  dec=$!
  wait_raw
  cat "$work/frames.bin" >"$work/w1"
  wait_rows 303 "$work/gone.csv"
  kill "$socat_pid"
  wait "$dec"
  rc=$?
  check "pty gone: exits non-zero" test "$rc" -ne 0
  check "pty gone: one line naming the device" test "$(grep -c "went away" "$work/gone.err")" -eq 1
  check "pty gone: the line names it" grep -q "'$work/r1' went away after" "$work/gone.err"
  check "pty gone: frames read before are kept" cmp -s "$work/gone.csv" "$work/want_raw.csv"
else
  check "socat made a pty pair" false
fi

echo "$fails failed"
[ "$fails" -eq 0 ]
