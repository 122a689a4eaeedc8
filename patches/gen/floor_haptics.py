#!/usr/bin/python3
# Writes patches/floor-haptics.pd and its abstraction patches/floor-haptics-tile.pd: the
# floor's vibrotactile display (seed section 4). Force frames in as /niw/floor/frame over
# OSC -> [niw/floor] -> each tile's load (the sum of its four sensors) -> a footstep
# vibration when the load rises onto a tile (an impact: a damped 90 Hz sinusoid and a
# low-passed noise burst, its strength from the load step) -> [niw/fbeq~ 64 band 1] per
# tile, its gains following the tile's load through tables/tile-loads.csv -> 36 outputs
# on [dac~ 1 .. 36] (JACK: pd -jack -outchannels 36). Edit this file, run it, commit all.
#   /usr/bin/python3 patches/gen/floor_haptics.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pdpatch import Canvas, ports_settings  # noqa: E402

TILES = 36
ON_N, OFF_N = 40, 20        # a step starts when the load rises through ON_N; re-armed below OFF_N
FREQ_HZ, DECAY_MS = 90, 150  # the impact: a damped sinusoid, and a noise burst under 300 Hz
LOAD_STEP_N = 5              # the load sent to [niw/fbeq~] is rounded to this
here = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------- the tile abstraction
t = Canvas("#N canvas 60 60 900 640 12;")
t.text(10, 10, "[floor-haptics-tile K PARENT]: tile K (0..35 \\, 6 r + c) of floor-haptics.pd. Its load "
       "(the sum of its four sensors) comes in every frame from the list on PARENT-tiles. When it rises "
       f"through {ON_N} N (re-armed below {OFF_N} N) an impact plays: a {FREQ_HZ} Hz sinusoid and a noise "
       f"burst below 300 Hz \\, decaying over {DECAY_MS} ms \\, its strength from the frame's load step "
       "(100 N or more in a frame: full). [niw/fbeq~] equalises the tile with gains from its load table \\, "
       f"following the load (rounded to {LOAD_STEP_N} N). Out: the tile's signal.", 120)
