#!/usr/bin/python3
# Writes tests/pd/navigate-basic.pd (160 generated frames are too many to place by hand).
#   /usr/bin/python3 tests/pd/gen/navigate_basic.py
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402

m = Canvas("#N canvas 0 50 1500 1000 12;")
m.text(10, 10, "navigate-basic - the gesture objects on contact streams as [niw/contacts] gives them "
       "(frame N \\, contact ID X Y FORCE \\, alive IDS). bezel: 1.2 s standing on two feet \\, the "
       "left lifts (0.3 s) \\, a foot lands 0.4 m north-east of the right: [niw/navigate bezel] "
       "gives pivot 2 0.8 0.8 and pans at 0.6 m/s at 45 degrees (4 m/s per metre beyond the "
       "0.25 m area) \\; [niw/pivot] gives the same pivot and gesture 4 0.283 0.283 0.4. "
       "classic: the north arrow pans 0 0.5 \\, a foot high on the zoom slider zooms in (3.43). A sliding instance gets "
       "bad input (a negative id \\, a short contact \\, hello \\, an alive naming an unknown id \\, "
       "paradigm teleport \\, zoom -1): counted \\, refused \\, the others unaffected. [niw/widget "
       "slider] follows a foot to 0.25.", 120)
h = m.obj(10, 130, "lib/harness 10")
lb = m.obj(10, 160, "loadbang")
tb = m.obj(10, 185, "t b b b b b b b")
m.wire(lb, 0, tb)

# --- the bezel sequence, 160 frames, to A ([niw/navigate bezel]) and D ([niw/pivot])
n160 = m.msg(10, 230, "160")
un = m.obj(10, 255, "until")
cnt = m.obj(10, 280, "f")
inc = m.obj(50, 280, "+ 1")
mo1 = m.obj(10, 305, "moses 120")
mo2 = m.obj(120, 330, "moses 150")
two = m.msg(10, 360, "\\; nb-in frame \\$1 \\; nb-in contact 2 0.8 0.8 350 \\; nb-in contact 1 0.8 1 350 \\; nb-in alive 1 2")
one = m.msg(120, 420, "\\; nb-in frame \\$1 \\; nb-in contact 2 0.8 0.8 350 \\; nb-in alive 2")
out = m.msg(230, 480, "\\; nb-in frame \\$1 \\; nb-in contact 2 0.8 0.8 350 \\; nb-in contact 4 1.082843 1.082843 350 \\; nb-in alive 2 4")
m.wire(tb, 5, n160)
pre = m.msg(120, 230, "\\; exp-nb-pivot 2 0.8 0.8 \\; exp-np-pivot 2 0.8 0.8")
m.wire(tb, 6, pre)
m.chain(n160, un, cnt, inc)
m.wire(inc, 0, cnt, 1)
m.chain(cnt, mo1, two)
m.wire(mo1, 1, mo2)
m.wire(mo2, 0, one)
m.wire(mo2, 1, out)

checks = []


def check(x, y, name, tol, source, outlet=0):
    """[lib/check name tol] fed from (source, outlet), the expectation from r exp-NAME."""
    c = m.obj(x, y + 30, f"lib/check {name} {tol}")
    r = m.obj(x + 160, y, f"r exp-{name}")
    m.wire(source, outlet, c, 0)
    m.wire(r, 0, c, 1)
    checks.append(name)
    return c


X = 620
rin = m.obj(X, 60, "r nb-in")
a = m.obj(X, 90, "niw/navigate bezel")
ra = m.obj(X, 120, "route pan zoom")
sa = m.obj(X, 150, "list store")
m.wire(rin, 0, a)
m.chain(a, ra)
m.wire(ra, 0, sa, 1)
gpa = m.obj(X + 200, 150, "r nb-getpan")
m.wire(gpa, 0, sa)
check(X, 180, "nb-pan", 0.001, sa)
rai = m.obj(X + 200, 120, "route pivot")
m.wire(a, 1, rai)
check(X + 200, 180, "nb-pivot", 0.0001, rai)

d = m.obj(X, 280, "niw/pivot")
m.wire(rin, 0, d)
rd = m.obj(X, 310, "route pivot gesture")
m.wire(d, 0, rd)
check(X, 340, "np-pivot", 0.0001, rd, 0)
sd = m.obj(X + 200, 340, "list store")
m.wire(rd, 1, sd, 1)
gsd = m.obj(X + 300, 310, "r np-getgesture")
m.wire(gsd, 0, sd)
check(X + 200, 370, "np-gesture", 0.001, sd)

