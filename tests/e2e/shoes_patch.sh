#!/usr/bin/env bash
# patches/shoes.pd end to end with real parts: a socat pty pair stands in for the shoes'
# serial line, [comport] reads it inside pd -nogui -nosound, and what comes out is checked
# against the stream written into the other end: the console lines (heel strikes and toe
# offs per foot, their peak forces) and every /niw/shoe/force packet (real UDP, oscdump).
# The stream is a synthetic walk encoded as the firmware does (docs/formats.md, the shoes),
# with bounces inside the hysteresis band that a plain threshold would count as steps.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
set -u
top=${NIW_TOP:-$(cd "$(dirname "$0")/../.." && pwd)}
py=/usr/bin/python3
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2>/dev/null; done
  wait 2>/dev/null
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; echo "--- pd:"; cat "$work/pd.log"; exit 1; }

[ -f "$top/build/pd/niw/fsr.pd_linux" ] || fail "build/pd/niw/fsr.pd_linux missing (make externals)"

# A free UDP port for the OSC (so that a client on 9002 elsewhere does not interfere).
port=$($py -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')

# The stream, its expected frames and events; calibration: 0.05 N per code on every channel.
$py - "$work" "$top/tests/e2e/lib" <<'EOF'
import json, sys
work = sys.argv[1]
sys.path.insert(0, sys.argv[2])
from fsr_wire import frame as frame_bytes
N_PER_CODE = 0.05
ON, OFF = 5.0, 2.0          # shoes.pd's default thresholds (newtons)

def ramp(a, b, n):
    return [round(a + (b - a) * (i + 1) / n) for i in range(n)]

frames = []                 # codes per frame: left heel, left toe, right heel, right toe
steps = []                  # (foot, heel peak code, toe peak code)

def step(foot, heel_peak, toe_peak):
    h, t = [], []
    # heel strike and loading, a dip that stays above OFF, roll to the toe, push off
    h += ramp(0, heel_peak, 11); t += [0] * 11
    h += [heel_peak] * 10;       t += ramp(0, toe_peak // 2, 10)
    h += [60] * 4;               t += [toe_peak // 2] * 4       # 3 N: inside the band
    h += ramp(60, heel_peak - 40, 6); t += ramp(toe_peak // 2, toe_peak, 6)
    h += ramp(heel_peak - 40, 0, 10); t += [toe_peak] * 10
    h += [0] * 13;               t += ramp(toe_peak, 0, 13)
    # the unloaded foot flickers inside the band: 3..4.5 N, never above ON
    h += [60, 90, 70, 85, 60, 0];  t += [0, 0, 0, 0, 0, 0]
    for a, b in zip(h, t):
        frames.append([a, b, 0, 0] if foot == "left" else [0, 0, a, b])
    steps.append((foot, heel_peak, toe_peak))

frames += [[0, 0, 0, 0]] * 30
for k in range(4):
    step("left", 600 + 40 * k, 400 + 40 * k)
    if k < 3:
        step("right", 800 + 40 * k, 500 + 40 * k)
frames += [[0, 0, 0, 0]] * 30

with open(f"{work}/stream.bin", "wb") as f:
    for c in frames:
        f.write(frame_bytes(c))
with open(f"{work}/cal.csv", "w") as f:
    f.write("channel,force,adc\n")
    for ch in range(4):
        for code in (0, 256, 512, 768, 1023):
            f.write(f"{ch},{code * N_PER_CODE:g},{code}\n")
# the heel force printed at a strike is the first heel value above ON
strikes = []
for foot, hp, tp in steps:
    first = next(v for v in ramp(0, hp, 11) if v * N_PER_CODE > ON)
    strikes.append((foot, first * N_PER_CODE, hp * N_PER_CODE, tp * N_PER_CODE))
json.dump({"frames": [[c * N_PER_CODE for c in fr] for fr in frames], "steps": strikes},
          open(f"{work}/expected.json", "w"))
EOF
[ -s "$work/stream.bin" ] || fail "could not write the test stream"

# A device that does not exist, named as an abstraction argument ([shoes DEVICE BAUD]):
# one line from shoes.pd naming it (after [comport]'s own).
printf '#N canvas 0 0 400 200 12;\n#X obj 10 10 shoes %s 57600;\n' "$work/no-such-device" \
  >"$work/missing.pd"
(cd "$top" && timeout 20 pd -nogui -nosound -noprefs -stderr -path build/pd -path patches \
   -open "$work/missing.pd" -send "pd quit") >"$work/pd.log" 2>&1
grep -q "^shoes: could not open $work/no-such-device - check the device name$" "$work/pd.log" \
  || fail "no line naming the missing device"

socat pty,raw,echo=0,link="$work/shoe" pty,raw,echo=0,link="$work/host" 2>"$work/socat.log" &
pids+=($!)
for _ in $(seq 50); do [ -e "$work/shoe" ] && [ -e "$work/host" ] && break; sleep 0.1; done
[ -e "$work/host" ] || fail "socat made no pty pair"
device=$(readlink -f "$work/host")

oscdump -L "$port" >"$work/osc.log" 2>&1 &
pids+=($!)

(cd "$top" && exec pd -nogui -nosound -noprefs -stderr -path build/pd -path patches \
   -open patches/shoes.pd -send "shoes-osc localhost $port" \
   -send "shoes-calibration $work/cal.csv" -send "shoes-device $device" -send "pd dsp 1") \
   >"$work/pd.log" 2>&1 &
pdpid=$!
pids+=($pdpid)
for _ in $(seq 100); do grep -q "^shoes: reading" "$work/pd.log" && break; sleep 0.1; done
grep -q "^shoes: reading $device at 115200 baud" "$work/pd.log" || fail "shoes.pd did not open $device"

# Written at the shoes' real pace (115200 baud: 1470 frames/s), ten milliseconds at a time.
$py - "$work/stream.bin" "$work/shoe" <<'EOF'
import sys, time
data = open(sys.argv[1], "rb").read()
chunk = 8 * 15
with open(sys.argv[2], "wb", buffering=0) as out:
    for i in range(0, len(data), chunk):
        out.write(data[i:i + chunk])
        time.sleep(0.01)
EOF
sleep 1.5
kill "$pdpid" 2>/dev/null; wait "$pdpid" 2>/dev/null

$py - "$work" <<'EOF' || fail "the output does not match the stream"
import json, re, sys
work = sys.argv[1]
exp = json.load(open(f"{work}/expected.json"))
log = open(f"{work}/pd.log").read().splitlines()
bad = [l for l in log if "error" in l.lower() or "couldn't create" in l]
ok = True
def check(cond, msg):
    global ok
    if not cond:
        ok = False
        print("mismatch:", msg)

check(not bad, f"errors on the console: {bad}")
num = r"(-?[0-9.e+-]+)"
strike_re = re.compile(rf"^shoes: (left|right) heel-strike t {num} s force {num} N$")
off_re = re.compile(rf"^shoes: (left|right) toe-off t {num} s stance {num} s peak-heel {num} N peak-toe {num} N$")
strikes = [m.groups() for m in map(strike_re.match, log) if m]
offs = [m.groups() for m in map(off_re.match, log) if m]
for foot in ("left", "right"):
    want = [s for s in exp["steps"] if s[0] == foot]
    got_s = [s for s in strikes if s[0] == foot]
    got_o = [o for o in offs if o[0] == foot]
    print(f"{foot}: {len(got_s)} heel strikes, {len(got_o)} toe offs (expected {len(want)})")
    check(len(got_s) == len(want), f"{foot} heel strikes {len(got_s)} != {len(want)}")
    check(len(got_o) == len(want), f"{foot} toe offs {len(got_o)} != {len(want)}")
    for w, s, o in zip(want, got_s, got_o):
        check(abs(float(s[2]) - w[1]) < 1e-3, f"{foot} strike force {s[2]} != {w[1]}")
        check(abs(float(o[3]) - w[2]) < 1e-3, f"{foot} peak heel {o[3]} != {w[2]}")
        check(abs(float(o[4]) - w[3]) < 1e-3, f"{foot} peak toe {o[4]} != {w[3]}")
        check(float(o[1]) >= float(s[1]) and abs(float(o[2]) - (float(o[1]) - float(s[1]))) < 2e-3,
              f"{foot} stance {o[2]} is not toe-off t {o[1]} - strike t {s[1]}")
    ts = [float(s[1]) for s in got_s]
    check(ts == sorted(ts), f"{foot} strike times not increasing: {ts}")

# Every frame but the last (a binary frame waits for the next byte to confirm it) as
# /niw/shoe/force f f f f, in order, in newtons.
pk = []
for line in open(f"{work}/osc.log"):
    f = line.split()            # [timetag] address types values...
    if "/niw/shoe/force" in f:
        f = f[f.index("/niw/shoe/force"):]
        check(f[1] == "ffff", f"type tags {f[1]}")
        pk.append([float(v) for v in f[2:]])
want = exp["frames"][:-1]
print(f"OSC: {len(pk)} /niw/shoe/force packets (expected {len(want)})")
check(len(pk) == len(want), f"{len(pk)} packets != {len(want)} frames")
wrong = [i for i, (a, b) in enumerate(zip(pk, want)) if any(abs(x - y) > 1e-3 for x, y in zip(a, b))]
check(not wrong, f"{len(wrong)} packets differ from their frames, first at {wrong[:1]}: "
      f"{pk[wrong[0]] if wrong else ''} vs {want[wrong[0]] if wrong else ''}")
sys.exit(0 if ok else 1)
EOF
echo "PASS: shoes.pd decoded the walk, counted every step per foot and sent every frame over OSC"
