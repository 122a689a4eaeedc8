#!/usr/bin/env bash
# Bad input to the floor's data server over real UDP: a simulated walk streamed into pd
# running patches/floor-server.pd, with bad packets between its frames - bytes that are no
# OSC, truncated frames, frames of the wrong length, NaN and infinite sensor values,
# unknown addresses. Every kind is counted, the console gets at most about one line a
# second, no NaN or infinity reaches a client, and the walk goes on: every good frame
# is served.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
# niw-test: alone
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
listen=19400 agg=19401 tuio=19433

"$niw" sim floor --script cross --seconds 4 --rate 100 -o "$work/frames.csv" 2> /dev/null
oscdump -L $agg > "$work/dump.txt" 2> /dev/null &
$py "$lib/udp_record.py" $tuio "$work/tuio.hex" &
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/floor-server.pd" \
   -send "floor-server-listen $listen" -send "floor-server-aggregator localhost $agg" \
   -send "floor-server-tuio localhost $tuio" > "$work/pd.txt" 2>&1 &
for k in $(seq 100); do grep -q "listening on port $listen" "$work/pd.txt" && break; sleep 0.1; done
sleep 0.3

# 400 good frames (every 10th with a NaN, every 10th with an infinity), each followed by
# one bad packet: 100 of each kind.
$py - "$work/frames.csv" $listen "$lib" <<'PY'
import csv, math, socket, sys, time
sys.path.insert(0, sys.argv[3])
import osc
s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
dest = ("127.0.0.1", int(sys.argv[2]))
rows = list(csv.reader(open(sys.argv[1])))[1:]
t0 = time.monotonic()
for n, row in enumerate(rows):
    v = [float(x) for x in row[1:]]
    if n % 10 == 3: v[5] = math.nan
    if n % 10 == 7: v[7] = math.inf
    s.sendto(osc.message("/niw/floor/frame", "i" + "f" * 144, n, *v), dest)
    good = osc.message("/niw/floor/frame", "i" + "f" * 144, n, *v)
    bad = [b"hello world!",                                              # no OSC at all
           osc.message("/niw/floor/frame", "i" + "f" * 143, n, *v[:143]),   # 143 values
           osc.message("/niw/foo", "i", 1),                               # unknown address
           good[:300]][n % 4]                                            # truncated
    s.sendto(bad, dest)
    time.sleep(max(0.0, t0 + (n + 1) / 100 - time.monotonic()))
PY

for k in $(seq 50); do grep -q "stream stopped" "$work/pd.txt" && break; sleep 0.1; done
check "the walk was served to its end: 400 frames, none lost" \
  grep -q "floor-server: frames 400 lost 0 late 0 badlength 100 nonfinite 80 malformed 200 unknown 100" "$work/pd.txt"
lines=$(grep -c "niw/floor:" "$work/pd.txt")
check "bad input reported in $lines console lines over 4 s (at most one a second, + the first)" \
  test "$lines" -ge 2 -a "$lines" -le 6
check "the reports name the problems" bash -c "grep -q 'malformed OSC packet\|not a whole number\|400 values\|143 values\|unknown OSC address\|NaN' '$work/pd.txt'"
sleep 0.3
check "oscdump got a /niw/contacts/alive for every frame" test "$(grep -c '/niw/contacts/alive' "$work/dump.txt")" -eq 400
# (the frames themselves go on to the aggregator unchanged, for its own [niw/floor])
check "no NaN or infinity in the contacts the aggregator got" bash -c "! grep '/niw/contact' '$work/dump.txt' | grep -qi 'nan\|inf'"
check "TUIO got a bundle for every frame" test "$(grep -c . "$work/tuio.hex")" -eq 400
# The same frames without the bad packets, through the same core by `niw contacts`.
"$niw" contacts "$work/frames.csv" -o "$work/clean.csv" 2> /dev/null
clean_rows=$(($(wc -l < "$work/clean.csv") - 1))
clean_ids=$(tail -n +2 "$work/clean.csv" | cut -d, -f2 | sort -un | tr '\n' ' ')
served_ids=$(grep '/niw/contact ifff' "$work/dump.txt" | awk '{print $4}' | sort -un | tr '\n' ' ')
check "the same contacts as without the bad packets ($clean_rows rows, ids $clean_ids)" \
  test "$(grep -c '/niw/contact ifff' "$work/dump.txt")" -eq "$clean_rows" -a "$served_ids" = "$clean_ids" -a "$clean_rows" -gt 100
check "no other error on the console" bash -c "! grep -i error '$work/pd.txt' | grep -qv 'niw/floor:'"
if [ $fails -ne 0 ]; then sed 's/^/    pd | /' "$work/pd.txt" | tail -20; fi
exit $((fails > 0))