rt = t.obj(10, 110, "r \\$2-tiles")
sp = t.obj(10, 140, "list split \\$1")
sp1 = t.obj(10, 170, "list split 1")
load = t.obj(10, 200, "t f f f")
t.wire(rt, 0, sp)
t.wire(sp, 1, sp1)
t.wire(sp1, 0, load)
# the load -> [niw/fbeq~]
rnd = t.obj(330, 240, f"expr int($f1 / {LOAD_STEP_N} + 0.5) * {LOAD_STEP_N}")
ch = t.obj(330, 270, "change")
ml = t.msg(330, 300, "load \\$1")
# the onset: rising through ON_N, armed again below OFF_N
prev = t.obj(10, 240, f"expr if($f1 >= {ON_N} && $f2 < {ON_N} \\, min(max(($f1 - $f2) / 100 \\, 0.2) \\, 1) \\, 0)")
t.wire(load, 0, rnd)
t.wire(load, 1, prev, 1)  # the previous load: stored after the comparison below
t.wire(load, 2, prev, 0)
mo = t.obj(10, 270, "moses 0.001")
arm = t.obj(10, 300, "spigot 1")
fire = t.obj(10, 330, "t f f b")
shut = t.msg(120, 360, "0")
low = t.obj(200, 240, f"moses {OFF_N}")
one = t.msg(200, 270, "1")
t.wire(load, 0, low)  # (the left outlet fires last: after the onset test)
t.wire(low, 0, one)
t.wire(one, 0, arm, 1)
t.wire(mo, 1, arm)
t.wire(prev, 0, mo)
t.wire(arm, 0, fire)
t.wire(fire, 2, shut)
t.wire(shut, 0, arm, 1)
# the report: "K A" to PARENT-step
rep = t.obj(200, 400, "pack \\$1 f")
srep = t.obj(200, 430, "s \\$2-step")
rep_t = t.obj(320, 370, "t b f")
t.wire(fire, 1, rep_t)
t.wire(rep_t, 1, rep, 1)
t.wire(rep_t, 0, rep)
t.wire(rep, 0, srep)
# the impact
env = t.msg(10, 400, f"\\$1 \\, 0 {DECAY_MS} 1")
vl = t.obj(10, 430, "vline~")
sq = t.obj(10, 460, "*~")
ph = t.msg(120, 400, "0")
osc = t.obj(120, 430, f"osc~ {FREQ_HZ}")
nz = t.obj(220, 460, "noise~")
lop = t.obj(220, 490, "lop~ 300")
mix = t.obj(120, 520, "+~")
amp = t.obj(10, 550, "*~")
vol = t.obj(10, 580, "*~ 0.5")
t.wire(fire, 0, env)
t.wire(fire, 0, ph)
t.wire(ph, 0, osc, 1)
t.wire(env, 0, vl)
t.wire(vl, 0, sq, 0)
t.wire(vl, 0, sq, 1)
t.wire(osc, 0, mix, 0)
t.chain(nz, lop)
t.wire(lop, 0, mix, 1)
t.wire(sq, 0, amp, 0)
t.wire(mix, 0, amp, 1)
t.wire(amp, 0, vol)
# the equaliser: its table at load time, the load, and floor-haptics-eq for all tiles
lb = t.obj(500, 300, "loadbang")
tab = t.msg(500, 330, "table tables/tile-loads.csv")
req = t.obj(650, 360, "r floor-haptics-eq")
rvol = t.obj(130, 580, "r floor-haptics-volume")
fb = t.obj(10, 620, "niw/fbeq~ 64 band 1")
out = t.obj(10, 660, "outlet~")
rst = t.obj(330, 660, "r \\$2-eq-status")
pst = t.obj(200, 690, "print floor-haptics-eq")
t.wire(rvol, 0, vol, 1)
t.chain(lb, tab)
t.wire(tab, 0, fb)
t.chain(rnd, ch, ml)
t.wire(ml, 0, fb)
t.wire(req, 0, fb)
t.wire(rst, 0, fb)
t.wire(vol, 0, fb)
t.wire(fb, 0, out)
t.wire(fb, 1, pst)
with open(os.path.join(here, "..", "floor-haptics-tile.pd"), "w") as f:
    f.write(t.render())

# ---------------------------------------------------------------- the main patch
settings = ports_settings("floor-haptics", 9005, "/niw/floor/frame", [])
m = Canvas("#N canvas 30 30 1100 820 12;")
m.text(10, 10, "floor-haptics.pd - the floor's vibrotactile display (seed section 4): force frames as "
       "/niw/floor/frame over OSC -> [niw/floor] -> each tile's load -> a footstep vibration when a foot "
       "lands on a tile -> [niw/fbeq~] per tile with gains that follow the tile's load (its load table: "
       "tables/tile-loads.csv) -> 36 outputs on [dac~ 1 .. 36] \\, one actuator per tile (output 6 r + c + 1)", 140)
m.text(10, 80, "Run it over JACK with the actuators on outputs 1-36: pd -nogui -jack -outchannels 36 -open "
       "floor-haptics.pd [-send \"floor-haptics-listen 9005\"]. Control by message:", 140)
y = 120
for name, what in [
        ("floor-haptics-listen PORT", "UDP port for /niw/floor/frame (default 9005)"),
        ("floor-haptics-rate HZ", "the frame rate for [niw/floor]'s filters (default 100)"),
        ("floor-haptics-filter MESSAGE", "a setting for [niw/floor]: tare \\, median 5 ..."),
        ("floor-haptics-eq MESSAGE", "to every tile's [niw/fbeq~]: lowdelay 0 \\, table FILE \\, gains ..."),
        ("floor-haptics-volume F", "the impacts' level (default 0.5)"),
        ("floor-haptics-record FILE | stop", "record the 36 outputs into a 36-channel WAV \\, or stop"),
        ("floor-haptics-status bang", "[niw/floor]'s counters on the console"),
]:
    m.text(20, y, name)
    m.text(340, y, "- " + what, 80)
    y += 22
