#!/usr/bin/env bash
# patches/floor-haptics.pd end to end, real parts only: `niw sim floor` streams a walk
# across the floor as /niw/floor/frame over UDP in real time into pd -nosound running the
# patch ([niw/floor] -> [clone 36 floor-haptics-tile] -> one [niw/fbeq~ -channels 36 64
# band 1] -> [dac~ 1..36]), which records its 36 outputs with [writesf~ 36]. From the frames the simulator
# wrote, the test finds every footstep offline (a tile's load, the sum of its four
# sensors, rising through 40 N; re-armed below 20 N) and checks that
#   - pd reports the same steps, tile by tile, in the same order;
#   - every step is a burst of vibration on its tile's channel (K + 1), at the step's time
#     (relative to the first step, within 40 ms: frames arrive every 10 ms over UDP and pd
#     runs on the system clock), the bursts on the channels in the order of the steps;
#   - the channels of tiles never stepped on stay silent;
#   - the equaliser's channels followed their tiles' loads (status: a tile stepped on made
#     new taps as its load changed; one that never carried a load did not);
#   - opening the patch prints no line twice (the load table: one line), and nothing
#     printed an error.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
# niw-test: alone
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
listen=19510 remote=19519

pd -nogui -nosound -r 48000 -noprefs -stderr -path "$top/build/pd" -open "$top/patches/floor-haptics.pd" \
   -open "$lib/remote.pd" -send "test-remote listen $remote" -send "floor-haptics-listen $listen" \
   -send "floor-haptics-record $work/out.wav" -send "pd dsp 1" > "$work/pd.txt" 2>&1 &
check "floor-haptics.pd listens on the port it was given" wait_for_lines "$work/pd.txt" "listening on port $listen" 1 10
check "the equaliser read its load table" wait_for_lines "$work/pd.txt" "tile-loads.csv: .* loads, 0-1500 N, 64 bands" 1 10
sleep 0.5
check "the load table is reported once" test "$(grep -c 'tile-loads.csv' "$work/pd.txt")" -eq 1
check "opening the patch printed no line twice" test -z "$(sort "$work/pd.txt" | uniq -d)"
"$niw" sim floor --script cross --seconds 6 --rate 100 --noise 0.57 --seed 3 --udp "localhost:$listen" \
  -o "$work/frames.csv" --truth "$work/truth.csv" 2> "$work/sim.txt"
check "niw sim floor streamed the walk" test -s "$work/frames.csv"
sleep 0.5
send() { $py -c 'import socket, sys; socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(sys.argv[1].encode() + b";\n", ("127.0.0.1", int(sys.argv[2])))' "$1" $remote; }
send "floor-haptics-record stop"
send "floor-haptics-eq status"
sleep 1
check "the recording is there" test -s "$work/out.wav"

NIW_TOP=$top "$py" - "$work" <<'EOF' || fails=$((fails + 1))
import csv, os, re, sys
import numpy as np
import pdrun
work = sys.argv[1]
from checks import check, done

rows = list(csv.reader(open(f"{work}/frames.csv")))[1:]
t = np.array([float(r[0]) for r in rows])
s = np.array([[float(v) for v in r[1:145]] for r in rows])
loads = np.zeros((len(rows), 36))
for r in range(6):
    for c in range(6):
        for a in (0, 1):
            for b in (0, 1):
                loads[:, 6 * r + c] += s[:, 12 * (2 * r + a) + 2 * c + b]
steps = []  # (time, tile)
for k in range(36):
    armed = True
    for n in range(1, len(t)):
        if loads[n, k] < 20:
            armed = True
        if armed and loads[n, k] >= 40 and loads[n - 1, k] < 40:
            steps.append((t[n], k))
            armed = False
steps.sort()
con = open(f"{work}/pd.txt").read()
live = [int(m) for m in re.findall(r"floor-haptics: step tile (\d+) amplitude", con)]
check(f"{len(steps)} steps in the frames (tiles {[k for _, k in steps]})", len(steps) >= 8)
check(f"pd reported the same steps in the same order ({live})", live == [k for _, k in steps])

x, rate = pdrun.read_float_wav(f"{work}/out.wav")
check(f"the recording has 36 channels at 48 kHz ({x.shape[1] if x.ndim == 2 else 1}, {rate})",
      x.ndim == 2 and x.shape[1] == 36 and rate == 48000)
win = 240  # 5 ms
env = np.sqrt(np.mean(x[: len(x) // win * win].reshape(-1, win, 36) ** 2, axis=1))
stepped = sorted({k for _, k in steps})
quiet = [k for k in range(36) if k not in stepped]
check(f"the {len(quiet)} tiles never stepped on are silent (largest {np.max(np.abs(x[:, quiet])):.1e})",
      np.max(np.abs(x[:, quiet])) == 0)
bursts = []  # (time, channel)
for k in stepped:
    e = env[:, k]
    thr = 0.05 * e.max()
    on = False
    for i in range(len(e)):
        if not on and e[i] > thr:
            bursts.append((i * win / rate, k))
            on = True
        elif on and e[i] < 0.01 * e.max() and np.all(e[i:i + 20] < 0.01 * e.max()):
            on = False
bursts.sort()
per_tile = {k: sum(1 for _, j in steps if j == k) for k in stepped}
got = {k: sum(1 for _, j in bursts if j == k) for k in stepped}
check(f"one burst on a tile's channel per step on it ({got} vs {per_tile})", got == per_tile)
check("the bursts come on the channels in the order of the steps",
      [k for _, k in bursts] == [k for _, k in steps])
if len(bursts) == len(steps):
    rel_s = np.array([tt for tt, _ in steps]) - steps[0][0]
    rel_b = np.array([tt for tt, _ in bursts]) - bursts[0][0]
    err = np.max(np.abs(rel_s - rel_b))
    check(f"each burst at its step's time relative to the first within 40 ms (largest {1000 * err:.1f} ms)", err < 0.040)
# the equaliser's status, a list of 36: loadupdates > 1 only where a load came and went
found = re.search(r"floor-haptics-eq: loadupdates((?: \d+)+)", con)
ups = [int(v) for v in found.group(1).split()] if found else []
loaded = int(np.sum(loads.max(axis=0) >= 2.5))
moved = sum(1 for u in ups if u > 1)
check(f"36 channels reported; {moved} made new taps as their loads changed: at least the {len(stepped)} "
      f"stepped on, at most the {loaded} that ever carried 2.5 N", len(ups) == 36 and len(stepped) <= moved <= loaded)
check("no error on the console", "error" not in con.lower())
done()
EOF
if [ $fails -ne 0 ]; then grep -v 'tile-loads.csv\|floor-haptics-eq' "$work/pd.txt" | tail -20 | sed 's/^/    pd | /'; fi
echo "floor_haptics: $fails failed"
[ "$fails" -eq 0 ]
