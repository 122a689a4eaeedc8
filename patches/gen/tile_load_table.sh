#!/usr/bin/env bash
# Writes patches/tables/tile-loads.csv (and its copy help/tile-loads.csv for [niw/fbeq~]'s
# help patch): the load table of the simulated tile (`niw sim tile`) for [niw/fbeq~ 64 band
# 1]: every 50 N from 0 to 1500 N, the subband gains `niw eq design` fits with that bank
# fixed (--bands 64 --warp band, fbe-lowdelay), in dB. 50 N apart the modes move by under
# 2% from row to row and every load between rows is within 0.01 dB of the rows beside it
# (docs/eq.md has the figures for rows 500, 250, 100 and 50 N apart, and for rows fitted
# beyond the band, which only sparser tables need). A real floor would use its tiles'
# measured responses instead (niw eq design --ir MEASURED.wav --gains ...).
# Run from the top after `make`:   patches/gen/tile_load_table.sh
set -eu
top=$(cd "$(dirname "$0")/../.." && pwd)
niw=$top/build/bin/niw
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
out=$top/patches/tables/tile-loads.csv
{
  echo "# The simulated tile's load table for [niw/fbeq~ 64 band 1] at 48 kHz: subband gains in dB"
  echo "# (band 0 at DC) that niw eq design fits at each load. Written by patches/gen/tile_load_table.sh."
  echo "# Rows every 50 N; loads between rows are blended (docs/eq.md)."
  printf 'load_n'
  for i in $(seq 0 63); do printf ',db_%d' "$i"; done
  echo
  for load in $(seq 0 50 1500); do
    "$niw" sim tile --load "$load" -o "$tmp/ir.wav"
    "$niw" eq design --ir "$tmp/ir.wav" --bands 64 --warp band --gains "$tmp/g.csv" -o "$tmp/f.wav" >/dev/null
    /usr/bin/python3 -c '
import math, sys
rows = open(sys.argv[1]).read().split("\n")[1:]
db = ["%.4f" % (20 * math.log10(max(float(r.split(",")[2]), 1e-4))) for r in rows if r]
print(sys.argv[2] + "," + ",".join(db))' "$tmp/g.csv" "$load"
  done
} > "$out"
cp "$out" "$top/help/tile-loads.csv"
echo "wrote $out"
