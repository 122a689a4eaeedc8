#!/usr/bin/env bash
# The aggregator's feet tracker end to end, real parts only: `niw sim floor` streams a walk
# as /niw/floor/frame over UDP into the real pd running patches/floor-server.pd, which
# passes the frames on (with its contacts) to a second pd running patches/aggregator.pd:
# [niw/floor] -> [niw/feet 1000] (the stance tracker) -> /niw/foot to oscdump (liblo-tools). Every frame gives
# a left and a right /niw/foot, the same feet as `niw track --filter` (its default, the
# stance tracker) computes offline from the same frames; bad packets sent straight to the
# aggregator are counted, never crash it, and the stream goes on; with motion capture
# markers arriving too, [niw/fuse] gives each foot fused from both.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
# niw-test: alone
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
listen=19400 agg=19401 clients=19402

oscdump -L $clients > "$work/feet.txt" 2> "$work/oscdump.err" &
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/aggregator.pd" \
   -send "aggregator-listen $agg" -send "aggregator-clients localhost $clients" > "$work/agg.txt" 2>&1 &
agg_pid=$!
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/floor-server.pd" \
   -send "floor-server-listen $listen" -send "floor-server-aggregator localhost $agg" \
   -send "floor-server-tuio localhost 19433" > "$work/fs.txt" 2>&1 &
fs_pid=$!

check "aggregator.pd listens on the port it was given" wait_for_lines "$work/agg.txt" "listening on port $agg" 1 10
check "it sends /niw/foot to the clients' port given" wait_for_lines "$work/agg.txt" "/niw/foot to localhost:$clients" 1 5
check "floor-server.pd passes frames to the aggregator" \
  wait_for_lines "$work/fs.txt" "and the frames as received to localhost:$agg" 1 10
sleep 0.5

# A walk across the floor at 100 Hz, sensor noise 1% of body weight (0.57 N per sensor).
"$niw" sim floor --script cross --seconds 6 --rate 100 --noise 0.57 --seed 3 --udp "localhost:$listen" \
  -o "$work/frames.csv" --truth "$work/truth.csv" 2> "$work/sim.txt"
check "the aggregator saw the stream stop" wait_for_lines "$work/agg.txt" "stream stopped" 1 5
check "it counted all 600 frames, none lost or malformed" \
  grep -q "aggregator: frames 600 lost 0 late 0 badlength 0 nonfinite 0 malformed 0 unknown 0" "$work/agg.txt"
check "the tracker is tracking" grep -q "aggregator: .* tracking 1" "$work/agg.txt"
sleep 0.3
cp "$work/feet.txt" "$work/feet1.txt"

"$niw" track "$work/frames.csv" --filter -o "$work/offline.csv" \
  --truth "$work/truth.csv" 2> "$work/table.txt"
check "niw track --filter runs on the same frames" test $? -eq 0
sed 's/^/    /' "$work/table.txt"

"$py" - "$work" <<'EOF' || { fails=$((fails + 1)); failed_checks+="FAIL the feet checks (above)"$'\n'; }
import csv, math, sys
work = sys.argv[1]
from checks import check, done

msgs = [l.replace('"', "").split() for l in open(f"{work}/feet1.txt") if " /niw/foot " in l]
check("every /niw/foot is s f f f i", all(m[2] == "sfffi" and m[3] in ("left", "right") for m in msgs))
pairs = [(a, b) for a, b in zip(msgs[0::2], msgs[1::2])]
check(f"left then right once a frame ({len(pairs)} pairs)",
      len(msgs) % 2 == 0 and all(a[3] == "left" and b[3] == "right" for a, b in pairs))
rows = list(csv.reader(open(f"{work}/offline.csv")))[1:]
check(f"one pair per frame since tracking began ({len(pairs)} of {len(rows)} frames)", 500 <= len(pairs) <= len(rows))
tail = rows[len(rows) - len(pairs):]
worst, contact_diff = 0.0, 0
for (l, r), row in zip(pairs, tail):
    for k, m in enumerate((l, r)):
        x, y, th, c = float(m[4]), float(m[5]), float(m[6]), int(m[7])
        ex, ey, eth, ec = (float(v) for v in row[1 + 4 * k: 5 + 4 * k])
        worst = max(worst, abs(x - ex), abs(y - ey), abs(math.remainder(th - eth, 2 * math.pi)))
        contact_diff += c != int(ec)
