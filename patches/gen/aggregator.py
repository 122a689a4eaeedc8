#!/usr/bin/python3
# Writes patches/aggregator.pd: the aggregator of seed section 1, here its feet tracker
# (seed section 3): force frames in over OSC -> [niw/floor] -> [niw/feet] -> /niw/foot
# out, with the feet and the particle cloud drawn on a pressure map. Edit this file, run
# it, commit both.
#   /usr/bin/python3 patches/gen/aggregator.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import Canvas, ports_settings, pressure_map_cells, pressure_map_driver, stream_status  # noqa: E402

DOTS = 16                  # particles drawn per foot
SERVERS = 2                # data servers of a distributed floor: [niw/merge SERVERS]
MX, MY, C = 620, 360, 24   # the map's place on the main canvas, cell size
SPAN = 12 * C              # the map's width in pixels: 1.8288 m


def px(v, y=False):
    """expr text: metres -> a pixel on the map (y up), for the value $f<v>."""
    return (f"{MY + SPAN} - $f{v} / 1.8288 * {SPAN}" if y else f"{MX} + $f{v} / 1.8288 * {SPAN}")


settings = ports_settings(
    "aggregator", 9001, "/niw/floor/frame (and what floor-server.pd forwards)",
    [(2, 9002, "aggregator-clients", "\\$0-clients", "/niw/foot")])
status = stream_status("aggregator", "[niw/floor] and [niw/feet]", "\\$0-feet-status", ["tracking"])

# ---------------------------------------------------------------- map driver (subpatch)
driver = Canvas("#N canvas 80 80 1100 700 map-driver 0;")
s = driver
s.text(10, 10, "20 times a second the latest filtered frame colours the 144 cells and the "
       "feet markers move (green left \\, red right \\; large while in contact) \\; 10 times a "
       f"second {DOTS} particles per foot (cloud {DOTS} to [niw/feet]) move the small dots. "
       "Drawing costs nothing when pd runs without its GUI.", 110)
tick = pressure_map_driver(s, "\\$0-frame")
# the feet: the latest estimate of each, drawn on the tick
FX = 420
rfe = s.obj(FX, 80, "r \\$0-feet")
rfe_route = s.obj(FX, 110, "route left right")
tick_feet = s.obj(FX + 200, 80, "t b b")
s.wire(tick, 0, tick_feet)
s.wire(rfe, 0, rfe_route)
for side, k in (("left", 0), ("right", 1)):
    x = FX + 170 * k
    store = s.obj(x, 140, "list store")
    un = s.obj(x, 170, "unpack f f f f")
    ex = s.obj(x, 200, f"expr {px(1)} - 3 - 4 * $f4 \\; {px(2, True)} - 3 - 4 * $f4 \\; 6 + 8 * $f4")
    pk = s.obj(x, 260, "pack f f f")
    mv = s.msg(x, 290, "vis_size \\$3 \\$3 \\, pos \\$1 \\$2")
    out = s.obj(x, 330, f"s \\$0-foot-{side}")
    s.wire(rfe_route, k, store, 1)
    s.wire(tick_feet, k, store)
    s.wire(store, 0, un)
    for j in range(4):
        s.wire(un, j, ex, j)
    s.wire(ex, 2, pk, 2)
    s.wire(ex, 1, pk, 1)
    s.wire(ex, 0, pk, 0)
    s.chain(pk, mv, out)
