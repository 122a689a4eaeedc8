#!/usr/bin/python3
# Writes patches/aggregator.pd: the aggregator of seed section 1, here its feet tracker
# (seed section 3): force frames in over OSC -> [niw/floor] -> [niw/feet] -> /niw/foot
# out, with the feet and the tracker's labellings (or an SIR filter's particles) drawn on a pressure map. Edit this file, run
# it, commit both.
#   /usr/bin/python3 patches/gen/aggregator.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import (Canvas, demo_toggle, frame_demo, message_table, ports_settings,  # noqa: E402
                     pressure_map_cells, pressure_map_driver, stream_status, text_block, text_height)

DOTS = 16                  # particles drawn per foot
SERVERS = 2                # data servers of a distributed floor: [niw/merge SERVERS]
MX, MY, C = 660, 190, 24   # the map's place on the main canvas, cell size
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
       "Drawing costs nothing when pd runs without its GUI.", 140)
tick = pressure_map_driver(s, "\\$0-frame")
# the feet: the latest estimate of each, drawn on the tick
FX = 420
# the tick's wire reaches [t b b] below [r $0-frame], the estimates come from the right
rfe = s.obj(FX + 120, 80, "r \\$0-feet")
rfe_route = s.obj(FX + 120, 110, "route left right")
tick_feet = s.obj(FX, 110, "t b b")
s.wire(tick, 0, tick_feet)
s.wire(rfe, 0, rfe_route)
for side, k in (("left", 0), ("right", 1)):
    x = FX + 340 * k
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
CX, CY = 20, 462
# (the halving near the tick, between the frame's and the feet's columns)
half = s.obj(340, 140, "f")
alt = s.obj(380, 140, "== 0")
sel = s.obj(340, 170, "sel 1")
ask = s.msg(340, 200, f"cloud {DOTS}")
sfe = s.obj(300, 260, "s \\$0-feet-in")
s.wire(tick, 0, half)
s.wire(half, 0, alt)
s.wire(alt, 0, half, 1)
s.wire(half, 0, sel)
s.chain(sel, ask, sfe)
rcl = s.obj(CX + 200, CY, "r \\$0-cloud")
route_side = s.obj(CX + 200, CY + 30, "route left right")
s.wire(rcl, 0, route_side)
for side, k in (("left", 0), ("right", 1)):
    x = CX + 200 + 400 * k
    t = s.obj(x, CY + 60, "t a b")
    zero = s.msg(x + 100, CY + 90, "0")
    drip = s.obj(x, CY + 90, "list split 2")
    cnt = s.obj(x + 120, CY + 120, "f")
    inc = s.obj(x + 160, CY + 120, "+ 1")
    pair = s.obj(x, CY + 120, "t l b")
    ex = s.obj(x, CY + 150, f"expr min(max({px(1)} \\, {MX - 40}) \\, {MX + SPAN + 40}) - 2 \\; "
                       f"min(max({px(2, True)} \\, {MY - 40}) \\, {MY + SPAN + 40}) - 2")
    pk = s.obj(x, CY + 195, "pack f f")
    mv = s.msg(x, CY + 225, "pos \\$1 \\$2")
    name = s.obj(x + 200, CY + 120, f"makefilename \\$0-dot-{side}-%d")
    snd = s.obj(x, CY + 255, "send")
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
    # the dot's name to [send]'s right inlet by name, around the expr
    sname = s.obj(x + 400, CY + 125, f"s \\$0-dotname-{side}")
    rname = s.obj(x + 100, CY + 225, f"r \\$0-dotname-{side}")
    s.wire(name, 0, sname)
    s.wire(rname, 0, snd, 1)
    s.wire(pair, 0, ex)
    s.wire(ex, 1, pk, 1)
    s.wire(ex, 0, pk, 0)
    s.chain(pk, mv, snd)

