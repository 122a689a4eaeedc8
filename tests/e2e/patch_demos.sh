#!/usr/bin/env bash
# Every application patch's [pd demo] plays its bundled recording (patches/data/) into the
# patch as live data would arrive, headless, all at once: floor-server.pd sends contacts,
# aggregator.pd tracks feet, map-navigation.pd pans, pavement-alarm.pd reports steps and
# alarms over OSC, shoes.pd finds heel strikes and toe offs - with no other program.
set -u
. "$(dirname "$0")/lib/common.sh"
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
free_port() { /usr/bin/python3 -c 'import socket; s=socket.socket(socket.AF_INET, socket.SOCK_DGRAM); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'; }
run() {  # run NAME PORT-RECEIVER: the patch with its demo on, its OSC to a fresh port
  local port; port=$(free_port)
  oscdump -L "$port" > "$work/$1.osc" 2>/dev/null &
  timeout 4 pd -nogui -nosound -noprefs -stderr -path "$top/build/pd" -path "$top/patches" \
    -open "$top/patches/$1.pd" -send "$2 localhost $port" -send "$1-demo 1" > "$work/$1.log" 2>&1 &
}
run floor-server floor-server-aggregator
run aggregator aggregator-clients
run map-navigation map-navigation-out
run pavement-alarm pavement-alarm-osc
run shoes shoes-osc
sleep 4.5
n() { grep -c -- "$2" "$work/$1" || true; }
check "floor-server.pd: the recorded walk's contacts go out ($(n floor-server.osc /niw/contact) /niw/contact)" \
  test "$(n floor-server.osc ' /niw/contact ')" -ge 20
check "aggregator.pd: the tracked feet go out ($(n aggregator.osc /niw/foot) /niw/foot)" \
  test "$(n aggregator.osc /niw/foot)" -ge 100
check "map-navigation.pd: the recorded pivot pans the map (non-zero /niw/nav/pan)" \
  grep -q '/niw/nav/pan ff [-0-9.]*[1-9]' "$work/map-navigation.osc"
check "pavement-alarm.pd: steps and alarms over OSC ($(n pavement-alarm.osc /niw/pavement/step) steps)" \
  test "$(n pavement-alarm.osc /niw/pavement/step)" -ge 3 -a "$(n pavement-alarm.osc /niw/pavement/alarm)" -ge 3
check "pavement-alarm.pd: the level grows towards the boundary (alarm 1, then 2)" \
  sh -c "grep -o 'alarm i [0-9]' '$work/pavement-alarm.osc' | uniq | tr -d '\\n' | grep -q 'alarm i 1alarm i 2'"
check "shoes.pd: heel strikes and toe offs from the recorded bytes ($(n shoes.log heel-strike) heel strikes)" \
  test "$(n shoes.log heel-strike)" -ge 3 -a "$(n shoes.log toe-off)" -ge 3
for p in floor-server aggregator map-navigation pavement-alarm shoes; do
  check "$p.pd: no error while the demo plays" sh -c "! grep -i -e error -e \"couldn't\" '$work/$p.log'"
done
if [ $fails -gt 0 ]; then
  for p in floor-server aggregator map-navigation pavement-alarm shoes; do echo "== $p"; tail -n 5 "$work/$p.log"; done
fi
exit $fails