# the cloud: every second tick ask [niw/feet] for DOTS particles per foot; each pair of
# the answer moves one dot $0-dot-SIDE-K
CX = 20
half = s.obj(CX, 480, "f")
alt = s.obj(CX + 40, 480, "== 0")
sel = s.obj(CX, 510, "sel 1")
ask = s.msg(CX, 540, f"cloud {DOTS}")
sfe = s.obj(CX, 570, "s \\$0-feet-in")
s.wire(tick, 0, half)
s.wire(half, 0, alt)
s.wire(alt, 0, half, 1)
s.wire(half, 0, sel)
s.chain(sel, ask, sfe)
rcl = s.obj(CX + 200, 480, "r \\$0-cloud")
route_side = s.obj(CX + 200, 510, "route left right")
s.wire(rcl, 0, route_side)
for side, k in (("left", 0), ("right", 1)):
    x = CX + 200 + 300 * k
    t = s.obj(x, 540, "t a b")
    zero = s.msg(x + 60, 570, "0")
    drip = s.obj(x, 600, "list split 2")
    cnt = s.obj(x + 120, 630, "f")
    inc = s.obj(x + 160, 630, "+ 1")
    pair = s.obj(x, 630, "t l b")
    ex = s.obj(x, 660, f"expr min(max({px(1)} \\, {MX - 40}) \\, {MX + SPAN + 40}) - 2 \\; "
                       f"min(max({px(2, True)} \\, {MY - 40}) \\, {MY + SPAN + 40}) - 2")
    pk = s.obj(x, 690, "pack f f")
    mv = s.msg(x, 720, "pos \\$1 \\$2")
    name = s.obj(x + 120, 660, f"makefilename \\$0-dot-{side}-%d")
    snd = s.obj(x, 750, "send")
    s.wire(route_side, k, t)
    s.wire(t, 1, zero)
    s.wire(zero, 0, cnt, 1)
    s.wire(t, 0, drip)
    s.wire(drip, 1, drip)  # the rest comes back until nothing is left
    s.wire(drip, 0, pair)
    s.wire(pair, 1, cnt)
    s.wire(cnt, 0, inc)
    s.wire(inc, 0, cnt, 1)
    s.wire(cnt, 0, name)
    s.wire(name, 0, snd, 1)
    s.wire(pair, 0, ex)
    s.wire(ex, 1, pk, 1)
    s.wire(ex, 0, pk, 0)
    s.chain(pk, mv, snd)

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 760 12;")
m.text(10, 10, "aggregator.pd - the aggregator's feet tracker (seed sections 1 and 3): force "
       "frames as /niw/floor/frame over OSC (from the sensors or the simulator \\, or forwarded by "
       "floor-server.pd) -> [niw/floor] (filters) -> [niw/feet] (the SIR particle filter) -> "
       "/niw/foot left|right x y theta contact to the clients \\, every frame", 130)
m.text(10, 75, "Headless: pd -nogui -nosound -open aggregator.pd [-send \"aggregator-listen "
       "9101\"] ... \\, or as an abstraction: [aggregator LISTEN CLIENT-PORT] (0 = default). "
       "Control by message:", 130)
y = 120
for name, what in [
        ("aggregator-listen PORT", "UDP port for /niw/floor/frame (default 9001)"),
        ("aggregator-clients HOST PORT", "where /niw/foot goes (default localhost 9002)"),
        ("aggregator-rate HZ", "the frame rate for the filters and the tracker (default 100)"),
        ("aggregator-tracker MESSAGE", "a setting for [niw/feet]: particles 2000 \\, improved 0 \\, seed 7 ..."),
        ("aggregator-filter MESSAGE", "a setting for [niw/floor]: median 5 \\, lowpass 20 \\, tare ..."),
        ("aggregator-merge MESSAGE", "a setting for [niw/merge]: distance 0.25 \\, reach 0.35 \\, stale 0.1 \\, status ..."),
        ("aggregator-status bang", "one status line on the console now"),
]:
    m.text(20, y, name)
    m.text(320, y, "- " + what, 80)
    y += 22
m.text(10, y + 4, "Other /niw/... packets on the same port (/niw/contact \\, /niw/contacts/alive "
       "from floor-server.pd \\, /niw/mocap/marker) go to [oscparse] and out on the receiver "
       "aggregator-osc for other parts of the aggregator \\; the frames go to [niw/floor] \\, "
       "which counts malformed packets and reports them at most once a second. When "
       "/niw/mocap/marker arrives (heel and toe markers: ids 1 2 left \\, 3 4 right) [niw/fuse] "
       "fuses them with the tracked feet: /niw/foot/fused left|right x y z yaw force. A distributed "
       f"floor: data servers 1..{SERVERS} (floor-server-source S \\, each serving part of the tiles) "
       "send /niw/server/frame \\, contact and alive tagged with S \\; [niw/merge] makes one set of "
       "contacts of them \\, sent on as /niw/contact and /niw/contacts/alive to the clients (and to "
       "[niw/fuse]).", 130)

