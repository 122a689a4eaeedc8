#!/usr/bin/python3
# Writes tests/pd/alloc-merge.pd: [niw/merge]'s per-frame path allocates nothing in the
# real pd (run with the malloc hook preloaded: tests/run does it for alloc-*.pd).
#   /usr/bin/python3 tests/pd/gen/alloc_merge.py
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402

m = Canvas("#N canvas 0 50 1400 800 12;")
m.text(10, 10, "alloc-merge - [niw/merge 2]'s per-frame path allocates nothing: after 20 warm-up frames "
       "(and the first error line) \\, 200 frames of two servers (a foot on both halves \\, another on "
       "server 1's \\, and a contact from an unknown server 3 in each frame: counted \\, reported later) "
       "make zero allocations and give 220 merged frames \\, two contacts (ids 1 and 2: next id 3). Creating an object must "
       "count \\, or the hook is not live.", 110)
m.obj(10, 100, "lib/harness 5")
lb = m.obj(10, 130, "loadbang")

X = 700
rf = m.obj(X, 60, "r am-feed")
un = m.obj(X, 90, "until")
cnt = m.obj(X, 120, "f")
inc = m.obj(X + 50, 120, "+ 1")
fr = m.msg(X, 150, "\\; am-in frame 1 \\$1 \\; am-in contact 1 1 0.5 0.88 300 \\; am-in contact 1 2 0.2 0.3 500 "
           "\\; am-in alive 1 1 2 \\; am-in contact 3 9 0.1 0.1 1 \\; am-in frame 2 \\$1 "
           "\\; am-in contact 2 1000000 0.5 0.95 100 \\; am-in alive 2 1000000, f 60")
m.chain(rf, un, cnt, inc)
m.wire(inc, 0, cnt, 1)
m.wire(cnt, 0, fr)
rin = m.obj(X, 260, "r am-in")
mg = m.obj(X, 290, "niw/merge 2")
ro = m.obj(X, 320, "route frame alive")
m.chain(rin, mg, ro)
tb = m.obj(X, 350, "t b")
nf = m.obj(X, 380, "f")
ni = m.obj(X + 50, 380, "+ 1")
m.wire(ro, 0, tb)
m.chain(tb, nf, ni)
m.wire(ni, 0, nf, 1)
nst = m.obj(X, 410, "f")
m.wire(ni, 0, nst, 1)
rs = m.obj(X + 200, 320, "route contacts nextid")
m.wire(mg, 1, rs)
sc = m.obj(X + 200, 350, "f")
sn = m.obj(X + 300, 350, "f")
m.wire(rs, 0, sc, 1)
m.wire(rs, 1, sn, 1)


def check(x, y, name, tol, source):
    c = m.obj(x, y + 30, f"lib/check {name} {tol}")
    r = m.obj(x + 160, y, f"r exp-{name}")
    g = m.obj(x, y, f"r get-{name}")
    m.wire(g, 0, source)
    m.wire(source, 0, c, 0)
    m.wire(r, 0, c, 1)


check(X, 450, "am-frames", 0, nst)
check(X + 200, 450, "am-contacts", 0, sc)
check(X + 400, 450, "am-nextid", 0, sn)
# allocation marks: each mark gives the allocations since the last one
AX = 1100
rm = m.obj(AX, 60, "r am-mark")
ac = m.obj(AX, 90, "alloccount")
t = m.obj(AX, 120, "t f f")
sub = m.obj(AX + 40, 150, "-")
diff = m.obj(AX + 40, 180, "f")
m.chain(rm, ac, t)
m.wire(t, 1, sub)
m.wire(t, 0, sub, 1)
m.wire(sub, 0, diff, 1)
check(AX, 230, "am-allocs", 0, diff)
rl = m.obj(AX, 330, "r am-check-live")
dl = m.obj(AX, 360, "f")
m.wire(rl, 0, dl)
m.wire(sub, 0, dl, 1)
gt = m.obj(AX, 390, "> 0")
ok = m.obj(AX, 420, "lib/ok hook-live")
m.chain(dl, gt, ok)

steps = [
    ("warm-up: 20 frames and the first error line", "\\; am-feed 20 \\; am-in status"),
    ("200 frames between two marks: no allocation",
     "\\; am-mark bang \\; am-feed 200 \\; am-mark bang \\; exp-am-allocs 0 \\; get-am-allocs bang "
     "\\; exp-am-frames 220 \\; get-am-frames bang \\; am-in status \\; exp-am-contacts 2 \\; get-am-contacts bang \\; exp-am-nextid 3 \\; get-am-nextid bang"),
    ("the hook is live: creating an object counts",
     "\\; am-mark bang \\; pd-alloc-merge.pd obj 10 700 f \\; am-mark bang \\; am-check-live bang"),
    ("the verdict", "\\; test-done bang"),
]
tbx = m.obj(10, 155, "t" + " b" * len(steps))
m.wire(lb, 0, tbx)
y = 200
for k, (text, msg) in enumerate(steps):
    m.text(10, y, text, 60)
    box = m.msg(10, y + 30, msg + ", f 70")
    m.wire(tbx, len(steps) - 1 - k, box)
    y += 120

with open(os.path.join(here, "..", "alloc-merge.pd"), "w") as f:
    f.write(m.render())
