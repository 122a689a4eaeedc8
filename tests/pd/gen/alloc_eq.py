#!/usr/bin/python3
# Writes tests/pd/alloc-eq.pd.   /usr/bin/python3 tests/pd/gen/alloc_eq.py
import os
import sys

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "..", "patches", "gen"))
from pdpatch import Canvas  # noqa: E402

m = Canvas("#N canvas 0 50 1500 900 12;")
m.text(10, 10, "alloc-eq - [niw/fir~] and [niw/fbeq~] allocate nothing in perform or on a steady load "
       "(tests/run preloads the malloc hook for alloc-*.pd \\; [alloccount] reads it). noise -> [niw/fir~] "
       "(64 taps) -> [niw/fbeq~ 64 band 1] (its load table \\, load 500) and -> [niw/fbeq~] (32 bands \\, "
       "linear phase). After 100 ms of DSP: new gains for the second (allocating at message time) \\, then "
       "500 ms of DSP with its taps ramping: zero allocations \\; 100 load messages that change the gains "
       "by under 0.05 dB (the per-frame path): zero \\; the output is not silent \\; creating an object must "
       "count \\, or the hook is not live.", 120)
m.obj(10, 130, "lib/harness 5")
lb = m.obj(10, 160, "loadbang")
taps = " ".join(f"{0.5 * (0.9 ** k) * (1 if k % 2 == 0 else -0.5):.6f}" for k in range(64))
g1 = " ".join("0" for _ in range(32))
g2 = " ".join(f"{(k % 5) - 2}" for k in range(32))
setup = m.msg(10, 190, f"\\; ae-fir coeffs {taps} \\; ae-q1 table ../../patches/tables/tile-loads.csv \\; "
              f"ae-q1 load 500 \\; ae-q2 gains {g1} \\; pd dsp 1 \\; ae-warm bang")
m.wire(lb, 0, setup)
rw = m.obj(10, 330, "r ae-warm")
dw = m.obj(10, 355, "delay 100")
go = m.msg(10, 380, f"\\; ae-q2 gains {g2} \\; ac-mark bang \\; ae-measure bang")
m.chain(rw, dw, go)
rm = m.obj(10, 440, "r ae-measure")
dm = m.obj(10, 465, "delay 500")
fin = m.msg(10, 490, "\\; ac-mark bang \\; exp-sig 0 \\; sig-read bang \\; env-read bang \\; ac-mark bang \\; "
              "ae-steady 100 \\; ac-mark bang \\; exp-ctl 0 \\; ctl-read bang \\; pd dsp 0 \\; ac-mark bang \\; "
              "pd-alloc-eq.pd obj 1300 850 f \\; ac-mark bang \\; live-read bang \\; present-read bang \\; "
              "test-done bang")
m.chain(rm, dm, fin)
# the chain
X = 700
nz = m.obj(X, 60, "noise~")
rf = m.obj(X + 100, 60, "r ae-fir")
fir = m.obj(X, 90, "niw/fir~")
r1 = m.obj(X + 100, 120, "r ae-q1")
q1 = m.obj(X, 150, "niw/fbeq~ 64 band 1")
r2 = m.obj(X + 300, 120, "r ae-q2")
q2 = m.obj(X + 200, 150, "niw/fbeq~")
env = m.obj(X, 190, "env~")
fe = m.obj(X, 220, "f")
re_ = m.obj(X + 60, 190, "r env-read")
gt = m.obj(X, 250, "> 40")
ok = m.obj(X, 280, "lib/ok output-not-silent")
m.chain(nz, fir, q1, env)
m.wire(rf, 0, fir)
m.wire(r1, 0, q1)
m.wire(fir, 0, q2)
m.wire(r2, 0, q2)
m.wire(env, 0, fe, 1)
m.wire(re_, 0, fe)
m.chain(fe, gt, ok)
dac = m.obj(X + 200, 190, "*~ 0")
m.wire(q2, 0, dac)
rs = m.obj(X + 400, 60, "r ae-steady")
un = m.obj(X + 400, 85, "until")
st = m.msg(X + 400, 110, "\\; ae-q1 load 500.1")
m.chain(rs, un, st)
# the counter: each mark stores the allocations since the previous one
Y = 400
ra = m.obj(X, Y, "r ac-mark")
ac = m.obj(X, Y + 25, "alloccount")
tf = m.obj(X, Y + 50, "t f f")
sub = m.obj(X, Y + 80, "-")
m.chain(ra, ac, tf)
m.wire(tf, 1, sub, 0)
m.wire(tf, 0, sub, 1)
for k, (read, exp, name) in enumerate([("sig-read", "exp-sig", "perform-alloc"), ("ctl-read", "exp-ctl", "steady-load-alloc")]):
    x = X + 200 * k
    f = m.obj(x, Y + 120, "f")
    rr = m.obj(x + 50, Y + 95, f"r {read}")
    c = m.obj(x, Y + 160, f"lib/check {name} 0")
    re2 = m.obj(x + 120, Y + 135, f"r {exp}")
    m.wire(sub, 0, f, 1)
    m.wire(rr, 0, f)
    m.wire(f, 0, c)
    m.wire(re2, 0, c, 1)
fl = m.obj(X + 400, Y + 120, "f")
rl = m.obj(X + 450, Y + 95, "r live-read")
gl = m.obj(X + 400, Y + 150, "> 0")
okl = m.obj(X + 400, Y + 180, "lib/ok hook-live")
m.wire(sub, 0, fl, 1)
m.wire(rl, 0, fl)
m.chain(fl, gl, okl)
fp = m.obj(X + 600, Y + 120, "f")
rp = m.obj(X + 650, Y + 95, "r present-read")
gp = m.obj(X + 600, Y + 150, ">= 0")
okp = m.obj(X + 600, Y + 180, "lib/ok preload-present")
m.wire(ac, 0, fp, 1)
m.wire(rp, 0, fp)
m.chain(fp, gp, okp)
with open(os.path.join(here, "..", "alloc-eq.pd"), "w") as f:
    f.write(m.render())
