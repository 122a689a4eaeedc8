#!/usr/bin/env bash
# The tile family through `niw eq design` with its defaults (the size chosen for each
# tile: docs/eq.md), as the markdown table docs/eq.md shows: for every tile its chosen
# bands, warp and low-delay order, the deviation over the band the target is judged on
# (20-800 Hz, or from where the roll-off is within the boost limit), the added delay.
#   - family seeds 1-12 (looked at while the rule was written) and 101-112 (held out:
#     never looked at before the rule was fixed), unloaded;
#   - the simulated tile (`niw sim tile`) at 0-1500 N;
#   - family seeds 101-104 at 600 N measured back: the sweep (`niw eq sweep`) through the
#     tile (numpy convolution), `niw eq measure`, the design from the measured response
#     judged on the true one (python, from the design's FILTER.wav).
# Run from the top after `make cli`:   bench/eq_family.sh > /tmp/family.md
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
niw=$top/build/bin/niw
py=/usr/bin/python3
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
row() {  # row NAME DESIGN-OUTPUT
  sed -n 's/^chose: \([0-9]*\) bands, warp \([0-9.]*\), low-delay order \([0-9]*\): \(.*\)$/\1 \2 \3 \4/p' "$2" | {
    read -r k w p why
    judged=$(echo "$why" | sed -n 's/.* over \([0-9]*\)-800 Hz (below.*/\1/p')
    meets=$(echo "$why" | grep -q "that meets" && echo yes || echo NO)
    dev=$(echo "$why" | sed -n 's/.*(+-\([0-9.]*\) dB, \([-0-9.]*\) ms)$/\1/p')
    [ -n "$dev" ] || dev=$(echo "$why" | sed -n 's/.*comes closest (+-\([0-9.]*\) dB)$/\1/p')
    del=$(sed -n 's/^added delay: \([-0-9.]*\) ms.*/\1/p' "$2")
    full=$(sed -n 's/^in-band deviation: +-\([0-9.]*\) dB.*/\1/p' "$2")
    echo "| $1 | $k | $w | $p | ${judged:-20}-800 | +-$dev | +-$full | $del | $meets |"
  }
}
echo "| tile | bands | warp | order | judged over (Hz) | deviation there | over 20-800 Hz | added delay (ms) | meets +-1.5 dB |"
echo "|---|---|---|---|---|---|---|---|---|"
for seed in $(seq 1 12) $(seq 101 112); do
  "$niw" sim tile --family "$seed" -o "$tmp/ir.wav"
  "$niw" eq design --ir "$tmp/ir.wav" -o "$tmp/f.wav" > "$tmp/d.txt"
  tag="family $seed"; [ "$seed" -gt 100 ] && tag="family $seed (held out)"
  row "$tag" "$tmp/d.txt"
done
for load in 0 250 500 750 1000 1250 1500; do
  "$niw" sim tile --load "$load" -o "$tmp/ir.wav"
  "$niw" eq design --ir "$tmp/ir.wav" -o "$tmp/f.wav" > "$tmp/d.txt"
  row "sim tile, $load N" "$tmp/d.txt"
done
"$niw" eq sweep -o "$tmp/sweep.wav" > /dev/null
for seed in 101 102 103 104; do
  "$niw" sim tile --family "$seed" --load 600 -o "$tmp/ir.wav"
  NIW_TOP=$top PYTHONPATH=$top/tests/e2e/lib "$py" - "$tmp" <<'PY'
import sys
import numpy as np
import pdrun
t = sys.argv[1]
x, rate = pdrun.read_float_wav(f"{t}/sweep.wav")
h, _ = pdrun.read_float_wav(f"{t}/ir.wav")
n = len(x) + len(h)
y = np.fft.irfft(np.fft.rfft(x, 1 << int(np.ceil(np.log2(n)))) * np.fft.rfft(h, 1 << int(np.ceil(np.log2(n)))))[:n]
pdrun.write_wav(f"{t}/rec.wav", y, rate)
PY
  "$niw" eq measure --recording "$tmp/rec.wav" -o "$tmp/measured.wav" > /dev/null
  "$niw" eq design --ir "$tmp/measured.wav" -o "$tmp/f.wav" > "$tmp/d.txt"
  # judged on the true tile: its response times the design's FILTER.wav
  judged=$(NIW_TOP=$top PYTHONPATH=$top/tests/e2e/lib "$py" - "$tmp" <<'PY'
import sys
import numpy as np
import pdrun
t = sys.argv[1]
h, rate = pdrun.read_float_wav(f"{t}/ir.wav")
c, _ = pdrun.read_float_wav(f"{t}/f.wav")
n = 1 << 18
f = np.geomspace(20, 800, 400)
grid = np.arange(n // 2 + 1) * rate / n
H = np.interp(f, grid, np.abs(np.fft.rfft(h, n)))
C = np.interp(f, grid, np.abs(np.fft.rfft(c, n)))
d = 20 * np.log10(H * C)
print(f"{(d.max() - d.min()) / 2:.2f}")
PY
)
  row "family $seed at 600 N, measured back (on the true tile: +-$judged dB over 20-800 Hz)" "$tmp/d.txt"
done