X, Y = 10, 420
m.text(X, Y - 25, "the chain")
rl = m.obj(X, Y, "r \\$0-listen")
nr = m.obj(X, Y + 30, "netreceive -u -b")
tp = m.obj(X, Y + 60, "t a a")
# which address: the 6th byte of "/niw/c..." or "/niw/m..." sends a packet to [oscparse],
# anything else (frames, and malformed bytes) to [niw/floor]
sp6 = m.obj(X + 200, Y + 90, "list split 6")
sp5 = m.obj(X + 200, Y + 120, "list split 5")
is_other = m.obj(X + 200, Y + 150, "expr $f1 == 99 || $f1 == 109 || $f1 == 115")
not_other = m.obj(X + 330, Y + 180, "== 0")
short = m.msg(X + 330, Y + 120, "0")
gate_floor = m.obj(X, Y + 210, "spigot 1")
gate_other = m.obj(X + 420, Y + 210, "spigot 0")
op0 = m.obj(X, Y + 240, "list prepend osc")
op = m.obj(X, Y + 265, "list trim")
rfs = m.obj(X + 100, Y + 300, "r aggregator-filter")
rrt = m.obj(X + 260, Y + 300, "r \\$0-rate")
rsq = m.obj(X + 360, Y + 300, "r \\$0-status-request")
fl = m.obj(X, Y + 330, "niw/floor")
sfn = m.obj(X + 160, Y + 360, "s \\$0-frame-number")
sfr = m.obj(X + 320, Y + 360, "s \\$0-frame")
sfs = m.obj(X + 320, Y + 385, "s \\$0-floor-status")
rtr = m.obj(X + 150, Y + 375, "r aggregator-tracker")
rfi = m.obj(X + 150, Y + 400, "r \\$0-feet-in")
ft = m.obj(X, Y + 430, "niw/feet 1000 1")
m.text(X + 140, Y + 430, "1000 particles \\, the improved filter", 30)
sfe = m.obj(X, Y + 465, "s \\$0-feet")
ro = m.obj(X, Y + 490, "route left right")
pl = m.obj(X, Y + 520, "list prepend left")
prr = m.obj(X + 150, Y + 520, "list prepend right")
of = m.obj(X, Y + 555, "oscformat -f sfffi niw foot")
rcl = m.obj(X + 200, Y + 590, "r \\$0-clients")
ns = m.obj(X, Y + 620, "netsend -u -b")
info = m.obj(X + 300, Y + 465, "route cloud")
scl = m.obj(X + 300, Y + 495, "s \\$0-cloud")
sfst = m.obj(X + 400, Y + 525, "s \\$0-feet-status")
osp = m.obj(X + 420, Y + 240, "oscparse")
m.wire(tp, 1, sp6)
m.wire(sp6, 0, sp5)
m.wire(sp6, 2, short)  # shorter than 6 bytes: [niw/floor] counts it
m.wire(sp5, 1, is_other)
m.wire(is_other, 0, not_other)
m.wire(is_other, 0, gate_other, 1)
m.wire(not_other, 0, gate_floor, 1)
m.wire(short, 0, is_other)
m.wire(tp, 0, gate_floor)
m.wire(tp, 0, gate_other)
m.chain(rl, nr, tp)
m.chain(gate_floor, op0, op, fl)
m.wire(gate_other, 0, osp)
ost = m.obj(X + 420, Y + 265, "list trim")
oso = m.obj(X + 560, Y + 295, "s aggregator-osc")
m.chain(osp, ost, oso)
# the fusion: /niw/mocap/marker, the floor's contacts and the tracker's feet -> [niw/fuse]
FX, FY = X + 620, Y + 330
orn = m.obj(FX, FY, "route niw")
ork = m.obj(FX, FY + 25, "route mocap contact contacts server")
orm = m.obj(FX, FY + 55, "route marker")
opm = m.obj(FX, FY + 85, "list prepend marker")
opc = m.obj(FX + 160, FY + 55, "list prepend contact")
ora = m.obj(FX + 330, FY + 55, "route alive")
opa = m.obj(FX + 330, FY + 85, "list prepend alive")
otr = m.obj(FX, FY + 115, "list trim")
fu = m.obj(FX, FY + 150, "niw/fuse")
m.text(FX + 90, FY + 150, "from the first marker on: each foot fused", 24)
fro = m.obj(FX, FY + 185, "route left right")
fpl = m.obj(FX, FY + 215, "list prepend left")
fpr = m.obj(FX + 150, FY + 215, "list prepend right")
fof = m.obj(FX, FY + 245, "oscformat -f sfffff niw foot fused")
m.wire(ost, 0, orn)
m.chain(orn, ork, orm, opm, otr, fu, fro, fpl, fof)
m.wire(ork, 1, opc)
m.wire(opc, 0, otr)
m.wire(ork, 2, ora)
m.wire(ora, 0, opa)
m.wire(opa, 0, otr)
m.wire(fro, 1, fpr)
# a distributed floor: the data servers' tagged contacts -> [niw/merge] -> /niw/contact and
# /niw/contacts/alive to the clients, and into the fusion
MX2, MY2 = FX + 330, FY + 115
mrg = m.obj(MX2, MY2, f"niw/merge {SERVERS}")
rmg = m.obj(MX2 + 150, MY2 - 30, "r aggregator-merge")
m.text(MX2 + 130, MY2, "the servers' contacts: one set of ids", 20)
mro = m.obj(MX2, MY2 + 35, "route contact alive")
mof1 = m.obj(MX2, MY2 + 65, "oscformat -f ifff niw contact")
mof2 = m.obj(MX2 + 120, MY2 + 95, f"oscformat -f {'i' * 64} niw contacts alive, f 24")
mpr = m.obj(MX2 + 150, MY2 + 35, "print aggregator-merge")
m.wire(ork, 3, mrg)
m.wire(rmg, 0, mrg)
m.wire(mrg, 0, mro)
m.wire(mrg, 0, otr)
m.wire(mrg, 1, mpr)
m.wire(mro, 0, mof1)
m.wire(mro, 1, mof2)
m.wire(fpr, 0, fof)
for r in (rfs, rrt, rsq):
    m.wire(r, 0, fl)
