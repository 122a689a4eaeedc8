#!/usr/bin/python3
# Writes tests/pd/merge-basic.pd: [niw/merge 2] on two data servers' contact streams,
# scripted frame by frame (the messages are generated here).
#   /usr/bin/python3 tests/pd/gen/merge_basic.py
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402

m = Canvas("#N canvas 0 50 1500 1000 12;")
m.text(10, 10, "merge-basic - [niw/merge 2] takes two data servers' streams (frame S N \\, contact S ID X Y "
       "FORCE \\, alive S IDS) and gives one: a foot on both halves (server 1: 300 N at y 0.88 \\, "
       "server 2: 100 N at y 0.95) is ONE contact at their force-weighted centroid (y 0.8975 \\, 400 N) "
       "with id 1 \\; a frame waits until both servers have sent it (server 1 two frames ahead: "
       "merged frame 1 has server 1's frame 1 \\, not 2) \\; a foot walking from server 1's tiles onto "
       "server 2's keeps its id \\; bad input (server 3 or 0 \\, a short contact \\, a negative id \\, "
       "hello) is counted and refused and the next frame is whole \\; a server quiet for 0.1 s is "
       "left out \\, and taken back when it returns \\; a new stream (frame 0) goes on with the same "
       "ids. [niw/merge 3] takes a third server.", 120)
h = m.obj(10, 150, "lib/harness CHECKS 10")
lb = m.obj(10, 180, "loadbang")

X = 700
rin = m.obj(X, 60, "r m-in")
mg = m.obj(X, 90, "niw/merge 2")
m.wire(rin, 0, mg)
ro = m.obj(X, 120, "route frame contact alive")
m.wire(mg, 0, ro)
# frames out: a counter
cnt = m.obj(X, 160, "f")
inc = m.obj(X + 40, 160, "+ 1")
m.wire(cnt, 0, inc)
m.wire(inc, 0, cnt, 1)
# this frame's contacts, accumulated; at alive copied to the snapshot
clr = m.obj(X + 100, 160, "t b")
acc = m.obj(X + 100, 250, "list store")
app = m.obj(X + 200, 190, "list prepend append")
apt = m.obj(X + 200, 220, "list trim")
ta = m.obj(X + 400, 160, "t a b")
snap_c = m.obj(X + 100, 300, "list store")
snap_a = m.obj(X + 400, 300, "list store")
m.wire(ro, 0, clr)
m.wire(clr, 0, acc, 1)
m.wire(clr, 0, cnt)
m.wire(ro, 1, app)
m.chain(app, apt, acc)
m.wire(ro, 2, ta)
m.wire(ta, 1, acc)
m.wire(acc, 0, snap_c, 1)
m.wire(ta, 0, snap_a, 1)
frames_store = m.obj(X, 300, "f")
m.wire(inc, 0, frames_store, 1)
checks = []


def check(x, y, name, tol, source, outlet=0):
    c = m.obj(x, y + 30, f"lib/check {name} {tol}")
    r = m.obj(x + 160, y, f"r exp-{name}")
    m.wire(source, outlet, c, 0)
    m.wire(r, 0, c, 1)
    return c


for box, name, x in ((frames_store, "m-frames", X), (snap_c, "m-contacts", X + 100), (snap_a, "m-alive", X + 400)):
    g = m.obj(x, 340, f"r {name.replace('m-', 'm-get')}")
    m.wire(g, 0, box)
    check(x, 380, name, 0.0001, box)
# status
st = m.obj(X, 480, "route unknownsource malformed late distance frames")
m.wire(mg, 1, st)
for k, name in enumerate(["m-unknownsource", "m-malformed", "m-late", "m-distance"]):
    check(X + 130 * k, 520 + 60 * (k % 2), name, 0.0001, st, k)

# a third server in [niw/merge 3]
rin3 = m.obj(X, 700, "r m3-in")
mg3 = m.obj(X, 730, "niw/merge 3")
ro3 = m.obj(X, 760, "route contact alive")
snap3 = m.obj(X, 790, "list store")
m.chain(rin3, mg3, ro3)
m.wire(ro3, 1, snap3, 1)
g3 = m.obj(X + 160, 760, "r m3-getalive")
m.wire(g3, 0, snap3)
check(X, 820, "m3-alive", 0, snap3)


def frame(s, n, contacts):
    """Server s's frame n: its contacts as (id, x, y, force)."""
    out = f"\\; m-in frame {s} {n} "
    for c in contacts:
        out += "\\; m-in contact %d %d %g %g %g " % ((s,) + c)
    return out + f"\\; m-in alive {s} " + " ".join(str(c[0]) for c in contacts) + " "


n_checks = 0


def expect(name, value):
    global n_checks
    n_checks += 1
    return f"\\; exp-{name} {value} \\; {name.replace('m-', 'm-get')} bang "


def expect_status(unknownsource, malformed, late, distance):
    global n_checks
    n_checks += 4
    return (f"\\; exp-m-unknownsource {unknownsource} \\; exp-m-malformed {malformed} \\; exp-m-late {late} "
            f"\\; exp-m-distance {distance} \\; m-in status ")


