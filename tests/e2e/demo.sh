#!/usr/bin/env bash
# `make demo`'s script runs headless to the end, hears every simulated step and makes
# its picture (a shorter walk than the demo's default).
set -eu
NIW_DEMO_SECONDS=4 "$NIW_TOP/tests/demo/shoes-demo"
[ -s "$NIW_TOP/build/demo/shoes.png" ] || { echo "no picture"; exit 1; }
