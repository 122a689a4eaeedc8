#!/usr/bin/env bash
# The pavement alarm end to end over JACK, real parts only: a JACK server (jackd -d dummy,
# 8 kHz, the footprints' rate), pd -jack running patches/pavement-alarm.pd with
# [niw/trloc~ 8], and a simulated 8-channel walk towards the boundary played into pd's
# inputs by a real JACK client (jack-play, Debian's jack-tools). The steps and alarm
# levels that come out over OSC (oscdump) are the ones `niw locate` finds in the same file,
# in the same order. Then a bad library (a missing WAV) is refused with one line naming the
# file, and the old library keeps working.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
export JACK_DEFAULT_SERVER=niwtest$$
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; [ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT
osc=19470 remote=19479

"$niw" sim pavement --library "$work/lib" --seed 1 2>/dev/null
"$niw" sim pavement --script towards --steps 12 --seed 2 -o "$work/walk.wav" --truth "$work/steps.csv" 2>/dev/null
check "the simulator wrote a library and a walk" test -s "$work/lib/footprints.csv" -a -s "$work/walk.wav"
"$niw" locate --footprints "$work/lib" "$work/walk.wav" -o "$work/offline.csv" 2>/dev/null
check "niw locate found steps in the walk" test "$(($(wc -l <"$work/offline.csv") - 1))" -ge 10

jackd --no-realtime -d dummy -r 8000 -p 256 > "$work/jackd.txt" 2>&1 &
for _ in $(seq 50); do jack_lsp >/dev/null 2>&1 && break; sleep 0.1; done
check "jackd (dummy driver, 8 kHz) is up" jack_lsp
oscdump -L $osc > "$work/osc.txt" 2> "$work/oscdump.err" &
pd -nogui -jack -r 8000 -inchannels 8 -outchannels 2 -nojackconnect -noprefs -stderr -path "$top/build/pd" \
   -open "$top/patches/pavement-alarm.pd" -open "$lib/remote.pd" -send "test-remote listen $remote" \
   -send "pavement-alarm-footprints $work/lib" \
   -send "pavement-alarm-osc localhost $osc" -send "pd dsp 1" > "$work/pd.txt" 2>&1 &
check "pavement-alarm.pd loaded the library" wait_for_lines "$work/pd.txt" "footprints .*35 corners" 1 20
for _ in $(seq 50); do jack_lsp 2>/dev/null | grep -q "pure_data:input_8" && break; sleep 0.1; done
check "pd's eight JACK inputs exist" sh -c "jack_lsp | grep -q 'pure_data:input_8'"
JACK_PLAY_CONNECT_TO='pure_data:input_%d' jack-play "$work/walk.wav" > "$work/play.txt" 2>&1
check "jack-play played the walk into pd" test $? -eq 0
sleep 1
"$py" - "$work" <<'EOF' || fails=$((fails + 1))
import csv, sys
work = sys.argv[1]
off = list(csv.DictReader(open(f"{work}/offline.csv")))
steps, alarms = [], []
for l in open(f"{work}/osc.txt"):
    f = l.split()
    if len(f) > 3 and f[1] == "/niw/pavement/step":
        steps.append((int(f[5]), int(f[6]), int(f[7])))
    elif len(f) > 3 and f[1] == "/niw/pavement/alarm":
        alarms.append(int(f[3]))
want = [(int(r["row"]), int(r["col"]), int(r["line"])) for r in off]
levels = [int(r["level"]) for r in off]
ok = steps == want and alarms == levels
print(("ok   " if ok else "FAIL ") + f"pd over JACK: the same {len(want)} steps and levels as niw locate "
      f"(got {len(steps)} steps, levels {alarms}; niw locate {levels})")
near = [lv for (r, c, ln), lv in zip(want, levels) if ln <= 2]
print(("ok   " if near and all(lv == 3 for lv in near) else "FAIL ") + "steps on lines 1-2 raise level 3")
sys.exit(0 if ok and near and all(lv == 3 for lv in near) else 1)
EOF
check "the console has one line per step" test "$(grep -c 'pavement-alarm: step at' "$work/pd.txt")" -eq "$(($(wc -l <"$work/offline.csv") - 1))"

# A bad library: one line naming the missing file; the old one stays.
cp -r "$work/lib" "$work/bad"
rm "$work/bad/corner_3_2.wav"
send() { $py -c 'import socket, sys; socket.socket(socket.AF_INET, socket.SOCK_DGRAM).sendto(sys.argv[1].encode() + b";\n", ("127.0.0.1", int(sys.argv[2])))' "$1" $remote; }
send "pavement-alarm-footprints $work/bad"
check "the bad library: one line naming the missing file" wait_for_lines "$work/pd.txt" "corner_3_2.wav.*keeping the previous library" 1 10
send "pavement-alarm-status bang"
check "the old library is still loaded" wait_for_lines "$work/pd.txt" "pavement-alarm: loaded 1" 1 5
check "pd printed no other error" test "$(grep -ci error "$work/pd.txt")" -eq 1
if [ $fails -ne 0 ]; then sed 's/^/    pd | /' "$work/pd.txt" | tail -20; fi
echo "pavement_jack: $fails failed"
[ "$fails" -eq 0 ]
