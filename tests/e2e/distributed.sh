#!/usr/bin/env bash
# The distributed floor of seed section 1, real parts only: two data servers (the real pd
# running patches/floor-server.pd), each serving half of the tiles (floor-server-tiles 0 17:
# rows 0-2; 18 35: rows 3-5), each sending its contacts tagged with its number
# (floor-server-source 1 and 2) to the aggregator (pd running patches/aggregator.pd), whose
# [niw/merge 2] makes one set of contacts of them, /niw/contact and /niw/contacts/alive to
# its clients (oscdump). `niw sim floor` sends every frame to both servers and to a third
# floor-server.pd serving the whole floor, the reference. Each process runs in its own
# network namespace (ip netns, veth pairs on a bridge in a namespace of their own: nothing
# is changed in the root namespace), over real UDP; without root or iproute2 the same runs
# on loopback, with different ports, and the log says so.
#   Checked: the merged stream has one frame per frame sent, the same contacts as the whole
# floor's server (positions within 1 mm, forces within 0.5 N), one merged id per reference
# id and back (ids persist when a foot walks from one half onto the other), and every foot
# standing on both halves (tiles loaded on each side) is ONE contact.
# niw-test: exclusive (fixed ports, the JACK server or a real-time stream: run beside no other such test)
# niw-test: alone
set -u
. "$(dirname "$0")/lib/common.sh"
py=/usr/bin/python3
tag=niwd$$
nss=()
cleanup() {
  kill $(jobs -p) 2>/dev/null
  wait 2>/dev/null
  for ns in "${nss[@]}"; do ip netns del "$ns" 2>/dev/null; done
  [ -n "${KEEP:-}" ] || rm -rf "$work"
}
trap cleanup EXIT

s1_port=19600 s2_port=19610 ref_port=19620 agg_port=19601 clients=19602 ref_out=19621
pdopts=(-nogui -nosound -stderr -path "$top/build/pd")

# --- where each process runs: its own network namespace, or loopback
mode=loopback why=""
if [ "$(id -u)" -ne 0 ]; then why="not root"
elif ! command -v ip >/dev/null; then why="no ip (iproute2)"
elif [ -n "${NIW_DIST_LOOPBACK:-}" ]; then why="NIW_DIST_LOOPBACK is set"
elif ! ip netns add "${tag}-probe" 2>/dev/null; then why="ip netns add is refused here"
else
  ip netns del "${tag}-probe"
  mode=netns
fi

if [ $mode = netns ]; then
  # a bridge in a switch namespace, and one namespace per process with a veth pair to it
  sw=${tag}-sw
  ip netns add "$sw" && nss+=("$sw")
  ip -n "$sw" link add br0 type bridge
  ip -n "$sw" link set br0 up
  k=0
  for role in src s1 s2 agg; do
    ns=${tag}-$role k=$((k + 1))
    ip netns add "$ns" && nss+=("$ns")
    ip -n "$sw" link add "v$k" type veth peer name eth0 netns "$ns"
    ip -n "$sw" link set "v$k" master br0 up
    ip -n "$ns" link set lo up
    ip -n "$ns" addr add "10.231.0.$k/24" dev eth0
    ip -n "$ns" link set eth0 up
  done
  src_ip=10.231.0.1 s1_ip=10.231.0.2 s2_ip=10.231.0.3 agg_ip=10.231.0.4
  in_src=(ip netns exec "${tag}-src") in_s1=(ip netns exec "${tag}-s1")
  in_s2=(ip netns exec "${tag}-s2") in_agg=(ip netns exec "${tag}-agg")
  echo "network namespaces: sensors and the reference server ${tag}-src ($src_ip), data server 1" \
       "${tag}-s1 ($s1_ip), data server 2 ${tag}-s2 ($s2_ip), aggregator ${tag}-agg ($agg_ip), on a" \
       "bridge in ${tag}-sw"
else
  src_ip=127.0.0.1 s1_ip=127.0.0.1 s2_ip=127.0.0.1 agg_ip=127.0.0.1
  in_src=() in_s1=() in_s2=() in_agg=()
  echo "loopback ($why): every process on 127.0.0.1, each on its own ports (no network namespaces)"
fi

"${in_agg[@]}" oscdump -L $clients > "$work/merged.txt" 2> "$work/oscdump.err" &
"${in_src[@]}" oscdump -L $ref_out > "$work/reference.txt" 2> "$work/oscdump-ref.err" &
"${in_agg[@]}" pd "${pdopts[@]}" -open "$top/patches/aggregator.pd" \
  -send "aggregator-listen $agg_port" -send "aggregator-clients localhost $clients" > "$work/agg.txt" 2>&1 &
