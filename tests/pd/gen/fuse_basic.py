#!/usr/bin/python3
# Writes tests/pd/fuse-basic.pd.   /usr/bin/python3 tests/pd/gen/fuse_basic.py
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402

m = Canvas("#N canvas 0 50 1300 900 12;")
m.text(10, 10, "fuse-basic - [niw/fuse]: the four markers of one moment start both feet at their "
       "midpoints (heading from heel to toe) \\; a marker below the floor is refused and counted \\; "
       "a sudden 0.9 m jump of the right shoe's markers is refused (the foot stays) \\; malformed "
       "messages are counted \\; with a floor contact beside it the left foot carries its force. "
       "Steps 20 ms apart (the markers of one moment are applied together on a clock).", 110)
h = m.obj(10, 110, "lib/harness 9")  # 6 checks, the status ones twice
X = 700
r = m.obj(X, 60, "r fb-in")
fz = m.obj(X, 90, "niw/fuse")
ro = m.obj(X, 120, "route left right")
sl = m.obj(X, 150, "list store")
sr = m.obj(X + 150, 150, "list store")
m.chain(r, fz, ro)
m.wire(ro, 0, sl, 1)
m.wire(ro, 1, sr, 1)
gl = m.obj(X + 300, 120, "r fb-getleft")
gr = m.obj(X + 450, 120, "r fb-getright")
m.wire(gl, 0, sl)
m.wire(gr, 0, sr)
n_checks = 0


def check(x, y, name, tol, src, outlet=0):
    global n_checks
    c = m.obj(x, y + 30, f"lib/check {name} {tol}")
    e = m.obj(x + 160, y, f"r exp-{name}")
    m.wire(src, outlet, c, 0)
    m.wire(e, 0, c, 1)
    n_checks += 1


check(X, 180, "fb-left", 0.0001, sl)
check(X + 300, 180, "fb-right", 0.001, sr)
rs = m.obj(X, 300, "route belowfloor jumps malformed")
m.wire(fz, 1, rs)
check(X, 330, "fb-below", 0, rs, 0)
check(X + 200, 330, "fb-jumps", 0, rs, 1)
check(X + 400, 330, "fb-malformed", 0, rs, 2)
sf = m.obj(X, 420, "list store")
gf = m.obj(X + 150, 420, "r fb-getforce")
m.wire(ro, 0, sf, 1)
m.wire(gf, 0, sf)
fl = m.obj(X, 450, "list split 4")
m.wire(sf, 0, fl)
check(X, 480, "fb-force", 0.001, fl, 1)

steps = [
    "\\; fb-in marker 1 0.5 1 0.02 \\; fb-in marker 2 0.7 1 0.02 \\; fb-in marker 3 0.5 0.8 0.02 \\; fb-in marker 4 0.7 0.8 0.02",
    "\\; exp-fb-left 0.6 1 0.02 0 0 \\; fb-getleft bang \\; fb-in marker 1 0.5 1 -0.3",
    "\\; exp-fb-below 1 \\; exp-fb-jumps 0 \\; exp-fb-malformed 0 \\; fb-in status",
    "\\; fb-in marker 3 1.4 0.8 0.02 \\; fb-in marker 4 1.6 0.8 0.02 \\; fb-in marker 1 2 \\; fb-in left 1 2",
    "\\; exp-fb-right 0.6 0.8 0.02 0 0 \\; fb-getright bang \\; exp-fb-below 1 \\; exp-fb-jumps 1 \\; exp-fb-malformed 2 \\; fb-in status",
    "\\; fb-in contact 7 0.61 1 420 \\; fb-in alive 7 \\; fb-in left 0.6 1 0 1",
    "\\; exp-fb-force 420 \\; fb-getforce bang",
    "\\; test-done bang",
]
lb = m.obj(10, 150, "loadbang")
y = 190
for k, text in enumerate(steps):
    d = m.obj(10, y, f"delay {20 * k}")
    box = m.msg(10, y + 30, text + ", f 80")
    m.wire(lb, 0, d)
    m.wire(d, 0, box)
    y += 90
assert n_checks == 6
with open(os.path.join(here, "..", "fuse-basic.pd"), "w") as f:
    f.write(m.render())
