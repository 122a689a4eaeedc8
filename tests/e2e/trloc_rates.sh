#!/usr/bin/env bash
# [niw/trloc~] and the libraries it cannot use, in the real pd: the example library
# (help/trloc-example, 8 channels at 8 kHz) sent to [niw/trloc~ 4] is refused in one line
# naming the channel counts, before DSP has run (the check) and after (the load); a copy
# with one file at 16 kHz in one line naming that file; a copy with a silent channel in one
# line naming the file and the channel. Each time the object keeps what it had: the
# library that loaded first (in Pd at 48 kHz, resampled from 8 kHz) is still loaded.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3
data=$top/help/trloc-example
cp -r "$data" "$work/rates"
cp -r "$data" "$work/silent"
$py - "$work" <<'PY'
import sys, wave
import numpy as np
work = sys.argv[1]
def read(path):
    with wave.open(path) as w:
        return w.getframerate(), np.frombuffer(w.readframes(w.getnframes()), "<i2").reshape(-1, w.getnchannels())
def write(path, rate, x):
    with wave.open(path, "wb") as w:
        w.setnchannels(x.shape[1]); w.setsampwidth(2); w.setframerate(rate); w.writeframes(x.astype("<i2").tobytes())
r, x = read(work + "/rates/corner_2_2.wav")
write(work + "/rates/corner_2_2.wav", 16000, np.repeat(x, 2, axis=0))
r, x = read(work + "/silent/corner_4_1.wav")
x = x.copy(); x[:, 5] = 0
write(work + "/silent/corner_4_1.wav", r, x)
PY
cat >"$work/rates.pd" <<PD
#N canvas 0 50 700 400 12;
#X obj 20 20 loadbang;
#X msg 20 50 \; four footprints $data \; tr calibrate 0 \; tr footprints $data \; pd dsp 1;
#X obj 20 150 r tr;
#X obj 20 220 niw/trloc~ 8;
#X obj 20 260 print out;
#X obj 200 150 r four;
#X obj 200 220 niw/trloc~ 4;
#X obj 300 20 delay 2000;
#X msg 300 50 \; four footprints $data \; tr footprints $work/rates;
#X obj 300 100 delay 4000;
#X msg 300 130 \; tr footprints $work/silent;
#X obj 450 100 delay 7000;
#X msg 450 130 \; tr status \; pd quit;
#X connect 0 0 1 0;
#X connect 2 0 3 0;
#X connect 5 0 6 0;
#X connect 3 1 4 0;
#X connect 0 0 7 0;
#X connect 7 0 8 0;
#X connect 0 0 9 0;
#X connect 9 0 10 0;
#X connect 0 0 11 0;
#X connect 11 0 12 0;
PD
(cd "$work" && timeout 60 pd -nogui -nosound -r 48000 -stderr -noprefs -path "$top/build/pd" -open "$work/rates.pd" \
  >"$work/pd.txt" 2>&1)
sed 's/^/    pd | /' "$work/pd.txt"
n() { grep -c -- "$1" "$work/pd.txt"; }
check "the library loads at Pd's 48 kHz, resampled from 8 kHz" test "$(n "trloc-example: 35 corners (6 x 4 tiles), 8 channels at 48000 Hz (resampled from 8000 Hz)")" -eq 1
check "[niw/trloc~ 4]: refused in one line before DSP and one after, naming the channels" \
  test "$(n "^error: niw/trloc~: $data: 8 channels, this object has 4 inlets; keeping the previous library$")" -eq 2
check "one file at 16 kHz: one line naming it" test "$(n "^error: niw/trloc~: .*rates/corner_2_2.wav: 16000 Hz, but .* has 8000 Hz .*keeping the previous library$")" -eq 1
check "a silent channel: one line naming the file and the channel" test "$(n "^error: niw/trloc~: .*silent/corner_4_1.wav.*channel 5.*keeping the previous library$")" -eq 1
check "no other error" test "$(n "^error")" -eq 4
check "the first library is still loaded" grep -q "^out: loaded 1$" "$work/pd.txt"
echo "$fails failed"
[ "$fails" -eq 0 ]