# ---------------------------------------------------------------- the chain (subpatch)
# columns, wires straight down or short: the OSC input and its dispatch, [niw/floor] and
# [niw/feet] down the left with their receivers in a row above each; the other packets
# ($0-osc-messages) into [pd fusion]; all that goes to the clients to [r $0-to-clients]
ch = Canvas("#N canvas 60 60 1000 780 chain 0;")
ch.text(10, 10, "the chain: OSC in -> [niw/floor] -> [niw/feet] -> /niw/foot out \\; the other "
        "/niw/... packets into [pd fusion] ([niw/fuse] \\, [niw/merge]) \\; the recorded walk of [pd demo] comes "
        "in at [r \\$0-demo-frame]", 110)
rl = ch.obj(10, 65, "r \\$0-listen")
nr = ch.obj(10, 90, "netreceive -u -b")
tp = ch.obj(10, 115, "t a a a")
# which address: the 6th byte of "/niw/c..." or "/niw/ch..." sends a packet to [oscparse],
# anything else (frames, and malformed bytes) to [niw/floor]
sp6 = ch.obj(200, 140, "list split 6")
sp5 = ch.obj(200, 165, "list split 5")
short = ch.msg(330, 165, "0")
is_other = ch.obj(240, 200, "expr $f1 == 99 || $f1 == 109 || $f1 == 115")
not_other = ch.obj(120, 225, "== 0")
gate_floor = ch.obj(10, 260, "spigot 1")
gate_other = ch.obj(100, 260, "spigot 0")
sosc = ch.obj(140, 290, "s \\$0-osc-messages")
op0 = ch.obj(10, 290, "list prepend osc")
op = ch.obj(10, 315, "list trim")
ch.chain(rl, nr, tp)
ch.wire(tp, 2, sp6)
ch.wire(sp6, 0, sp5)
ch.wire(sp6, 2, short)  # shorter than 6 bytes: [niw/floor] counts it
ch.wire(sp5, 1, is_other)
ch.wire(short, 0, is_other)
ch.wire(is_other, 0, not_other)
ch.wire(is_other, 0, gate_other, 1)
ch.wire(not_other, 0, gate_floor, 1)
ch.wire(tp, 0, gate_floor)
ch.wire(tp, 1, gate_other)
ch.wire(gate_other, 0, sosc)
ch.chain(gate_floor, op0, op)
rdm = ch.obj(100, 350, "r \\$0-demo-frame")
rfs = ch.obj(230, 350, "r aggregator-filter")
rsq = ch.obj(380, 350, "r \\$0-status-request")
rrt = ch.obj(545, 350, "r \\$0-rate")
fl = ch.obj(10, 400, "niw/floor")
sfr = ch.obj(120, 440, "s \\$0-frame")
sfn = ch.obj(220, 440, "s \\$0-frame-number")
sfs = ch.obj(380, 440, "s \\$0-floor-status")
rtr = ch.obj(130, 480, "r aggregator-tracker")
rsq2 = ch.obj(290, 480, "r \\$0-status-request")
rrt2 = ch.obj(440, 480, "r \\$0-rate")
rfi = ch.obj(530, 480, "r \\$0-feet-in")
# a pause of more than 1 s in the stream: whoever walks on next is tracked afresh
lbg = ch.obj(650, 450, "loadbang")
gap = ch.msg(650, 480, "gap 1")
ft = ch.obj(10, 530, "niw/feet 1000")
ch.text(420, 540, "the stance tracker (1000 particles if set to an SIR filter)", 30)
ch.chain(op, fl, ft)
for r in (rdm, rfs, rsq, rrt):
    ch.wire(r, 0, fl)
ch.wire(fl, 0, sfr)
ch.wire(fl, 1, sfn)
ch.wire(fl, 3, sfs)
for r in (rtr, rsq2, rrt2, rfi):
    ch.wire(r, 0, ft)
