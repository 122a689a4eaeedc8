#!/usr/bin/env bash
# The floor's data server end to end, real parts only: `niw sim floor` streams
# /niw/floor/frame over UDP on loopback into the real pd running patches/floor-server.pd;
# oscdump (liblo-tools) receives /niw/contact and /niw/contacts/alive; a TUIO decoder
# (tests/e2e/lib/osc.py, written from the OSC 1.0 and TUIO 1.1 specifications) checks the
# /tuio/2Dcur bundles. Contact positions are compared with the simulator's exact pressure
# centroids, ids with its stances; then a 1 kHz stream is held for 10 s and every frame is
# counted.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
# niw-test: alone
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
trap 'kill $(jobs -p) 2>/dev/null; wait 2>/dev/null; rm -rf "$work"' EXIT
listen=19300 agg=19301 tuio=19333

oscdump -L $agg > "$work/dump.txt" 2> "$work/oscdump.err" &
$py "$lib/udp_record.py" $tuio "$work/tuio.hex" &
pd -nogui -nosound -stderr -path "$top/build/pd" -open "$top/patches/floor-server.pd" \
   -send "floor-server-listen $listen" -send "floor-server-aggregator localhost $agg" \
   -send "floor-server-tuio localhost $tuio" > "$work/pd.txt" 2>&1 &
pd_pid=$!

# Waits until pd's console has printed N lines matching PATTERN (at most S seconds).
wait_for() {  # wait_for PATTERN N S
  local k
  for k in $(seq $((${3} * 10))); do
    [ "$(grep -c -- "$1" "$work/pd.txt")" -ge "$2" ] && return 0
    sleep 0.1
  done
  return 1
}
check "floor-server.pd listens on the port it was given" wait_for "listening on port $listen" 1 10
check "it sends contacts to the aggregator port given" wait_for "and the frames as received to localhost:$agg" 1 5
check "and TUIO to the port given" wait_for "2Dcur to localhost:$tuio" 1 5
sleep 0.5

# 1) A walk across the floor at 100 Hz with the default sensor noise, offsets and drift.
"$niw" sim floor --script cross --seconds 8 --rate 100 --udp "localhost:$listen" \
  --centroids "$work/centroids.csv" --truth "$work/truth.csv" 2> "$work/sim1.txt"
check "the data server saw the stream stop" wait_for "stream stopped" 1 5
check "it counted all 800 frames, none lost" grep -q "floor-server: frames 800 lost 0 late 0 badlength 0 nonfinite 0 malformed 0 unknown 0" "$work/pd.txt"
sleep 0.3
cp "$work/dump.txt" "$work/dump1.txt"
cp "$work/tuio.hex" "$work/tuio1.hex"

"$py" - "$work" "$lib" <<'EOF' || fails=$((fails + 1))
import csv, math, sys
work, lib = sys.argv[1], sys.argv[2]
sys.path.insert(0, lib)
import osc

from checks import check, done

# oscdump: one /niw/contacts/alive per frame, after that frame's /niw/contact messages.
frames, current = [], []
for line in open(f"{work}/dump1.txt"):
    f = line.split()
    if len(f) < 2:
        continue
    if f[1] == "/niw/contact":
        assert f[2] == "ifff", line
        current.append((int(f[3]), float(f[4]), float(f[5]), float(f[6])))
    elif f[1] == "/niw/contacts/alive":
        ids = [int(x) for x in f[3:]] if len(f) > 2 and f[2].startswith("i") else []
        frames.append((current, ids))
        current = []
check(f"oscdump got one /niw/contacts/alive per frame ({len(frames)} of 800)", len(frames) == 800)
check("every frame's contacts are exactly its alive ids",
      all(sorted(i for i, *_ in c) == sorted(a) for c, a in frames))
check("no NaN or infinite value reached a client",
      all(math.isfinite(v) for c, _ in frames for k in c for v in k))

# Positions: each foot carrying at least 200 N (its exact pressure centroid from the
# simulator) has a contact within 2 cm, and no two feet share one.
truth = {}
for r in csv.DictReader(open(f"{work}/centroids.csv")):
    n = round(float(r["t"]) * 100)
    truth.setdefault(n, []).append((int(r["foot"]), float(r["x"]), float(r["y"]), float(r["force"])))
