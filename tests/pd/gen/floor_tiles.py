#!/usr/bin/python3
# Writes tests/pd/floor-tiles.pd: [niw/floor]'s tile range (a data server of part of a
# distributed floor) and [niw/contacts]' id base.
#   /usr/bin/python3 tests/pd/gen/floor_tiles.py
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402


def sensors(r, c):
    return [12 * (2 * r + a) + 2 * c + b for a in (0, 1) for b in (0, 1)]


frame = [0.0] * 144
for s in sensors(0, 0):      # 200 N on tile 0 (server 1's half: rows 0-2)
    frame[s] = 50.0
for s in sensors(5, 5):      # 120 N on tile 35 (server 2's half: rows 3-5)
    frame[s] = 30.0
frame_text = " ".join(f"{v:g}" for v in frame)

m = Canvas("#N canvas 0 50 1400 900 12;")
m.text(10, 10, "floor-tiles - [niw/floor] with tiles FIRST LAST serves only those tiles: a frame with 200 N "
       "on tile 0 and 120 N on tile 35 totals 320 N on the whole floor \\, 200 N with tiles 0 17 \\, 120 N "
       "with tiles 18 35 \\; /niw/floor/tile: with tiles 18 35 the frame goes out when those 18 have come "
       "(tile 0 ignored) \\; tiles 5 2 and tiles 0 36 are refused (the range stays). [niw/contacts] with "
       "idbase 1000000 gives the foot on tile 0 id 1000000 \\; idbase 0 is refused.", 120)
h = m.obj(10, 110, "lib/harness 8 10")
lb = m.obj(10, 140, "loadbang")

X = 700
rin = m.obj(X, 60, "r ft-in")
fl = m.obj(X, 90, "niw/floor")
m.wire(rin, 0, fl)
rt = m.obj(X + 200, 130, "route total")
m.wire(fl, 2, rt)
tot = m.obj(X + 200, 160, "f")
m.wire(rt, 0, tot, 1)
cnt = m.obj(X + 100, 130, "f")
inc = m.obj(X + 140, 130, "+ 1")
tb = m.obj(X + 100, 100, "t b")
m.wire(fl, 1, tb)
m.wire(tb, 0, cnt)
m.wire(cnt, 0, inc)
m.wire(inc, 0, cnt, 1)
nst = m.obj(X + 100, 160, "f")
m.wire(inc, 0, nst, 1)
ct = m.obj(X, 250, "niw/contacts")
rct = m.obj(X + 120, 220, "r ct-in")
m.wire(fl, 0, ct)
m.wire(rct, 0, ct)
rc = m.obj(X, 280, "route contact")
m.wire(ct, 0, rc)
cst = m.obj(X, 310, "list store")
m.wire(rc, 0, cst, 1)
rtl = m.obj(X + 300, 130, "route tiles")
m.wire(fl, 3, rtl)
tst = m.obj(X + 300, 160, "list store")
m.wire(rtl, 0, tst, 1)


def check(x, y, name, tol, source):
    c = m.obj(x, y + 30, f"lib/check {name} {tol}")
    r = m.obj(x + 160, y, f"r exp-{name}")
    g = m.obj(x, y, f"r get-{name}")
    m.wire(g, 0, source)
    m.wire(source, 0, c, 0)
    m.wire(r, 0, c, 1)


check(X, 400, "ft-total", 0.01, tot)
check(X + 250, 400, "ft-frames", 0, nst)
check(X, 500, "ft-contact", 0.001, cst)
check(X + 250, 500, "ft-range", 0, tst)

tiles_18_35 = "".join(f"\\; ft-in list niw floor tile {r} {c} 1 1 1 1 " for r in range(3, 6) for c in range(6))
steps = [
    ("settings: no median \\, no offsets \\, no gate: each frame as it is",
     "\\; ft-in median 1 \\; ft-in offsets 0 \\; ft-in gate 0"),
    ("the whole floor: 320 N",
     f"\\; ft-in {frame_text} \\; exp-ft-total 320 \\; get-ft-total bang"),
    ("tiles 0 17: 200 N \\, and [niw/contacts] with idbase 1000000: the foot's id is 1000000",
     f"\\; ft-in tiles 0 17 \\; ct-in idbase 0 \\; ct-in idbase 1000000 \\; ct-in clear \\; ft-in {frame_text} "
     "\\; exp-ft-total 200 \\; get-ft-total bang \\; exp-ft-contact 1000000 0.1524 0.1524 200 \\; get-ft-contact bang"),
    ("tiles 18 35: 120 N \\; tiles 5 2 and 0 36 refused",
     f"\\; ft-in tiles 18 35 \\; ft-in tiles 5 2 \\; ft-in tiles 0 36 \\; ft-in {frame_text} "
     "\\; exp-ft-total 120 \\; get-ft-total bang \\; exp-ft-range 18 35 \\; ft-in status \\; get-ft-range bang"),
    ("per tile: 3 frames so far \\; tile 0 (not served) and the 18 tiles served: one frame more \\, 18 x 4 N",
     "\\; exp-ft-frames 3 \\; get-ft-frames bang \\; ft-in list niw floor tile 0 0 9 9 9 9 " + tiles_18_35
     + "\\; exp-ft-frames 4 \\; get-ft-frames bang \\; exp-ft-total 72 \\; get-ft-total bang"),
    ("the verdict", "\\; test-done bang"),
]
tbx = m.obj(10, 165, "t" + " b" * len(steps))
m.wire(lb, 0, tbx)
y = 200
for k, (text, msg) in enumerate(steps):
    m.text(10, y, text, 60)
    box = m.msg(10, y + 45, msg + ", f 80")
    m.wire(tbx, len(steps) - 1 - k, box)
    y += 110

with open(os.path.join(here, "..", "floor-tiles.pd"), "w") as f:
    f.write(m.render())