# --- classic
rc = m.obj(X, 460, "r nc-in")
b = m.obj(X, 490, "niw/navigate classic")
rb = m.obj(X, 520, "route pan zoom")
m.chain(rc, b, rb)
sbp = m.obj(X, 550, "list store")
sbz = m.obj(X + 150, 550, "f")
m.wire(rb, 0, sbp, 1)
m.wire(rb, 1, sbz, 1)
gb = m.obj(X + 300, 520, "r nc-getpan")
gz = m.obj(X + 420, 520, "r nc-getzoom")
m.wire(gb, 0, sbp)
m.wire(gz, 0, sbz)
check(X, 580, "nc-pan", 0.0001, sbp)
check(X + 250, 580, "nc-zoom", 0.0001, sbz)

# --- bad input
rx = m.obj(X, 680, "r nx-in")
c = m.obj(X, 710, "niw/navigate sliding")
m.chain(rx, c)
rxs = m.obj(X, 740, "route malformed unknown frames")
m.wire(c, 1, rxs)
check(X, 770, "nx-malformed", 0, rxs, 0)
check(X + 250, 770, "nx-unknown", 0, rxs, 1)
check(X + 500, 770, "nx-frames", 0, rxs, 2)

# --- a slider widget
rw = m.obj(X, 870, "r nw-in")
w = m.obj(X, 900, "niw/widget slider 1.5 0.2 1.8 1.6")
rwv = m.obj(X, 930, "route value")
sw = m.obj(X, 960, "f")
m.chain(rw, w, rwv)
m.wire(rwv, 0, sw, 1)
gw = m.obj(X + 150, 930, "r nw-get")
m.wire(gw, 0, sw)
check(X, 990, "nw-value", 0.0001, sw)

# --- the steps, right to left
steps = [
    ("bezel: 160 frames (above) \\, then the last pan and the gesture",
     "\\; exp-nb-pan 0.424264 0.424264 \\; nb-getpan bang "
     "\\; exp-np-gesture 4 0.282843 0.282843 0.4 \\; np-getgesture bang"),
    ("classic: the north arrow pans north \\, then a foot at y 1.5 on the zoom slider (y 0.256..1.573): "
     "4^(2 v - 1) with v its place along it",
     "\\; nc-in frame 0 \\; nc-in contact 9 0.4572 1.2192 350 \\; nc-in alive 9 \\; exp-nc-pan 0 0.5 "
     "\\; nc-getpan bang \\; nc-in frame 1 \\; nc-in contact 10 1.6 1.5 350 \\; nc-in alive 10 "
     "\\; exp-nc-zoom %.4f \\; nc-getzoom bang" % 3.4317496218846006),
    ("bad input: 3 malformed (contact -1 ... \\, a short contact \\, hello) \\, 1 unknown id \\, 1 frame \\; "
     "refused: paradigm teleport \\, zoom -1",
     "\\; nx-in contact -1 0.5 0.5 300 \\; nx-in contact 1 0.5 0.5 \\; nx-in hello \\; nx-in alive 7 "
     "\\; nx-in paradigm teleport \\; nx-in zoom -1 \\; exp-nx-malformed 3 \\; exp-nx-unknown 1 "
     "\\; exp-nx-frames 1 \\; nx-in status"),
    ("a slider along y from 0.2 to 1.6: a foot at y 0.55 sets 0.25 (kept when it lifts)",
     "\\; nw-in frame 0 \\; nw-in contact 3 1.6 0.55 350 \\; nw-in alive 3 \\; nw-in frame 1 "
     "\\; nw-in alive \\; exp-nw-value 0.25 \\; nw-get bang"),
    ("the verdict", "\\; test-done bang"),
]
y = 560
for k, (text, msg) in enumerate(steps):
    m.text(10, y, text, 60)
    box = m.msg(10, y + 50, msg + ", f 60")
    m.wire(tb, 4 - k, box)
    y += 130
assert len(checks) == 10, checks

with open(os.path.join(here, "..", "navigate-basic.pd"), "w") as f:
    f.write(m.render())
