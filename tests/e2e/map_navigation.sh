#!/usr/bin/env bash
# patches/map-navigation.pd end to end, real parts only: `niw sim floor` streams the
# navigation scripts as /niw/floor/frame over UDP into pd running floor-server.pd, whose
# contacts go to a second pd running map-navigation.pd; oscdump receives its /niw/nav/pan
# and /niw/nav/zoom. Bezel (the default): the foot out to the north-east pans north-east;
# a crouch's /niw/nav/zoom 2 (as weight-gestures sends it) zooms in by 2; the paradigm
# switched live to magic-tape: walking past the tape pans east; a bad paradigm is refused
# with one line and the stream goes on.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
# niw-test: alone
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
listen=19450 map=19452 out=19453 remote=19459

oscdump -L $out > "$work/nav.txt" 2> "$work/oscdump.err" &
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/map-navigation.pd" -open "$lib/remote.pd" \
   -send "test-remote listen $remote" -send "map-navigation-listen $map" \
   -send "map-navigation-out localhost $out" > "$work/map.txt" 2>&1 &
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/floor-server.pd" \
   -send "floor-server-listen $listen" -send "floor-server-aggregator localhost $map" \
   -send "floor-server-tuio localhost 19454" -send "floor-server-forward 0" \
   -send "weight-gestures-osc localhost 19455" > "$work/fs.txt" 2>&1 &

send() { $py -c 'import socket, sys; socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(sys.argv[1].encode() + b";\n", ("127.0.0.1", int(sys.argv[2])))' "$1" $remote; }
check "map-navigation.pd listens on the port it was given" wait_for_lines "$work/map.txt" "listening on port $map" 1 10
check "and sends to the port given" wait_for_lines "$work/map.txt" "to localhost:$out" 1 5
check "floor-server.pd is up" wait_for_lines "$work/fs.txt" "listening on port $listen" 1 10
sleep 0.5

# 1) bezel: stand, lift the left foot, put it down 0.43 m north-east of the right
"$niw" sim floor --script pivot --seconds 5 --rate 100 --udp "localhost:$listen" 2>/dev/null
check "the pivot was set (console)" wait_for_lines "$work/map.txt" "pivot set: contact" 1 3
sleep 0.3
cp "$work/nav.txt" "$work/nav1.txt"
# 2) a crouch's zoom, as weight-gestures sends it
$py - $map <<'EOF'
import socket, struct, sys
m = b"/niw/nav/zoom\0\0\0,f\0\0" + struct.pack(">f", 2.0)
socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(m, ("127.0.0.1", int(sys.argv[1])))
EOF
"$niw" sim floor --script stand --seconds 0.5 --rate 100 --udp "localhost:$listen" 2>/dev/null
sleep 0.3
cp "$work/nav.txt" "$work/nav2.txt"
# 3) live: magic-tape, a bad paradigm refused on the way
send "map-navigation-paradigm teleport"
send "map-navigation-paradigm magic-tape"
sleep 0.3
"$niw" sim floor --script tape --seconds 6 --rate 100 --udp "localhost:$listen" 2>/dev/null
sleep 0.3

"$py" - "$work" <<'EOF' || fails=$((fails + 1))
import math, sys
work = sys.argv[1]
from checks import check, done
def msgs(path):
    out = []
    for l in open(path):
        f = l.split()
        if len(f) >= 4 and f[1].startswith("/niw/nav/"):
            out.append((f[1], [float(v) for v in f[3:]]))
    return out
one = msgs(f"{work}/nav1.txt")
pans = [v for a, v in one if a == "/niw/nav/pan"]
check(f"bezel: one /niw/nav/pan per frame ({len(pans)} of 500)", len(pans) == 500)
ne = [v for v in pans if math.hypot(*v) > 0.3]
ang = [math.degrees(math.atan2(v[1], v[0])) for v in ne]
check(f"bezel: the foot out to the north-east pans north-east ({len(ne)} frames, "
      f"{min(ang, default=0):.0f}..{max(ang, default=0):.0f} degrees)", len(ne) > 150 and all(35 <= a <= 55 for a in ang))
check("bezel: no zoom change yet", not any(a == "/niw/nav/zoom" for a, _ in one))
two = msgs(f"{work}/nav2.txt")[len(one):]
zooms = [v[0] for a, v in two if a == "/niw/nav/zoom"]
check(f"a crouch's /niw/nav/zoom 2 comes out as one zoom factor 2 ({zooms})", zooms == [2.0])
three = msgs(f"{work}/nav.txt")[len(one) + len(two):]
east = [v for a, v in three if a == "/niw/nav/pan" and v[0] > 0.3]
check(f"magic-tape, switched live: past the tape it pans east ({len(east)} frames)",
      len(east) > 100 and all(abs(v[1]) < 0.15 for v in east))
check("nothing else: /niw/nav/pan and /niw/nav/zoom only",
      all(a in ("/niw/nav/pan", "/niw/nav/zoom") for a, _ in msgs(f"{work}/nav.txt")))
done()
EOF
check "the bad paradigm: one line naming it" test "$(grep -c "paradigm teleport: not classic" "$work/map.txt")" -eq 1
check "no other error" test "$(grep -ci error "$work/map.txt")" -eq 1
kill $(jobs -p) 2>/dev/null
if [ $fails -ne 0 ]; then sed 's/^/    map | /' "$work/map.txt" | tail -20; fi
exit $((fails > 0))