check(f"the same feet as niw track offline (largest difference {worst:.2g}, float rounding)",
      worst < 1e-3 and contact_diff == 0)
check("no NaN or infinite value reached a client",
      all(math.isfinite(float(v)) for m in msgs for v in m[4:7]))
done()
EOF

# Bad input straight to the aggregator: a malformed packet, a frame of 143 values, a frame
# with NaN, a mocap marker (other parts of the aggregator take it; not an error), then a
# good stream again.
"$py" - $agg <<'EOF'
import socket, struct, sys
port = int(sys.argv[1])
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
def msg(addr, tags, *args):
    pad = lambda b: b + b"\0" * (4 - len(b) % 4)
    out = pad(addr.encode()) + pad(("," + tags).encode())
    for t, a in zip(tags, args):
        out += struct.pack(">i", a) if t == "i" else struct.pack(">f", a)
    return out
s.sendto(b"/niw/floor/fr\x00ame junk", ("127.0.0.1", port))
s.sendto(msg("/niw/floor/frame", "i" + "f" * 143, 600, *[0.0] * 143), ("127.0.0.1", port))
s.sendto(msg("/niw/floor/frame", "i" + "f" * 144, 601, *([0.0] * 143 + [float("nan")])), ("127.0.0.1", port))
s.sendto(msg("/niw/mocap/marker", "ifff", 1, 0.5, 0.5, 0.1), ("127.0.0.1", port))
EOF
sleep 0.5
"$niw" sim floor --script cross --seconds 2 --rate 100 --noise 0.57 --udp "localhost:$listen" 2> "$work/sim2.txt"
check "the second stream stopped" wait_for_lines "$work/agg.txt" "stream stopped" 2 5
# frame 600 (143 values) is dropped, so counts as lost too; frame 601's NaN is held at the
# sensor's last value and the frame used
check "the bad packets were counted (1 malformed, 1 bad length, 1 not finite: held), every good frame too" \
  grep -q "aggregator: frames 801 lost 1 late 0 badlength 1 nonfinite 1 malformed 1 unknown 0" "$work/agg.txt"
check "and reported, one line each kind" test "$(grep -c 'error' "$work/agg.txt")" -le 3
check "the tracker went on: /niw/foot kept coming" test "$(grep -c ' /niw/foot ' "$work/feet.txt")" -gt "$(grep -c ' /niw/foot ' "$work/feet1.txt")"
# Motion capture: the same kind of walk with markers on both shoes (/niw/mocap/marker right
# after each frame; frames and markers straight to the aggregator, so that each frame's
# markers arrive after it, as from one motion-capture-synchronised source), 30% of the feet occluded at random: [niw/fuse] sends
# /niw/foot/fused left|right x y z yaw force, close to the truth (markers, 1 mm noise)
# where the force tracker alone is not.
cp "$work/feet.txt" "$work/feet2.txt"
"$niw" sim floor --script cross --seconds 6 --rate 100 --noise 0.57 --seed 5 --udp "localhost:$agg" \
  --mocap-udp "localhost:$agg" --occlusion 0.3 -o "$work/frames3.csv" --truth "$work/truth3.csv" 2> "$work/sim3.txt"
