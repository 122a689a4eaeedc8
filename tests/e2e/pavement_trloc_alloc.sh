#!/usr/bin/env bash
# [niw/trloc~ 8] calibrates each library on its worker thread while perform runs, and
# perform allocates nothing (the malloc hook of tests/support/alloc_count.cpp preloaded
# into the real pd, read by the test-only [alloccount] on Pd's main thread, where perform
# runs): a simulated library is loaded and calibrated (the `calibrated` message on the
# right outlet), then 30 `footprints` messages arrive in a burst while a walk plays
# through [readsf~ 8]; the reloads are calibrated and handed over while the audio runs.
# Checked: zero main-thread allocations from the first hand-over to the end (every
# hand-over and step delivery included; the burst itself, at message time, excluded), at
# least one more calibration, steps found, and the console's calibration line.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

"$niw" sim pavement --library "$work/lib" --seed 1 2>/dev/null
"$niw" sim pavement --script towards --steps 8 --seed 3 -o "$work/walk.wav" 2>/dev/null
check "the simulator wrote a library and a walk" test -s "$work/lib/footprints.csv" -a -s "$work/walk.wav"

cat > "$work/alloc-trloc.pd" <<PD
#N canvas 0 50 900 700 12;
#X obj 20 20 loadbang;
#X msg 20 50 \; tr footprints $work/lib \; pd dsp 1;
#X obj 20 120 r tr;
#X obj 300 120 readsf~ 8;
#X obj 20 200 niw/trloc~ 8;
#X obj 20 240 route step;
#X obj 20 270 f;
#X obj 60 270 + 1;
#X obj 300 240 route calibrated;
#X obj 300 270 t b b;
#X obj 300 300 f;
#X obj 340 300 + 1;
#X obj 300 330 sel 0;
#X msg 300 360 \; burst 30 \; rs open $work/walk.wav \; mark bang \; rs 1;
#X obj 500 120 r rs;
#X obj 500 400 r burst;
#X obj 500 430 until;
#X msg 500 460 \; tr footprints $work/lib;
#X obj 300 150 t b;
#X obj 300 180 delay 15000;
#X msg 300 210 \; mark bang \; report bang;
#X obj 600 20 r mark;
#X obj 600 50 alloccount;
#X obj 600 80 t f f;
#X obj 600 110 -;
#X obj 600 140 f;
#X obj 700 140 r report;
#X obj 600 170 print allocations;
#X obj 100 300 r report;
#X obj 100 330 f;
#X obj 100 360 print steps;
#X obj 400 360 r report;
#X obj 400 390 f;
#X obj 400 420 print calibrations;
#X obj 700 200 r report;
#X obj 700 230 delay 10;
#X msg 700 260 \; pd quit 0;
#X obj 20 300 t b;
#X connect 0 0 1 0;
#X connect 2 0 4 0;
#X connect 4 0 5 0;
#X connect 4 1 8 0;
#X connect 5 0 37 0;
#X connect 37 0 6 0;
#X connect 6 0 7 0;
#X connect 7 0 6 1;
#X connect 8 0 9 0;
#X connect 9 0 10 0;
#X connect 10 0 11 0;
#X connect 11 0 10 1;
#X connect 10 0 12 0;
#X connect 12 0 13 0;
#X connect 14 0 3 0;
#X connect 15 0 16 0;
#X connect 16 0 17 0;
#X connect 3 8 18 0;
#X connect 18 0 19 0;
#X connect 19 0 20 0;
#X connect 21 0 22 0;
#X connect 22 0 23 0;
#X connect 23 0 24 1;
#X connect 23 1 24 0;
#X connect 24 0 25 1;
#X connect 26 0 25 0;
#X connect 25 0 27 0;
#X connect 3 0 4 0;
#X connect 3 1 4 1;
#X connect 3 2 4 2;
#X connect 3 3 4 3;
#X connect 3 4 4 4;
#X connect 3 5 4 5;
#X connect 3 6 4 6;
#X connect 3 7 4 7;
#X connect 28 0 29 0;
#X connect 6 0 29 1;
#X connect 29 0 30 0;
#X connect 31 0 32 0;
#X connect 10 0 32 1;
#X connect 32 0 33 0;
#X connect 34 0 35 0;
#X connect 35 0 36 0;
PD
LD_PRELOAD="$top/build/tests/libniw_alloccount.so" timeout 120 pd -nogui -nosound -noprefs -stderr -r 8000 \
  -path "$top/build/pd" -path "$top/build/tests/pd" -open "$work/alloc-trloc.pd" > "$work/pd.txt" 2>&1
check "pd exits cleanly" test $? -eq 0
cut -c1-160 "$work/pd.txt" | sed 's/^/    pd | /' | tail -8
check "the library was loaded and calibrated (console)" grep -q "trloc~: footprints .*35 corners.*calibrated on 35 corners.*cross-validated" "$work/pd.txt"
check "perform and delivery allocated nothing while libraries were handed over" grep -qx "allocations: 0" "$work/pd.txt"
# (the counters print the count less one: [f] starts at 0)
check "the burst was calibrated again while the walk played" sh -c "n=\$(sed -n 's/^calibrations: //p' '$work/pd.txt'); test \"\${n:--1}\" -ge 1"
check "steps were found" sh -c "n=\$(sed -n 's/^steps: //p' '$work/pd.txt'); test \"\${n:--1}\" -ge 5"
check "no error on the console" sh -c "! grep -qi error '$work/pd.txt'"
echo "pavement_trloc_alloc: $fails failed"
[ "$fails" -eq 0 ]
