#!/usr/bin/env bash
# [niw/trloc~]'s library hand-over under the sanitizers, in the real pd (the runtime
# preloaded; the object built by the Makefile's TRLOC_SAN): a calibrated load, then for
# 5 s bursts of `footprints` messages, one every 7 ms for 0.2 s of every 2 s (about 90
# while loads run: each load replaces the pending one, each hand-over retires the one
# before), while a walk plays in a loop into the object and its steps are located and
# delivered; then the patch is closed (the object freed: its worker joined, every
# library it still holds released) and pd quits.
#   ThreadSanitizer: no report (worker, perform and scheduler share the hand-over, the
#     result queue and the console lines);
#   AddressSanitizer with its leak checker: no error and nothing leaked (a retired
#     library overwritten without being freed would be a direct leak).
# Both at 16 kHz, so that every load also resamples the 8 kHz library.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
data=$top/help/trloc-example
tsan_so=$(gcc -print-file-name=libtsan.so) asan_so=$(gcc -print-file-name=libasan.so)
for b in tsan asan; do
  if [ ! -f "$top/build/tests/pd-$b/niw/trloc~.pd_linux" ]; then
    echo "FAIL build/tests/pd-$b/niw/trloc~.pd_linux is missing (make unit-tests builds it)"; exit 1
  fi
done

cat >"$work/swap.pd" <<PD
#N canvas 0 50 700 400 12;
#X obj 20 20 loadbang;
#X msg 20 50 \; tr footprints $data \; pd dsp 1 \; rs open $data/walk.wav \; rs 1;
#X obj 20 150 r tr;
#X obj 200 150 readsf~ 8;
#X obj 200 120 r rs;
#X obj 20 220 niw/trloc~ 8;
#X obj 20 260 print out;
#X obj 300 20 metro 7;
#X msg 300 50 \; tr footprints $data;
#X obj 300 300 delay 5000;
#X msg 300 330 \; pd-swap.pd menuclose \; pd quit;
#X obj 450 20 delay 100;
#X msg 450 50 \; tr calibrate 0;
#X obj 20 290 print info;
#X obj 450 120 metro 2000;
#X obj 450 150 delay 200;
#X msg 450 180 stop;
#X msg 200 350 \; rs open $data/walk.wav \; rs 1;
#X obj 20 330 route calibrated;
#X obj 20 360 t b b;
#X obj 450 300 delay 60000;
#X msg 450 330 \; pd quit 1;
#X connect 0 0 1 0;
#X connect 11 0 12 0;
#X connect 11 0 14 0;
#X connect 14 0 7 0;
#X connect 14 0 15 0;
#X connect 15 0 16 0;
#X connect 16 0 7 0;
#X connect 3 8 17 0;
#X connect 2 0 5 0;
#X connect 4 0 3 0;
#X connect 3 0 5 0;
#X connect 3 1 5 1;
#X connect 3 2 5 2;
#X connect 3 3 5 3;
#X connect 3 4 5 4;
#X connect 3 5 5 5;
#X connect 3 6 5 6;
#X connect 3 7 5 7;
#X connect 7 0 8 0;
#X connect 9 0 10 0;
#X connect 5 0 6 0;
#X connect 5 1 13 0;
#X connect 5 1 18 0;
#X connect 18 0 19 0;
#X connect 19 0 9 0;
#X connect 19 1 11 0;
#X connect 0 0 20 0;
#X connect 20 0 21 0;
PD

run() {  # run SANITIZER RATE: pd's console in $work/SANITIZER.txt
  local so=$tsan_so; [ "$1" = asan ] && so=$asan_so
  (cd "$work" && TSAN_OPTIONS="verbosity=1 halt_on_error=0" ASAN_OPTIONS="detect_leaks=1" LD_PRELOAD=$so \
    timeout 120 pd -nogui -nosound -r "$2" -stderr -noprefs -path "$top/build/tests/pd-$1" -open "$work/swap.pd" \
    >"$work/$1.txt" 2>&1)
  echo "$1: $(grep -c "^niw/trloc~: footprints" "$work/$1.txt") libraries loaded and handed over, $(grep -c "^out: step" "$work/$1.txt") steps"
}

run tsan 16000
check "tsan: running under ThreadSanitizer" grep -q "Running under ThreadSanitizer" "$work/tsan.txt"
check "tsan: the calibrated load, then many more" sh -c "grep -q '^info: calibrated' '$work/tsan.txt' && test \$(grep -c '^niw/trloc~: footprints' '$work/tsan.txt') -ge 4"
check "tsan: steps located while the libraries changed" sh -c "test \$(grep -c '^out: step' '$work/tsan.txt') -ge 3"
check "tsan: no report" sh -c "! grep -q 'ThreadSanitizer: \\(data race\\|lock-order\\|heap-use\\|thread leak\\|signal\\)\\|WARNING: ThreadSanitizer' '$work/tsan.txt'"
grep -A12 "WARNING: ThreadSanitizer" "$work/tsan.txt" | head -n 30

run asan 16000
check "asan: the calibrated load (resampled to 16 kHz), then many more" sh -c "grep -q 'at 16000 Hz (resampled from 8000 Hz); calibrated' '$work/asan.txt' && test \$(grep -c '^niw/trloc~: footprints' '$work/asan.txt') -ge 4"
check "asan: steps located while the libraries changed" sh -c "test \$(grep -c '^out: step' '$work/asan.txt') -ge 3"
check "asan: no error, nothing leaked" sh -c "! grep -q 'ERROR: AddressSanitizer\\|ERROR: LeakSanitizer\\|SUMMARY: AddressSanitizer' '$work/asan.txt'"
grep -B2 -A12 "ERROR: \\(Address\\|Leak\\)Sanitizer" "$work/asan.txt" | head -n 30

echo "$fails failed"
[ "$fails" -eq 0 ]