"${in_s1[@]}" pd "${pdopts[@]}" -open "$top/patches/floor-server.pd" \
  -send "floor-server-listen $s1_port" -send "floor-server-aggregator $agg_ip $agg_port" \
  -send "floor-server-tuio localhost 19633" -send "floor-server-tiles 0 17" -send "floor-server-source 1" \
  > "$work/s1.txt" 2>&1 &
"${in_s2[@]}" pd "${pdopts[@]}" -open "$top/patches/floor-server.pd" \
  -send "floor-server-listen $s2_port" -send "floor-server-aggregator $agg_ip $agg_port" \
  -send "floor-server-tuio localhost 19634" -send "floor-server-tiles 18 35" -send "floor-server-source 2" \
  -send "floor-server-idbase 1000000" -send "floor-server-forward 0" > "$work/s2.txt" 2>&1 &
"${in_src[@]}" pd "${pdopts[@]}" -open "$top/patches/floor-server.pd" \
  -send "floor-server-listen $ref_port" -send "floor-server-aggregator localhost $ref_out" \
  -send "floor-server-tuio localhost 19635" -send "floor-server-forward 0" > "$work/ref.txt" 2>&1 &

check "the aggregator listens" wait_for_lines "$work/agg.txt" "listening on port $agg_port" 1 10
check "data server 1 serves tiles 0 to 17 as server 1, to the aggregator at $agg_ip" \
  bash -c "wait_for() { for k in \$(seq 100); do grep -q \"\$1\" '$work/s1.txt' && return 0; sleep 0.1; done; return 1; }
           wait_for 'serving tiles 0 to 17' && wait_for 'data server 1 of a distributed floor' &&
           wait_for 'to $agg_ip:$agg_port'"
check "data server 2 serves tiles 18 to 35 as server 2, ids from 1000000" \
  bash -c "wait_for() { for k in \$(seq 100); do grep -q \"\$1\" '$work/s2.txt' && return 0; sleep 0.1; done; return 1; }
           wait_for 'serving tiles 18 to 35' && wait_for 'data server 2 of a distributed floor' &&
           wait_for 'ids from 1000000' && wait_for 'frames to the aggregator: off'"
check "the reference server serves the whole floor" wait_for_lines "$work/ref.txt" "listening on port $ref_port" 1 10
sleep 0.5

# Two walks, each frame to the three servers: along the boundary between the halves (the
# right foot 6 cm north of it: on tiles of both halves at every step), and corner to corner
# (across it).
walk() {  # walk N SCRIPT ARGS...
  local n=$1; shift
  "${in_src[@]}" "$niw" sim floor --script "$@" --seconds 8 --rate 100 --udp "$s1_ip:$s1_port" \
    --udp "$s2_ip:$s2_port" --udp "127.0.0.1:$ref_port" -o "$work/frames$n.csv" 2> "$work/sim$n.txt"
  check "walk $n ($1): every datagram sent to all three servers" grep -q "frames=800 sent=800 datagrams=800 failed=0" "$work/sim$n.txt"
  check "walk $n: the stream stopped at the aggregator" wait_for_lines "$work/agg.txt" "stream stopped" "$n" 5
  sleep 0.5
}
walk 1 cross --lane 0.96 --seed 1
walk 2 diagonal --seed 2
if [ $mode = netns ]; then
  # what came in over each namespace's veth (eth0): the frames, and the servers' contacts
  rx() { ip -n "${tag}-$1" -s -j link show eth0 | "$py" -c 'import json, sys; print(json.load(sys.stdin)[0]["stats64"]["rx"]["packets"])'; }
  echo "packets received over the veth pairs: data server 1 $(rx s1), data server 2 $(rx s2), aggregator $(rx agg)"
  check "each data server got the 1600 frames over its veth" test "$(rx s1)" -ge 1600 -a "$(rx s2)" -ge 1600
  check "the aggregator got the frames server 1 forwards and both servers' frame and alive over its veth" \
    test "$(rx agg)" -ge $((1600 + 2 * 2 * 1600))
fi

"$py" - "$work" <<'EOF' || fails=$((fails + 1))
import csv, math, sys
work = sys.argv[1]
from checks import check, done

def frames(path):
    """The /niw/contact ... /niw/contacts/alive stream as a list of frames {id: (x, y, f)}."""
    out, cur = [], {}
    for line in open(path):
        p = line.replace('"', "").split()
        if len(p) < 2:
            continue
        if p[1] == "/niw/contact":
            cur[int(p[3])] = (float(p[4]), float(p[5]), float(p[6]))
        elif p[1] == "/niw/contacts/alive":
            ids = [int(v) for v in p[3:]]
            out.append({i: cur[i] for i in ids if i in cur})
            cur = {}
    return out