m.wire(rrt, 0, ft)
m.wire(rsq, 0, ft)
m.wire(rtr, 0, ft)
m.wire(rfi, 0, ft)
# a pause of more than 1 s in the stream: whoever walks on next is tracked afresh
lbg = m.obj(X + 480, Y + 395, "loadbang")
gap = m.msg(X + 480, Y + 420, "gap 1")
m.chain(lbg, gap, ft)
m.wire(fl, 0, ft)
m.wire(fl, 0, sfr)
m.wire(fl, 1, sfn)
m.wire(fl, 3, sfs)
m.wire(ft, 0, sfe)
m.wire(ft, 0, ro)
m.wire(ro, 0, pl)
m.wire(ro, 1, prr)
m.wire(pl, 0, of)
m.wire(prr, 0, of)
m.wire(of, 0, ns)
m.wire(fof, 0, ns)
m.wire(mof1, 0, ns)
m.wire(mof2, 0, ns)
m.wire(ft, 0, fu)  # the tracker's feet into the fusion
m.wire(rcl, 0, ns)
m.wire(ft, 1, info)
m.wire(info, 0, scl)
m.wire(info, 1, sfst)
m.sub(X + 520, Y + 560, "settings", settings)
m.sub(X + 520, Y + 590, "status", status)
m.sub(X + 520, Y + 620, "map-driver", driver)

# the pressure map with the feet and the particle cloud
m.text(MX, MY - 50, "the pressure map (white 0 to red 250 N and more) \\, the feet (green left \\, "
       f"red right \\, large in contact) \\, and {DOTS} particles of each foot", 42)
pressure_map_cells(m, MX, MY, C)
for side, colour in (("left", "#00a000"), ("right", "#e00000")):
    for k in range(DOTS):
        m.obj(MX + SPAN + 30, MY + 5 * k, f"cnv 1 4 4 empty \\$0-dot-{side}-{k} empty 0 0 0 8 {colour} {colour} 0")
for side, colour in (("left", "#00a000"), ("right", "#e00000")):
    m.obj(MX + SPAN + 50, MY + (0 if side == "left" else 30),
          f"cnv 1 6 6 empty \\$0-foot-{side} {side[0].upper()} 16 6 0 12 {colour} {colour} 0")
m.text(MX, MY + SPAN + 5, "(0 \\, 0) at the bottom left \\, x to the right \\; a tile is 0.3048 m", 42)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "aggregator.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render()))