m.text(10, y + 4, "Each footstep prints one line: floor-haptics: step tile K amplitude A.", 140)
X, Y = 10, 320
rl = m.obj(X, Y, "r \\$0-listen")
nr = m.obj(X, Y + 30, "netreceive -u -b")
op0 = m.obj(X, Y + 60, "list prepend osc")
op = m.obj(X, Y + 85, "list trim")
rfs = m.obj(X + 150, Y + 110, "r floor-haptics-filter")
rrt = m.obj(X + 330, Y + 110, "r \\$0-rate")
rss = m.obj(X + 150, Y + 85, "r floor-haptics-status")
mst = m.msg(X + 330, Y + 85, "status")
fl = m.obj(X, Y + 140, "niw/floor")
rtl = m.obj(X, Y + 175, "route tiles")
stl = m.obj(X, Y + 205, "s \\$0-tiles")
pst = m.obj(X + 200, Y + 205, "print floor-haptics")
m.chain(rl, nr, op0, op, fl)
m.wire(rfs, 0, fl)
m.wire(rrt, 0, fl)
m.wire(rss, 0, mst)
m.wire(mst, 0, fl)
m.wire(fl, 2, rtl)
m.wire(rtl, 0, stl)
m.wire(fl, 3, pst)
# the steps' console lines
rstp = m.obj(X + 420, Y, "r \\$0-step")
mstp = m.msg(X + 420, Y + 30, "step tile \\$1 amplitude \\$2")
m.chain(rstp, mstp)
m.wire(mstp, 0, pst)
# DSP is the caller's (-send "pd dsp 1"), as in pavement-alarm.pd: the patch opens cleanly
# anywhere, also where there is no sound card
dsp = m.msg(X + 420, Y + 170, "\\; pd dsp 1")
m.text(X + 510, Y + 170, "<- DSP on (headless: -send \"pd dsp 1\")", 30)
# 36 tiles, drawn as the floor (row 0 at the bottom)
TX, TY, DX, DY = 20, 560, 170, 34
tiles = []
for k in range(TILES):
    r, c = divmod(k, 6)
    tiles.append(m.obj(TX + DX * c, TY + DY * (5 - r), f"floor-haptics-tile {k} \\$0"))
dac = m.obj(TX, TY + DY * 6 + 20, "dac~ " + " ".join(str(k + 1) for k in range(TILES)))
wsf = m.obj(TX + 500, TY + DY * 6 + 60, f"writesf~ {TILES}")
for k, b in enumerate(tiles):
    m.wire(b, 0, dac, k)
    m.wire(b, 0, wsf, k)
rrec = m.obj(TX + 500, TY - 60, "r floor-haptics-record")
rr = m.obj(TX + 500, TY - 35, "route stop")
mtb = m.obj(TX + 700, TY - 35, "t b a")
mop = m.obj(TX + 760, TY - 10, "list prepend open -bytes 4")
mtr = m.obj(TX + 760, TY + 15, "list trim")
mstart = m.msg(TX + 700, TY + 15, "start")
mstop = m.msg(TX + 600, TY - 35, "stop")
m.wire(rrec, 0, rr)
m.wire(rr, 0, mstop)
m.wire(rr, 1, mtb)
m.wire(mtb, 1, mop)
m.wire(mop, 0, mtr)
m.wire(mtr, 0, wsf)
m.wire(mtb, 0, mstart)
m.wire(mstart, 0, wsf)
m.wire(mstop, 0, wsf)
m.sub(X + 700, Y, "settings", settings)
m.text(TX, TY - 25, "the tiles (row 0 at the bottom \\, x to the right): [floor-haptics-tile K \\$0] -> output K + 1", 60)
with open(os.path.join(here, "..", "floor-haptics.pd"), "w") as f:
    f.write(m.render())