errors, worst, misses = [], 0.0, []
for n, (contacts, _) in enumerate(frames):
    used = set()
    for foot, x, y, force in truth.get(n, []):
        if force < 200:
            continue
        d, k = min(((math.hypot(cx - x, cy - y), i) for i, (_, cx, cy, _) in enumerate(contacts)),
                   default=(math.inf, -1))
        if d > 0.02 or k in used:
            misses.append((n, foot, round(d, 4)))
        used.add(k)
        errors.append(d)
check(f"{len(errors)} foot-frames over 200 N: every one has its own contact within 2 cm "
      f"(rms {math.sqrt(sum(e * e for e in errors) / max(1, len(errors))) * 1000:.1f} mm, "
      f"max {max(errors, default=0) * 1000:.1f} mm)", len(errors) >= 300 and not misses)
if misses:
    print("     misses (frame, foot, distance):", misses[:10])

# Ids: one per stance. A stance is a run of frames in which a foot carries >= 50 N.
stances = 0
for foot in (0, 1):
    on = False
    for n in range(800):
        f = sum(force for ft, _, _, force in truth.get(n, []) if ft == foot)
        if f >= 50 and not on:
            stances += 1
        on = f >= 50 if not on else f > 20
ids = sorted({i for c, _ in frames for i, *_ in c})
lifetimes = {}
for n, (c, _) in enumerate(frames):
    for i, *_ in c:
        lifetimes.setdefault(i, []).append(n)
gaps = [i for i, ns in lifetimes.items() if ns[-1] - ns[0] + 1 - len(ns) > 2]
check(f"{len(ids)} ids for {stances} stances", len(ids) == stances)
check("ids count up from 1 and each lives in one stretch (dropouts of at most 2 frames)",
      ids == list(range(1, len(ids) + 1)) and not gaps)

# TUIO: one valid /tuio/2Dcur bundle per frame: source, alive, a set per contact, fseq.
bundles = [bytes.fromhex(l.strip()) for l in open(f"{work}/tuio1.hex") if l.strip()]
check(f"one TUIO bundle per frame ({len(bundles)})", len(bundles) == 800)
ok, fseq, last = True, [], -1
for b in bundles:
    try:
        msgs = osc.parse_packet(b)
    except ValueError as e:
        print("     bad packet:", e); ok = False; break
    if not b.startswith(b"#bundle\0") or any(a != "/tuio/2Dcur" for a, _ in msgs):
        ok = False; break
    kinds = [m[1][0] for m in msgs]
    if kinds[0] != "source" or kinds[1] != "alive" or kinds[-1] != "fseq" or \
       any(k != "set" for k in kinds[2:-1]):
        ok = False; break
    alive = msgs[1][1][1:]
    sets = [m[1] for m in msgs[2:-1]]
    if sorted(s[1] for s in sets) != sorted(alive) or \
       any(not (0 <= s[2] <= 1 and 0 <= s[3] <= 1) for s in sets):
        ok = False; break
    fseq.append(msgs[-1][1][1])
check("every bundle is valid TUIO 1.1 2Dcur (source, alive = set ids, fseq; positions 0..1)", ok)
check("fseq increases by one per bundle", ok and all(b == a + 1 for a, b in zip(fseq, fseq[1:])))
done()
EOF

# 2) 1 kHz for 10 s: every frame arrives and is counted (frame numbers restart at 0).
"$niw" sim floor --script cross --seconds 10 --rate 1000 --udp "localhost:$listen" 2> "$work/sim2.txt"
check "the 1 kHz stream stopped" wait_for "stream stopped" 2 5
check "1 kHz x 10 s: all 10,000 frames counted, none lost or late" \
  grep -q "floor-server: frames 10800 lost 0 late 0 badlength 0 nonfinite 0" "$work/pd.txt"
check "the simulator sent all 10,000 datagrams" grep -q "sent=10000 datagrams=10000 failed=0" "$work/sim2.txt"
sleep 0.3
check "oscdump got one /niw/contacts/alive per frame at 1 kHz" \
  test "$(grep -c '/niw/contacts/alive' "$work/dump.txt")" -eq 10800
check "one TUIO bundle per frame at 1 kHz" test "$(grep -c . "$work/tuio.hex")" -eq 10800
check "pd printed no error" bash -c "! grep -qi error '$work/pd.txt'"
kill $pd_pid 2>/dev/null
if [ $fails -ne 0 ]; then sed 's/^/    pd | /' "$work/pd.txt" | tail -20; fi
exit $((fails > 0))
