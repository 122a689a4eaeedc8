#!/usr/bin/env bash
# Crouch and jump zoom in the real data server, in real time: `niw sim floor` streams a
# crouch session, a jump session (each after stepping on: the standing weight is
# estimated by [niw/dtw]'s weight auto) and a walk across over UDP into pd running
# patches/floor-server.pd, whose [weight-gestures] sends /niw/gesture and /niw/nav/zoom
# to oscdump. Every crouch zooms in by 2 and every jump out by 2, once each; the walk (its
# walker's weight given) makes no gesture.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
set -u
. "$(dirname "$0")/lib/common.sh"
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
listen=19600 clients=19602

oscdump -L $clients > "$work/osc.txt" 2>/dev/null &
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/floor-server.pd" \
   -send "floor-server-listen $listen" -send "floor-server-aggregator localhost 19601" \
   -send "floor-server-tuio localhost 19633" -send "weight-gestures-osc localhost $clients" \
   -open "$lib/remote.pd" -send "test-remote listen 19699" > "$work/pd.txt" 2>&1 &
for _ in $(seq 100); do grep -q "listening on port $listen" "$work/pd.txt" && break; sleep 0.1; done
sleep 0.3
gestures() { grep -c "/niw/gesture sf \"$1\"" "$work/osc.txt"; }
zooms() { grep -c "/niw/nav/zoom f $1" "$work/osc.txt"; }

"$niw" sim floor --script crouch --seconds 14 --udp "localhost:$listen" --events "$work/crouch.csv" 2>/dev/null
sleep 1.6   # the floor empty for longer than twice the weight window: the next user is new
n=$(($(wc -l < "$work/crouch.csv") - 1))
check "a crouch session ($n crouches, 70 kg): one /niw/gesture crouch each" test "$(gestures crouch)" -eq "$n" -a "$n" -ge 3
check "each zooms in by 2" test "$(zooms 2.000000)" -eq "$n"
check "no jump seen" test "$(gestures jump)" -eq 0

"$niw" sim floor --script jump --seconds 13 --mass 90 --seed 7 --udp "localhost:$listen" --events "$work/jump.csv" 2>/dev/null
sleep 1.6
m=$(($(wc -l < "$work/jump.csv") - 1))
check "a jump session ($m jumps, another user: 90 kg): one /niw/gesture jump each" test "$(gestures jump)" -eq "$m" -a "$m" -ge 3
check "each zooms out by 2" test "$(zooms 0.500000)" -eq "$m"
check "no further crouch" test "$(gestures crouch)" -eq "$n"

# A walk has no still stretch to weigh the walker by: give the weight, as a user would
# (otherwise nothing would be matched and this check would prove nothing).
/usr/bin/python3 -c 'import socket; socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(b"weight-gestures-dtw weight 686.5;\n", ("127.0.0.1", 19699))'
sleep 0.2
"$niw" sim floor --script cross --seconds 10 --udp "localhost:$listen" 2>/dev/null
sleep 1.6
check "walking across makes no gesture" test "$(grep -c /niw/gesture "$work/osc.txt")" -eq $((n + m))
check "pd printed no error" bash -c "! grep -qi error '$work/pd.txt'"
[ $fails -eq 0 ] || { sed 's/^/    pd | /' "$work/pd.txt" | tail -15; sed 's/^/    osc | /' "$work/osc.txt"; }
exit $((fails > 0))