check "the third stream stopped" wait_for_lines "$work/agg.txt" "stream stopped" 3 5
sleep 0.3
# A new stream after a pause is a new walker: the filters and the tracker start afresh
# (without that the old walker's loads and cloud carried over, and the feet stayed metres
# off for seconds), so they track it as well as `niw track` does on that stream alone.
"$niw" track "$work/frames3.csv" --filter -o "$work/offline3.csv" 2>/dev/null
"$py" - "$work" <<'EOF3' || { fails=$((fails + 1)); failed_checks+="FAIL the new walker's feet (above)"$'\n'; }
import csv, math, sys
work = sys.argv[1]
skip = sum(1 for _ in open(f"{work}/feet2.txt"))
msgs = [l.replace('"', "").split() for l in list(open(f"{work}/feet.txt"))[skip:] if " /niw/foot " in l]
live = [[float(v) for m in pair for v in m[4:8]] for pair in zip(msgs[0::2], msgs[1::2])]
offline = [[float(v) for v in r[1:9]] for r in list(csv.reader(open(f"{work}/offline3.csv")))[1:]]
truth = [[float(v) for v in r[1:9]] for r in list(csv.reader(open(f"{work}/truth3.csv")))[1:]]
def rms(est):  # over the frames with a true foot on the floor, that foot
    tr = truth[len(truth) - len(est):]
    e = [math.hypot(f[4 * k] - t[4 * k], f[4 * k + 1] - t[4 * k + 1]) for f, t in zip(est, tr) for k in (0, 1) if t[4 * k + 3]]
    return math.sqrt(sum(x * x for x in e) / len(e)), len(e)
(el, nl), (eo, no) = rms(live), rms(offline)
ok = len(live) >= 500 and el <= 1.5 * eo + 0.05
print(("ok   " if ok else "FAIL ") + f"after a pause the new walker is tracked afresh: {el:.2f} m rms with contact "
      f"({nl} foot-frames; niw track on that stream alone {eo:.2f} m)")
sys.exit(0 if ok else 1)
EOF3
"$py" - "$work" <<'PYEOF' || { fails=$((fails + 1)); failed_checks+="FAIL the fusion checks (above)"$'\n'; }
import csv, math, sys
work = sys.argv[1]
skip = sum(1 for _ in open(f"{work}/feet2.txt"))
lines = [l.replace('"', "").split() for l in list(open(f"{work}/feet.txt"))[skip:]]
truth = [[float(v) for v in r] for r in list(csv.reader(open(f"{work}/truth3.csv")))[1:]]
# frame k of the tracked stream: the k-th /niw/foot left; the walk starts off the floor
plain = [l for l in lines if l[1] == "/niw/foot" and l[3] == "left"]
offset = len(truth) - len(plain)
k, fused, track = -1, {0: [], 1: []}, {0: [], 1: []}
for l in lines:
    if l[1] == "/niw/foot":
        side = 0 if l[3] == "left" else 1
        k += side == 0
        tr = truth[offset + k]
        track[side].append(math.hypot(float(l[4]) - tr[1 + 4 * side], float(l[5]) - tr[2 + 4 * side]))
    elif l[1] == "/niw/foot/fused" and k >= 0:
        side = 0 if l[3] == "left" else 1
        tr = truth[offset + k]
        fused[side].append((math.hypot(float(l[4]) - tr[1 + 4 * side], float(l[5]) - tr[2 + 4 * side]), float(l[6])))
ok = all(fused[s] for s in (0, 1))
rms = lambda v: math.sqrt(sum(x * x for x in v) / len(v)) if v else math.inf
ef = rms([e for s in (0, 1) for e, _ in fused[s]])
et = rms([e for s in (0, 1) for e in track[s]])
zs = [z for s in (0, 1) for _, z in fused[s]]
print(("ok   " if ok and len(zs) > 1000 else "FAIL ") + f"/niw/foot/fused for both feet ({len(zs)} messages)")
print(("ok   " if ef < 0.03 and ef < et / 3 else "FAIL ") +
      f"fused within 3 cm rms of the truth with 30% occlusion ({ef * 100:.1f} cm; the force tracker alone {et * 100:.0f} cm)")
print(("ok   " if zs and -0.02 < min(zs) and max(zs) < 0.2 else "FAIL ") +
      f"heights plausible ({min(zs, default=0):.3f}..{max(zs, default=0):.3f} m)")
sys.exit(0 if ok and len(zs) > 1000 and ef < 0.03 and ef < et / 3 and -0.02 < min(zs) and max(zs) < 0.2 else 1)
PYEOF
check "the data server printed no error" bash -c "! grep -qi error '$work/fs.txt'"
kill $agg_pid $fs_pid 2>/dev/null
# on failure: the aggregator's last lines, then what failed (the runner shows the log's tail)
if [ $fails -ne 0 ]; then sed 's/^/    agg | /' "$work/agg.txt" | tail -20; printf '%s' "$failed_checks"; fi
exit $((fails > 0))
