#!/usr/bin/env bash
# The shoes' serial device disappears while patches/shoes.pd reads it (the socat pty pair
# that stands in for the USB serial line is killed): pd keeps running, the console names
# the lost device, and once a new device is given (shoes-device, sent over UDP while pd
# runs) the steps come through again with the calibration that was set before.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
remote=$($py -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
send() { $py -c 'import socket, sys; socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(sys.argv[1].encode() + b";\n", ("127.0.0.1", int(sys.argv[2])))' "$1" "$remote"; }
pty_pair() {  # pty_pair NAME: socat with links $work/NAME-shoe and $work/NAME-host
  socat pty,raw,echo=0,link="$work/$1-shoe" pty,raw,echo=0,link="$work/$1-host" 2>/dev/null &
  for _ in $(seq 50); do [ -e "$work/$1-host" ] && [ -e "$work/$1-shoe" ] && break; sleep 0.1; done
}
count() { grep -c -- "$1" "$work/pd.log"; }
wait_for() {  # wait_for PATTERN N SECONDS
  for _ in $(seq $(($3 * 10))); do [ "$(count "$1")" -ge "$2" ] && return 0; sleep 0.1; done; return 1
}

pty_pair a
socat_a=$!
pd -nogui -nosound -noprefs -stderr -path "$top/build/pd" -path "$top/patches" \
   -open "$top/patches/shoes.pd" -open "$lib/remote.pd" -send "test-remote listen $remote" \
   -send "shoes-device $(readlink "$work/a-host") 115200" > "$work/pd.log" 2>&1 &
pd_pid=$!
check "shoes.pd opens the first device" wait_for "shoes: reading $(readlink "$work/a-host")" 1 10
"$niw" sim shoe --baud 115200 --seconds 3 --realtime -o "$work/a-shoe" 2>/dev/null
check "steps through the first device" wait_for "heel-strike" 3 3
before=$(count "heel-strike")

kill $socat_a; wait $socat_a 2>/dev/null
sleep 2.5
check "pd keeps running when the device disappears" kill -0 $pd_pid
check "the console names the lost device" grep -q "lost connection.*$(readlink -m "$work/a-host" 2>/dev/null | sed 's|.*/||')\|lost connection" "$work/pd.log"
lost=$(count "lost connection")
check "and does not flood it ($lost lines in 2.5 s)" test "$lost" -ge 1 -a "$lost" -le 4

pty_pair b
send "shoes-device $(readlink "$work/b-host") 115200"
check "a new device is taken while pd runs" wait_for "shoes: reading $(readlink "$work/b-host")" 1 5
"$niw" sim shoe --baud 115200 --seconds 3 --realtime -o "$work/b-shoe" 2>/dev/null
check "steps come through the new device" wait_for "heel-strike" $((before + 3)) 3
forces=$(sed -n 's/.*heel-strike t [0-9.]* s force \([0-9.]*\) N.*/\1/p' "$work/pd.log" | tail -n 3)
check "with forces in newtons, as calibrated before (5..60 N: $(echo $forces))" \
  $py -c 'import sys; v=[float(x) for x in sys.argv[1:]]; sys.exit(0 if len(v) == 3 and all(5 <= x <= 60 for x in v) else 1)' $forces
check "a foot down when the device was lost does not leave a negative stance" bash -c "! grep -q 'stance -' '$work/pd.log'"
check "the lost device's errors stopped once another was open" \
  bash -c "sleep 1.5; n=\$(grep -c 'lost connection' '$work/pd.log'); sleep 1.5; test \$n -eq \$(grep -c 'lost connection' '$work/pd.log')"
check "no other error" bash -c "! grep -i 'error' '$work/pd.log' | grep -qv 'lost connection'"
kill $pd_pid 2>/dev/null
[ $fails -eq 0 ] || sed 's/^/    pd | /' "$work/pd.log" | tail -25
exit $((fails > 0))
