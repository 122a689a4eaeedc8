#!/usr/bin/env bash
# Measuring a tile, real parts only: `niw eq sweep` writes the sweep; the real pd plays it
# through the "tile" — [niw/fir~] holding the simulated tile's impulse response (`niw sim
# tile --load 500`), once clean and once followed by a mild second-order distortion
# ([expr~], as an actuator driven hard adds) — and records it; `niw eq measure` turns
# each recording back into an impulse response, which matches the tile's own over the
# sweep's band (numpy), and `niw eq design` flattens the tile from the measured response
# as well as from the true one. Bad input: one line, non-zero exit, nothing written.
set -u
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
py=/usr/bin/python3

"$niw" sim tile --load 500 -o "$work/tile.wav" > /dev/null
check "niw eq sweep writes the sweep" "$niw" eq sweep --seconds 3 -o "$work/sweep.wav"

NIW_TOP=$top "$py" - "$work" <<'PYEOF' || { fails=$((fails + 1)); failed_checks+="FAIL the recordings (above)"$'\n'; }
import os, sys
import numpy as np
import pdrun
work = sys.argv[1]
sweep, rate = pdrun.read_float_wav(f"{work}/sweep.wav")
# the sweep, then a second of silence for the tile's ring-down
pdrun.write_wav(f"{work}/play.wav", np.concatenate([sweep, np.zeros(rate)]), rate)
r = pdrun.run(work, [
    {"name": "clean", "input": f"{work}/play.wav", "objects": ["niw/fir~"]},
    {"name": "driven", "input": f"{work}/play.wav", "objects": ["niw/fir~", "expr~ $v1 + 0.05 * $v1 * $v1"]},
], events=[(-1, f"clean open {work}/tile.wav"), (-1, f"driven open {work}/tile.wav")], seconds=4.0, rate=rate)
ok = r["rc"] == 0 and r["clean"] is not None and r["driven"] is not None and "error" not in r["console"]
for name in ("clean", "driven"):
    if r[name] is not None:
        pdrun.write_wav(f"{work}/rec-{name}.wav", r[name], rate)
print(("ok   " if ok else "FAIL ") + "pd played the sweep through the tile ([niw/fir~]) and recorded it")
if not ok:
    print(r["console"])
sys.exit(0 if ok else 1)
PYEOF

for name in clean driven; do
  check "niw eq measure: the $name recording -> an impulse response" \
    "$niw" eq measure --recording "$work/rec-$name.wav" --seconds 3 -o "$work/ir-$name.wav"
done

NIW_TOP=$top "$py" - "$work" <<'PYEOF' || { fails=$((fails + 1)); failed_checks+="FAIL the measured responses (above)"$'\n'; }
import os, sys
import numpy as np
import pdrun
work = sys.argv[1]
tile, rate = pdrun.read_float_wav(f"{work}/tile.wav")
f = np.geomspace(40, 500, 200)  # two octaves inside the sweep's 10-2000 Hz
def response_db(h):
    w = 2 * np.pi * f / rate
    return 20 * np.log10(np.abs(np.exp(-1j * np.outer(w, np.arange(len(h)))) @ h))
ref = response_db(tile)
bad = 0
for name, tol in (("clean", 0.15), ("driven", 0.3)):
    # clean: measured 0.09 dB at 40 Hz, a few hundredths above 60 Hz: the band limits'
    # ring-down (the unit test EqSweep.DeconvolutionRecoversTheTileResponse sees the same);
    # driven: 5% second-order distortion, whose harmonics fall at negative times and are
    # cut; what stays in the band (the slowly varying rectified part) adds about a tenth
    # of a dB (measured 0.21 dB)
    h, r = pdrun.read_float_wav(f"{work}/ir-{name}.wav")
    dev = np.max(np.abs(response_db(h) - ref))
    ok = r == rate and dev < tol
    bad += not ok
    print(("ok   " if ok else "FAIL ") + f"the {name} measurement is the tile's response over 40-500 Hz within {tol} dB "
          f"(largest difference {dev:.3f} dB)")
sys.exit(1 if bad else 0)
PYEOF

# the measured response designs as good a compensation as the true one: with the bank
# fixed (64 bands, warp band: the figures stay comparable from one version to the next)
# and with the size chosen for each response (the defaults)
dev() { sed -n 's/^in-band deviation: +-\([0-9.]*\) dB.*/\1/p' "$1"; }
for how in "--bands 64 --warp band" ""; do
  # shellcheck disable=SC2086
  "$niw" eq design --ir "$work/tile.wav" $how -o "$work/comp-true.wav" > "$work/design-true.txt"
  # shellcheck disable=SC2086
  "$niw" eq design --ir "$work/ir-clean.wav" $how -o "$work/comp-measured.wav" > "$work/design-measured.txt"
  check "niw eq design ${how:-(defaults)} from the measured response flattens the tile: +-$(dev "$work/design-measured.txt") dB (from the true response +-$(dev "$work/design-true.txt") dB)" \
    "$py" -c "import sys; a, b = float(sys.argv[1]), float(sys.argv[2]); sys.exit(0 if a <= 1.5 and abs(a - b) < 0.2 else 1)" \
    "$(dev "$work/design-measured.txt")" "$(dev "$work/design-true.txt")"
done

# bad input: one line on stderr, a non-zero exit, nothing written
"$py" -c "
import sys; sys.path.insert(0, '$top/tests/e2e/lib'); import pdrun, numpy as np
pdrun.write_wav('$work/silent.wav', np.zeros(48000 * 4))
pdrun.write_wav('$work/short.wav', np.ones(48000))
pdrun.write_wav('$work/r44.wav', np.ones(44100 * 4), 44100)"
bad_case() {  # bad_case WHAT EXPECTED-WORDS ARGS...
  local what=$1 words=$2; shift 2
  rm -f "$work/out.wav"
  "$niw" eq measure "$@" -o "$work/out.wav" > /dev/null 2> "$work/err.txt"
  local rc=$?
  check "$what: refused ($(head -1 "$work/err.txt"))" \
    test $rc -ne 0 -a "$(wc -l < "$work/err.txt")" -eq 1 -a ! -e "$work/out.wav"
  check "$what: the error names it" grep -q -- "$words" "$work/err.txt"
}
bad_case "a missing recording" "nothere.wav" --recording "$work/nothere.wav" --seconds 3
bad_case "a silent recording" "silent" --recording "$work/silent.wav" --seconds 3
bad_case "a recording shorter than the sweep" "shorter than" --recording "$work/short.wav" --seconds 3
bad_case "a rate that is not the recording's" "44100" --recording "$work/r44.wav" --rate 48000 --seconds 3
bad_case "a sweep band beyond the rate" "sweep" --recording "$work/rec-clean.wav" --f2 30000 --seconds 3
rm -f "$work/out.wav"; "$niw" eq sweep --f1 100 --f2 50 -o "$work/out.wav" 2> "$work/err.txt" > /dev/null
rc=$?
check "niw eq sweep with f1 > f2: refused, nothing written ($(head -1 "$work/err.txt"))" test $rc -ne 0 -a ! -e "$work/out.wav"

[ $fails -ne 0 ] && printf '%s' "$failed_checks"
exit $((fails > 0))