ch.chain(lbg, gap, ft)
sfe = ch.obj(150, 590, "s \\$0-feet")
info = ch.obj(300, 590, "route cloud")
scl = ch.obj(300, 620, "s \\$0-cloud")
sfst = ch.obj(400, 650, "s \\$0-feet-status")
ro = ch.obj(10, 590, "route left right")
pl = ch.obj(10, 620, "list prepend left")
prr = ch.obj(150, 620, "list prepend right")
of = ch.obj(10, 690, "oscformat -f sfffi niw foot")
sof = ch.obj(10, 720, "s \\$0-to-clients")
ch.wire(ft, 0, sfe)
ch.wire(ft, 0, ro)
ch.wire(ft, 1, info)
ch.wire(info, 0, scl)
ch.wire(info, 1, sfst)
ch.wire(ro, 0, pl)
ch.wire(ro, 1, prr)
ch.wire(pl, 0, of)
ch.wire(prr, 0, of)
ch.wire(of, 0, sof)
rtc = ch.obj(600, 650, "r \\$0-to-clients")
rcl = ch.obj(750, 650, "r \\$0-clients")
ns = ch.obj(600, 700, "netsend -u -b")
ch.wire(rtc, 0, ns)
ch.wire(rcl, 0, ns)
# the other packets: /niw/mocap/marker, the floor's contacts and the tracker's feet ->
# [niw/fuse]; a distributed floor's data servers' tagged contacts -> [niw/merge] ->
# /niw/contact and /niw/contacts/alive to the clients, and into the fusion
fz = Canvas("#N canvas 100 100 1020 480 fusion 0;")
fz.text(10, 10, "the other /niw/... packets: markers and contacts -> [niw/fuse] with the tracker's feet "
        "\\; the data servers' contacts -> [niw/merge] (one set of ids) -> the clients", 110)
rom = fz.obj(10, 50, "r \\$0-osc-messages")
osp = fz.obj(10, 80, "oscparse")
ost = fz.obj(10, 110, "list trim")
oso = fz.obj(100, 140, "s aggregator-osc")
orn = fz.obj(10, 140, "route niw")
ork = fz.obj(10, 170, "route mocap contact contacts server")
orm = fz.obj(10, 210, "route marker")
opm = fz.obj(10, 240, "list prepend marker")
opc = fz.obj(170, 240, "list prepend contact")
ora = fz.obj(340, 210, "route alive")
opa = fz.obj(340, 240, "list prepend alive")
rmd = fz.obj(480, 280, "r \\$0-merged")
otr = fz.obj(10, 320, "list trim")
rfe = fz.obj(100, 320, "r \\$0-feet")
fu = fz.obj(10, 350, "niw/fuse")
fz.text(250, 350, "from the first marker on: each foot fused", 30)
fro = fz.obj(10, 380, "route left right")
fpl = fz.obj(10, 410, "list prepend left")
fpr = fz.obj(150, 410, "list prepend right")
fof = fz.obj(10, 450, "oscformat -f sfffff niw foot fused")
fso = fz.obj(270, 450, "s \\$0-to-clients")
fz.chain(rom, osp, ost, orn, ork, orm, opm, otr, fu, fro, fpl, fof)
fz.wire(ost, 0, oso)
fz.wire(ork, 1, opc)
fz.wire(opc, 0, otr)
fz.wire(ork, 2, ora)
fz.wire(ora, 0, opa)
fz.wire(opa, 0, otr)
fz.wire(rmd, 0, otr)
fz.wire(rfe, 0, fu)
fz.wire(fro, 1, fpr)
fz.wire(fpr, 0, fof)
fz.wire(fof, 0, fso)
mrg = fz.obj(600, 210, f"niw/merge {SERVERS}")
rmg = fz.obj(700, 180, "r aggregator-merge")
fz.text(800, 210, "the servers' contacts: one set of ids", 20)
tmg = fz.obj(600, 250, "t a a")
smd = fz.obj(640, 280, "s \\$0-merged")
mpr = fz.obj(760, 280, "print aggregator-merge")
mro = fz.obj(600, 320, "route contact alive")
mof1 = fz.obj(600, 360, "oscformat -f ifff niw contact")
ms1 = fz.obj(600, 400, "s \\$0-to-clients")
mof2 = fz.obj(820, 340, f"oscformat -f {'i' * 64} niw contacts alive, f 24")
ms2 = fz.obj(820, 420, "s \\$0-to-clients")
fz.wire(ork, 3, mrg)
fz.wire(rmg, 0, mrg)
fz.wire(mrg, 0, tmg)
fz.wire(tmg, 1, smd)
fz.wire(tmg, 0, mro)
fz.wire(mrg, 1, mpr)
fz.chain(mro, mof1, ms1)
fz.wire(mro, 1, mof2)
fz.wire(mof2, 0, ms2)
ch.sub(300, 290, "fusion", fz)

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 760 12;")
m.text(10, 10, "aggregator.pd - the aggregator's feet tracker (seed sections 1 and 3): force "
       "frames as /niw/floor/frame over OSC (from the sensors or the simulator \\, or forwarded by "
       "floor-server.pd) -> [niw/floor] (filters) -> [niw/feet] (the stance tracker) -> "
       "/niw/foot left|right x y theta contact to the clients \\, every frame", 130)
