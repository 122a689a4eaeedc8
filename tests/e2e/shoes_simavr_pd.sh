#!/usr/bin/env bash
# The shoes end to end, real parts: the firmware in simavr -> a socat pty -> pd -nogui
# -nosound with [comport] -> [niw/fsr]. The forces that come out match the injected
# profile within the ADC's resolution after calibration (a press calibration made in
# simavr too), every frame arrives, and the same bytes through `niw fsr decode` give the
# same frames.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
set -eu
niw=$NIW_TOP/build/bin/niw
lib=$NIW_TOP/tests/e2e/lib
tmp=$(mktemp -d)
cleanup() { kill "${socat_pid:-}" "${pd_pid:-}" 2>/dev/null || true; [ -n "${KEEP:-}" ] && echo "kept $tmp" || rm -rf "$tmp"; }
trap cleanup EXIT
cd "$tmp"

# A dense press (200 forces per channel): the calibration's interpolation error stays
# below one code.
"$niw" sim shoe --baud 115200 --press cal.csv --press-points 200 2>/dev/null
seconds=3

socat -d -d pty,raw,echo=0,link="$tmp/shoe" pty,raw,echo=0,link="$tmp/host" 2>socat.log &
socat_pid=$!
for _ in $(seq 50); do [ -e host ] && [ -e shoe ] && break; sleep 0.1; done
dev=$(readlink host)

# The capture patch: raw codes and calibrated forces, one textfile each, written once
# the stream has been quiet for a second; quits 1 if nothing ever arrives.
cat >capture.pd <<PD
#N canvas 0 0 700 400 10;
#X obj 10 10 comport $dev 115200;
#X obj 10 40 niw/fsr binary none;
#X obj 250 40 niw/fsr binary $tmp/cal.csv;
#X obj 10 70 list prepend add;
#X obj 250 70 list prepend add;
#X obj 10 100 list trim;
#X obj 250 100 list trim;
#X obj 10 130 textfile;
#X obj 250 130 textfile;
#X obj 450 40 t b;
#X obj 450 70 delay 1000;
#X msg 450 100 write $tmp/codes.txt cr;
#X msg 450 130 write $tmp/forces.txt cr;
#X obj 450 160 t b b b;
#X msg 450 190 \; pd quit 0;
#X obj 600 10 loadbang;
#X obj 600 40 delay 30000;
#X msg 600 70 \; pd quit 1;
#X msg 600 100 \; capture-ready bang;
#X obj 600 130 print capture;
#X msg 600 160 ready;
#X obj 600 190 t b b;
#X connect 0 0 1 0;
#X connect 0 0 2 0;
#X connect 1 0 3 0;
#X connect 2 0 4 0;
#X connect 3 0 5 0;
#X connect 4 0 6 0;
#X connect 5 0 7 0;
#X connect 6 0 8 0;
#X connect 1 0 9 0;
#X connect 9 0 10 0;
#X connect 10 0 13 0;
#X connect 13 0 14 0;
#X connect 13 1 12 0;
#X connect 13 2 11 0;
#X connect 11 0 7 0;
#X connect 12 0 8 0;
#X connect 15 0 21 0;
#X connect 21 0 16 0;
#X connect 21 1 20 0;
#X connect 20 0 19 0;
#X connect 16 0 17 0;
PD
pd -nogui -nosound -noprefs -stderr -path "$NIW_TOP/build/pd" -open capture.pd >pd.log 2>&1 &
pd_pid=$!
for _ in $(seq 100); do grep -q '^capture: ready' pd.log && break; sleep 0.1; done
grep -q '^capture: ready' pd.log || { echo "pd did not start:"; cat pd.log; exit 1; }

# The shoe: real time, into the other end of the pty pair.
"$niw" sim shoe --baud 115200 --seconds $seconds --realtime -o shoe --truth truth.csv 2>sim.log
wait "$pd_pid" || { echo "pd failed:"; cat pd.log; exit 1; }
pd_pid=
if grep -iE "error|couldn't" pd.log; then echo "pd reported errors"; exit 1; fi

# The same bytes (the simulator is deterministic) through the command line decoder.
"$niw" sim shoe --baud 115200 --seconds $seconds -o bytes.bin 2>/dev/null
"$niw" fsr decode bytes.bin >cli-codes.csv 2>/dev/null
"$niw" fsr decode --calibration cal.csv bytes.bin >cli-forces.csv 2>/dev/null
# Every code on every channel, to know the force step of one code.
/usr/bin/python3 -c "
import sys; sys.path.insert(0, '$lib'); import fsr_wire
sys.stdout.buffer.write(b''.join(fsr_wire.frame([k] * 4) for k in range(1024)) + fsr_wire.sample(0, 0))
" >all-codes.bin
"$niw" fsr decode --calibration cal.csv all-codes.bin >curve.csv 2>/dev/null
cat sim.log
/usr/bin/python3 "$lib/compare_frames.py" truth.csv codes.txt forces.txt cli-codes.csv cli-forces.csv curve.csv cal.csv
