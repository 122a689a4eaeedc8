#!/usr/bin/env bash
# `make demo`'s script runs headless to the end, every part succeeds (each checks its own
# result against the simulators' ground truth) and makes its picture; shorter runs than
# the demo's defaults.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
set -eu
NIW_DEMO_SECONDS=4 "$NIW_TOP/tests/demo/run"
for png in shoes/shoes.png floor/floor.png tracking/tracking.png navigation/navigation.png pavement/pavement.png eq/eq.png; do
  [ -s "$NIW_TOP/build/demo/$png" ] || { echo "no picture build/demo/$png"; exit 1; }
done