A = (1, 0.5, 0.88, 300)          # server 1's part of the foot on the boundary
B = (1000000, 0.5, 0.95, 100)    # server 2's
steps = [
    ("the foot on the boundary: nothing until server 2 has sent frame 0 \\, then one contact id 1",
     frame(1, 0, [A]) + expect("m-frames", 0) + frame(2, 0, [B]) + expect("m-frames", 1)
     + expect("m-contacts", "1 0.5 0.8975 400") + expect("m-alive", 1)),
    ("server 1 sends frames 1 and 2 (the foot moved to x 0.6) before server 2's frame 1: merged frame "
     "1 is server 1's frame 1 with server 2's \\, then frame 2",
     frame(1, 1, [A]) + frame(1, 2, [(1, 0.6, 0.88, 300)]) + expect("m-frames", 1) + frame(2, 1, [B])
     + expect("m-frames", 2) + expect("m-contacts", "1 0.5 0.8975 400")
     + frame(2, 2, [(1000000, 0.6, 0.95, 100)]) + expect("m-frames", 3) + expect("m-contacts", "1 0.6 0.8975 400")),
    ("the foot lifts off server 2's tiles (frame 3) \\, then is all on server 2's (frame 4 \\, a new "
     "id there): id 1 all the way \\; frame 5: another foot lands on server 1's tiles: id 2",
     frame(1, 3, [(1, 0.6, 0.85, 400)]) + frame(2, 3, []) + expect("m-contacts", "1 0.6 0.85 400")
     + frame(1, 4, []) + frame(2, 4, [(1000001, 0.6, 1.0, 400)]) + expect("m-contacts", "1 0.6 1 400")
     + frame(1, 5, [(2, 0.3, 0.5, 300)]) + frame(2, 5, [(1000001, 0.6, 1.0, 400)])
     + expect("m-contacts", "1 0.6 1 400 2 0.3 0.5 300") + expect("m-alive", "1 2")),
    ("bad input: servers 3 \\, 0 and 9 (unknown) \\, a short contact \\, a negative id \\, hello \\, "
     "distance -1: refused and counted \\; the next frame is whole \\, nothing lost",
     "\\; m-in contact 3 5 0.1 0.1 100 \\; m-in contact 0 5 0.1 0.1 100 \\; m-in alive 9 "
     "\\; m-in contact 1 5 0.1 \\; m-in contact 1 -4 0.1 0.1 100 \\; m-in hello \\; m-in distance -1 "
     + frame(1, 6, [(2, 0.3, 0.5, 300)]) + frame(2, 6, [(1000001, 0.6, 1.0, 400)])
     + expect("m-contacts", "1 0.6 1 400 2 0.3 0.5 300") + expect("m-frames", 7)
     + expect_status(3, 3, 0, 0.25)),
    ("server 2 goes quiet: frames 7.. wait 0.1 s (10 frames) for it \\, then go on without it \\; "
     "it comes back at frame 18 and its foot keeps id 1",
     "".join(frame(1, n, [(2, 0.3, 0.5, 300)]) for n in range(7, 17)) + expect("m-frames", 7)
     + frame(1, 17, [(2, 0.3, 0.5, 300)]) + expect("m-frames", 18) + expect("m-contacts", "2 0.3 0.5 300")
     + frame(2, 18, [(1000001, 0.6, 1.0, 400)]) + frame(1, 18, [(2, 0.3, 0.5, 300)])
     + expect("m-frames", 19) + expect("m-contacts", "1 0.6 1 400 2 0.3 0.5 300")),
    ("a new stream: frame 0 from both again: it goes on (one merged frame more \\, the same ids \\, "
     "nothing late)",
     frame(1, 0, [(2, 0.3, 0.5, 300)]) + frame(2, 0, [(1000001, 0.6, 1.0, 400)])
     + expect("m-frames", 20) + expect("m-contacts", "1 0.6 1 400 2 0.3 0.5 300")
     + expect_status(3, 3, 0, 0.25)),
    ("[niw/merge 3]: a third server's contact is one more",
     "\\; m3-in contact 1 1 0.2 0.2 300 \\; m3-in alive 1 1 \\; m3-in contact 2 1 1.5 0.2 300 "
     "\\; m3-in alive 2 1 \\; m3-in contact 3 1 0.9 1.6 300 \\; m3-in alive 3 1 "
     "\\; exp-m3-alive 1 2 3 \\; m3-getalive bang "),
    ("the verdict", "\\; test-done bang"),
]
n_checks += 1  # m3-alive
tb = m.obj(10, 205, "t" + " b" * len(steps))
m.wire(lb, 0, tb)
y = 240
for k, (text, msg) in enumerate(steps):
    m.text(10, y, text, 60)
    box = m.msg(10, y + 60, msg + ", f 80")
    m.wire(tb, len(steps) - 1 - k, box)
    y += 130
m.lines[h] = m.lines[h].replace("CHECKS", str(n_checks))

with open(os.path.join(here, "..", "merge-basic.pd"), "w") as f:
    f.write(m.render())