merged, ref = frames(f"{work}/merged.txt"), frames(f"{work}/reference.txt")
check(f"one merged frame per frame sent ({len(merged)} merged, {len(ref)} from the whole floor's server, 1600 sent)",
      len(merged) == len(ref) == 1600)
# each tile's force and pressure centroid from the sensors (as sent), for the straddling test
P = 0.3048
tiles = []
for n in (1, 2):
    for row in list(csv.reader(open(f"{work}/frames{n}.csv")))[1:]:
        s = [float(v) for v in row[1:]]
        t = {}
        for r in range(6):
            for c in range(6):
                fs = [(s[12 * (2 * r + a) + 2 * c + b], (c + b) * P, (r + a) * P) for a in (0, 1) for b in (0, 1)]
                f = sum(v for v, _, _ in fs)
                if f > 20:  # loaded ([niw/contacts]' threshold)
                    t[(r, c)] = (sum(v * x for v, x, _ in fs) / f, sum(v * y for v, _, y in fs) / f)
        tiles.append(t)
worst_xy = worst_f = 0.0
pairs = {}           # reference id -> merged ids it matched
back = {}            # merged id -> reference ids
count_mismatch = 0
straddling = straddling_one = 0
life, only = {}, {}  # reference id -> the halves its tiles were on (over its life; alone)
for k, (m, r) in enumerate(zip(merged, ref)):
    count_mismatch += len(m) != len(r)
    for rid, (x, y, f) in r.items():
        best, bid = 1e9, None
        for mid, (mx, my, mf) in m.items():
            d = math.hypot(mx - x, my - y)
            if d < best:
                best, bid = d, mid
        if f >= 200:
            worst_xy = max(worst_xy, best)
            if bid is not None:
                worst_f = max(worst_f, abs(m[bid][2] - f))
        if bid is not None and best < 0.01:
            pairs.setdefault(rid, set()).add(bid)
            back.setdefault(bid, set()).add(rid)
    # a foot on both halves: of the loaded tiles, each given to the nearest contact of the
    # whole floor, a contact's tiles in rows 0-2 and in rows 3-5; the merge must give it as
    # one contact at its position (not two, one per half)
    if k < len(tiles) and r:
        own = {}
        for (rr, c), (tx, ty) in tiles[k].items():
            rid = min(r, key=lambda i: math.hypot(r[i][0] - tx, r[i][1] - ty))
            own.setdefault(rid, set()).add(rr <= 2)
        for rid, halves in own.items():
            life.setdefault(rid, set()).update(halves)
            if len(halves) == 1:
                only.setdefault(rid, set()).update(halves)
            if len(halves) == 2 and r[rid][2] >= 100:
                straddling += 1
                x, y, _ = r[rid]
                straddling_one += len(m) == len(r) and any(math.hypot(mx - x, my - y) < 0.001 for mx, my, _ in m.values())
check(f"as many contacts as the whole floor's server in every frame ({count_mismatch} frames differ)", count_mismatch == 0)
check(f"at its positions: feet of 200 N or more within 1 mm (worst {worst_xy * 1000:.3f} mm), forces within 0.5 N "
      f"(worst {worst_f:.3f} N)", worst_xy < 0.001 and worst_f < 0.5)
check(f"a foot on both halves is ONE contact ({straddling_one} of {straddling} foot-frames with loaded tiles on both)",
      straddling > 100 and straddling_one == straddling)
ref_ids = {i for r in ref for i in r}
merged_ids = {i for m in merged for i in m}
one_one = all(len(v) == 1 for v in pairs.values()) and all(len(v) == 1 for v in back.values())
check(f"one set of ids: {len(merged_ids)} merged ids, {len(ref_ids)} from the whole floor, one to one ({one_one})",
      len(merged_ids) == len(ref_ids) and one_one and len(pairs) == len(ref_ids))
check(f"the merged ids are below 2^24 and count from 1 as the whole floor's (the same ids: "
      f"{all(pairs[i] == {i} for i in pairs)})", max(merged_ids) < 2 ** 24 and min(merged_ids) == 1)
# feet that stood on both halves during their stance (landing on one, rolling onto the
# other, or across it all along), and those that went from one server's tiles only to the
# other's only: each is one merged id all along
both = {rid for rid, h in life.items() if h == {True, False}}
handed = {rid for rid, h in only.items() if h == {True, False}}
check(f"ids persist across the boundary: {len(both)} feet stood on both halves, {len(handed)} went from one "
      f"half's tiles only to the other's only; each one merged id all along", len(both) >= 4 and one_one)
done()
EOF

for f in s1 s2 ref agg; do
  check "$f: no error on the console" bash -c "! grep -qi 'error' '$work/$f.txt'"
done
if [ $fails -ne 0 ]; then
  for f in s1 s2 agg; do sed "s/^/    $f | /" "$work/$f.txt" | tail -8; done
fi
exit $((fails > 0))