m.text(10, 75, "Headless: pd -nogui -nosound -open aggregator.pd [-send \"aggregator-listen "
       "9101\"] ... \\, or as an abstraction: [aggregator LISTEN CLIENT-PORT] (0 = default). "
       "Control by message:", 84)
y = message_table(m, 10, 134, [
        ("aggregator-listen PORT", "UDP port for /niw/floor/frame (default 9001)"),
        ("aggregator-clients HOST PORT", "where /niw/foot goes (default localhost 9002)"),
        ("aggregator-rate HZ", "the frame rate for the filters and the tracker (default 100)"),
        ("aggregator-tracker MESSAGE", "a setting for [niw/feet]: lag 0.3 \\, tracker improved \\, particles 2000 ..."),
        ("aggregator-filter MESSAGE", "a setting for [niw/floor]: median 5 \\, lowpass 20 \\, tare ..."),
        ("aggregator-merge MESSAGE", "a setting for [niw/merge]: distance 0.25 \\, reach 0.35 \\, stale 0.1 \\, status ..."),
        ("aggregator-status bang", "one status line on the console now"),
], name_w=30, desc_w=50)
y = text_block(m, 10, y + 6, "Other /niw/... packets on the same port (/niw/contact \\, /niw/contacts/alive "
       "from floor-server.pd \\, /niw/mocap/marker) go to [oscparse] and out on the receiver "
       "aggregator-osc for other parts of the aggregator \\; the frames go to [niw/floor] \\, "
       "which counts malformed packets and reports them at most once a second. When "
       "/niw/mocap/marker arrives (heel and toe markers: ids 1 2 left \\, 3 4 right) [niw/fuse] "
       "fuses them with the tracked feet: /niw/foot/fused left|right x y z yaw force. A distributed "
       f"floor: data servers 1..{SERVERS} (floor-server-source S \\, each serving part of the tiles) "
       "send /niw/server/frame \\, contact and alive tagged with S \\; [niw/merge] makes one set of "
       "contacts of them \\, sent on as /niw/contact and /niw/contacts/alive to the clients (and to "
       "[niw/fuse]).", 84)

y += 14
y = demo_toggle(m, 10, y, "<- a recorded walk (one person walks in \\, turns round and walks out \\, from niw sim floor) into the "
            "chain: the map and the feet come alive without any other program (aggregator-demo 1|0)",
            "aggregator-demo", 80)
m.sub(10, y, "chain", ch)
m.sub(80, y, "demo", frame_demo("data/walk.txt", "One person walks in \\, turns round in the middle "
      "and walks out (patches/data/walk.txt: niw sim floor --script turn \\, 0.6 s to 5 s \\, "
      "newtons rounded \\; at the frame rate the tracker expects).", "\\$0-demo-frame", rate_hz=100))
m.sub(150, y, "settings", settings)
m.sub(240, y, "status", status)
m.sub(320, y, "map-driver", driver)
m.text(10, y + 28, "the processing \\, the recording \\, ports \\, console lines \\, drawing", 80)

# the pressure map with the feet and the particle cloud
caption = ("the pressure map (white 0 to red 250 N and more) \\, the feet (green left \\, "
       f"red right \\, large in contact) \\, and {DOTS} particles of each foot")
m.text(MX, MY - text_height(caption, 42) - 6, caption, 42)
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
    f.write(pdtidy.tidy(m.render(), strict=True, wires=os.environ.get("NIW_UNTANGLE", "1") == "1"))
