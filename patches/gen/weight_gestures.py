#!/usr/bin/python3
# Writes patches/weight-gestures.pd, the crouch and jump zoom of seed section 2.1.5.
#   /usr/bin/python3 patches/gen/weight_gestures.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import Canvas  # noqa: E402

TEMPLATES = ["crouch.csv", "crouch-fast.csv", "crouch-slow.csv", "jump.csv"]
ZOOM = {"crouch": 2, "jump": 0.5}  # > 1 zooms in (docs/formats.md): a crouch zooms in

m = Canvas("#N canvas 40 40 980 760 12;")
m.text(10, 10, "weight-gestures.pd - crouch and jump zoom (seed sections 2.1.5 and 2.2.2): the "
       "floor's total normal force in (one float per frame \\, e.g. [niw/floor]'s total) -> "
       "[niw/dtw] with the trained templates in templates/ -> /niw/gesture NAME COST and "
       "/niw/nav/zoom FACTOR over OSC (a crouch zooms in by 2 \\, a jump out by 2) \\, and the "
       "same out of the outlet.", 130)
m.text(10, 75, "As an abstraction: [weight-gestures PORT] (OSC to localhost PORT \\, default "
       "9002 \\, the clients' port) - patches/floor-server.pd has one. Messages to the "
       "receivers: weight-gestures-osc HOST PORT (or off) \\; weight-gestures-dtw MESSAGE (any "
       "[niw/dtw] message: load FILE \\, threshold crouch 6 \\, weight 700 \\, status ...). The "
       "standing weight is estimated while the user stands still (weight auto). Retrain the "
       "templates from your own recordings with niw dtw train (README: Weight gestures).", 130)
m.text(10, 160, "The three crouch templates (crouch \\, crouch-fast \\, crouch-slow: three tempos) are "
       "one gesture: a match that overlaps the last one reported of its gesture is the same "
       "crouch and is dropped.", 130)

inlet = m.obj(10, 210, "inlet")
lb = m.obj(230, 210, "loadbang")
loads = m.msg(200, 240, " \\, ".join(f"load templates/{t}" for t in TEMPLATES) + " \\, weight auto")
rd = m.obj(60, 210, "r weight-gestures-dtw")  # beside the inlet: its wire clears the loads
dtw = m.obj(10, 300, "niw/dtw 1 body_weight")
info = m.obj(330, 330, "route loaded")
# the template lines to the right: [route loaded]'s right outlet has a clear wire to [print]
pll = m.obj(440, 355, "list")
pl = m.msg(440, 380, "template \\$1 of \\$2 samples threshold \\$3")
pr = m.obj(330, 405, "print weight-gestures")
rm = m.obj(10, 330, "route match")
m.wire(lb, 0, loads)
m.wire(loads, 0, dtw)
m.wire(rd, 0, dtw)
m.wire(inlet, 0, dtw)
m.wire(dtw, 0, rm)
m.wire(dtw, 1, info)
m.wire(info, 0, pll)
m.wire(pll, 0, pl)
m.wire(pl, 0, pr)
m.wire(info, 1, pr)  # status and the rest of [niw/dtw]'s information

# per gesture: drop a match that overlaps the last one of its name
# template name -> gesture: the name before any dash (crouch-fast is a crouch)
NAMES = [t[:-4] for t in TEMPLATES]
route = m.obj(10, 360, "route " + " ".join(NAMES))
m.wire(rm, 0, route)
outl = m.obj(10, 730, "outlet")
osc = m.obj(720, 730, "netsend -u -b")  # left of [oscformat ... zoom], right of [oscformat ... gesture]
og = m.obj(520, 690, "oscformat -f sf niw gesture")
oz = m.obj(760, 690, "oscformat -f f niw nav zoom")
pline = m.msg(520, 600, "\\$1 cost \\$2 zoom \\$3")
for k, (name, factor) in enumerate(ZOOM.items()):
    x = 10 + 250 * k
    # cost start end: kept, then the start is compared with the last accepted end
    tl = m.obj(x, 400, "t b l")
    # [unpack] right of [expr $f1 > $f2]: its wires down to [f]s clear it
    up = m.obj(x + 110, 430, "unpack f f f")
    cost = m.obj(x + 110, 530, "f")
    start = m.obj(x, 460, "f")
    end = m.obj(x + 170, 490, "f")
    newer = m.obj(x, 490, "expr $f1 > $f2")
    minus1 = m.msg(x + 130, 460, "-1")
    sel = m.obj(x, 520, "sel 1")
    tb = m.obj(x, 550, "t b b")
    mk = m.msg(x, 600, f"list {name} \\$1 {factor}")
    for n, tname in enumerate(NAMES):
        if tname.split("-")[0] == name:
            m.wire(route, n, tl)
    m.wire(tl, 1, up)
    m.wire(up, 0, cost, 1)
    m.wire(up, 1, start, 1)
    m.wire(up, 2, end, 1)
    m.wire(tl, 0, start)
    lbk = m.obj(x + 40, 430, "loadbang")  # no match yet: any start is later
    m.wire(lbk, 0, minus1)
    m.wire(minus1, 0, newer, 1)
    m.wire(start, 0, newer)
    m.wire(newer, 0, sel)
    m.wire(sel, 0, tb)
    m.wire(tb, 1, end)
    m.wire(end, 0, newer, 1)  # the accepted match's end is the new last end
    m.wire(tb, 0, cost)
    m.wire(cost, 0, mk)
    lst = m.obj(x, 630, "t l l l l")
    m.wire(mk, 0, lst)
    m.wire(lst, 3, pline)
    sg = m.obj(x + 60, 660, "list split 2")   # /niw/gesture NAME COST first ...
    m.wire(lst, 2, sg)
    m.wire(sg, 0, og)
    sz = m.obj(x + 160, 660, "list split 2")  # ... then /niw/nav/zoom FACTOR
    m.wire(lst, 1, sz)
    m.wire(sz, 1, oz)
    ol = m.msg(x, 690, "gesture \\$1 \\$2 \\, zoom \\$3")
    m.wire(lst, 0, ol)
    m.wire(ol, 0, outl)
m.wire(pline, 0, pr)
m.wire(og, 0, osc)
m.wire(oz, 0, osc)

# OSC target: the argument or 9002 on localhost; weight-gestures-osc HOST PORT | off
a = m.obj(760, 300, "f \\$1")
z = m.obj(760, 325, "sel 0")
d = m.msg(760, 350, "9002")
lh = m.msg(760, 375, "localhost \\$1")
ro = m.obj(880, 375, "r weight-gestures-osc")
ls = m.obj(760, 405, "list")
off = m.obj(760, 430, "route off")
tt = m.obj(760, 460, "t a a b")
conn = m.msg(760, 520, "connect \\$1 \\$2")
disc = m.msg(880, 490, "disconnect")
po = m.msg(800, 550, "/niw/gesture and /niw/nav/zoom to \\$1:\\$2")
m.wire(lb, 0, a)
m.wire(a, 0, z)
m.wire(z, 0, d)
m.wire(z, 1, lh)
m.wire(d, 0, lh)
m.wire(lh, 0, ls)
m.wire(ro, 0, ls)
m.wire(ls, 0, off)
m.wire(off, 0, disc)
m.wire(off, 1, tt)
m.wire(tt, 2, disc)
m.wire(tt, 1, po)
m.wire(tt, 0, conn)
m.wire(conn, 0, osc)
m.wire(disc, 0, osc)
m.wire(po, 0, pr)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "weight-gestures.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render(), strict=True))
