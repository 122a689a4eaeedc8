#!/usr/bin/python3
# Writes patches/floor-haptics.pd and its abstraction patches/floor-haptics-tile.pd: the
# floor's vibrotactile display (seed section 4). Force frames in as /niw/floor/frame over
# OSC -> [niw/floor] -> each tile's load (the sum of its four sensors) -> in
# [clone 36 floor-haptics-tile], a footstep vibration when the load rises onto a tile (an
# impact: a damped 90 Hz sinusoid and a low-passed noise burst, its strength from the
# load step) -> one [niw/fbeq~ -channels 36 64 band 1] for the 36 tiles, each channel's
# gains following its tile's load through tables/tile-loads.csv -> 36 outputs on
# [dac~ 1 .. 36] (JACK: pd -jack -outchannels 36). Laid out for reading: every window
# within 1280 x 800, comments wrapped, the 36 signals in columns that never cross a box
# on their way into the equaliser. Edit this file, run it, commit all.
#   /usr/bin/python3 patches/gen/floor_haptics.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pdpatch import Canvas, ports_settings  # noqa: E402

TILES = 36
ON_N, OFF_N = 40, 20        # a step starts when the load rises through ON_N; re-armed below OFF_N
FREQ_HZ, DECAY_MS = 90, 150  # the impact: a damped sinusoid, and a noise burst under 300 Hz
FONT, CHAR_W = 10, 6         # the patches' font and its character width (px)
here = os.path.dirname(os.path.abspath(__file__))

# ---------------------------------------------------------------- the tile abstraction
t = Canvas(f"#N canvas 60 60 760 660 {FONT};")
t.text(10, 10, "[floor-haptics-tile K PARENT]: tile K (0..35 \\, 6 r + c) of floor-haptics.pd \\, one copy "
       "of its [clone]. The tile's load (the sum of its four sensors) comes in every frame from the list on "
       f"PARENT-tiles. When it rises through {ON_N} N (re-armed below {OFF_N} N) an impact plays: a {FREQ_HZ} "
       f"Hz sinusoid and a noise burst below 300 Hz \\, decaying over {DECAY_MS} ms \\, its strength from the "
       "frame's load step (100 N or more in a frame: full). The signal goes to channel K + 1 of the "
       "equaliser (send~ PARENT-tile-K) \\, which follows the load itself.", 110)
rt = t.obj(10, 110, "r \\$2-tiles")
sp = t.obj(10, 135, "list split \\$1")
sp1 = t.obj(10, 160, "list split 1")
load = t.obj(10, 185, "t f f f, f 24")
t.wire(rt, 0, sp)
t.wire(sp, 1, sp1)
t.wire(sp1, 0, load)
# re-armed below OFF_N (the left outlet fires last: after the onset test)
low = t.obj(10, 215, f"moses {OFF_N}")
one = t.msg(10, 245, "1")
t.wire(load, 0, low)
t.wire(low, 0, one)
# the onset: rising through ON_N (hot: this load; cold: the previous one, stored after)
prev = t.obj(146, 215, f"expr if($f1 >= {ON_N} && $f2 < {ON_N} \\, min(max(($f1 - $f2) / 100 \\, 0.2) \\, 1) \\, 0), f 75")
t.wire(load, 2, prev, 0)
t.wire(load, 1, prev, 1)
mo = t.obj(146, 250, "moses 0.001")
arm = t.obj(146, 280, "spigot 1")
fire = t.obj(146, 320, "t f f b, f 20")
shut = t.msg(330, 280, "0")
t.wire(one, 0, arm, 1)
t.wire(prev, 0, mo)
t.wire(mo, 1, arm)
t.wire(arm, 0, fire)
t.wire(fire, 2, shut)
t.wire(shut, 0, arm, 1)
# the report: "K A" to PARENT-step
rep_t = t.obj(440, 360, "t b f")
rep = t.obj(440, 390, "pack \\$1 f")
srep = t.obj(440, 415, "s \\$2-step")
t.wire(fire, 1, rep_t)
t.wire(rep_t, 1, rep, 1)
t.wire(rep_t, 0, rep)
t.wire(rep, 0, srep)
# the impact
env = t.msg(146, 360, f"\\$1 \\, 0 {DECAY_MS} 1")
ph = t.msg(300, 360, "0")
vl = t.obj(146, 390, "vline~")
osc = t.obj(300, 390, f"osc~ {FREQ_HZ}")
nz = t.obj(380, 450, "noise~")
sq = t.obj(146, 420, "*~")
lop = t.obj(380, 475, "lop~ 300")
mix = t.obj(300, 505, "+~")
amp = t.obj(146, 535, "*~")
rvol = t.obj(230, 560, "r floor-haptics-volume")
vol = t.obj(146, 585, "*~ 0.5")
out = t.obj(146, 615, "s~ \\$2-tile-\\$1")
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
t.wire(rvol, 0, vol, 1)
t.wire(vol, 0, out)
with open(os.path.join(here, "..", "floor-haptics-tile.pd"), "w") as f:
    f.write(t.render())

# ---------------------------------------------------------------- the equaliser subpatch
# 36 [r~] in a staircase down to the right, each straight above its inlet of the
# equaliser (a wire never passes a box); the equaliser's 36 outlets fan out to [writesf~]
# on the left and [dac~] on the right, side by side below it (each half as wide: the
# wires to one pass above the other).
BAR_X, BAR_CHARS = 190, 155
bar_w = BAR_CHARS * CHAR_W + 4


def io_x(x, width, count, i):
    """Pd's position of inlet/outlet i of `count` on a box at x of `width` px."""
    return x + (width - 7) * i // (count - 1)


e = Canvas(f"#N canvas 0 0 1280 800 equaliser 0;")
e.text(480, 10, "One equaliser for the 36 tiles: tile K's impact (r~ ... tile-K) into channel K + 1 \\, its gains "
       "following the tile's load (a list of 36 loads per frame) -> output K + 1.", 100)
STEP = 18
rs = [e.obj(io_x(BAR_X, bar_w, TILES, k), 20 + STEP * k, f"r~ \\$0-tile-{k}") for k in range(TILES)]
Y = 20 + STEP * TILES + 10
# the equaliser's messages: its table, the tiles' loads every frame, floor-haptics-eq
ctl = Canvas("#N canvas 100 100 520 300 eq-messages 0;")
ctl.text(10, 10, "To the equaliser: its load table at load time \\, the 36 tiles' loads every frame (load L1 "
         ".. L36) \\, and floor-haptics-eq MESSAGE.", 70)
c_lb = ctl.obj(10, 60, "loadbang")
c_tab = ctl.msg(10, 90, "table tables/tile-loads.csv")
c_rt = ctl.obj(220, 60, "r \\$0-tiles")
c_lp = ctl.obj(220, 90, "list prepend load")
c_lt = ctl.obj(220, 120, "list trim")
c_req = ctl.obj(360, 120, "r floor-haptics-eq")
c_out = ctl.obj(10, 200, "outlet")
ctl.chain(c_lb, c_tab, c_out)
ctl.chain(c_rt, c_lp, c_lt, c_out)
ctl.wire(c_req, 0, c_out)
# the recorder's messages: floor-haptics-record FILE | stop
rec = Canvas("#N canvas 100 100 520 300 record-messages 0;")
rec.text(10, 10, "floor-haptics-record FILE: open FILE (36 channels \\, 32-bit float) and start \\; "
         "floor-haptics-record stop: stop.", 70)
r_r = rec.obj(10, 60, "r floor-haptics-record")
r_route = rec.obj(10, 90, "route stop")
r_stop = rec.msg(10, 130, "stop")
r_tba = rec.obj(120, 120, "t b a")
r_open = rec.obj(170, 150, "list prepend open -bytes 4")
r_trim = rec.obj(170, 180, "list trim")
r_start = rec.msg(60, 180, "start")  # left of [list trim]'s wire to the outlet
r_out = rec.obj(10, 250, "outlet")
rec.chain(r_r, r_route, r_stop, r_out)
rec.wire(r_route, 1, r_tba)
rec.wire(r_tba, 1, r_open)
rec.chain(r_open, r_trim, r_out)
rec.wire(r_tba, 0, r_start)
rec.wire(r_start, 0, r_out)
e.text(10, Y - 150, "the messages in (open it):", 28)
msgs = e.sub(10, Y - 110, "eq-messages", ctl)
fb = e.obj(BAR_X, Y, f"niw/fbeq~ -channels {TILES} 64 band 1, f {BAR_CHARS}")
e.wire(msgs, 0, fb)
for k, r in enumerate(rs):
    e.wire(r, 0, fb, k)
# outlets: 36 signals then the status outlet -> the writesf~ and dac~ inlets below
half_chars = (bar_w // 2 - 40) // CHAR_W
wsf = e.obj(BAR_X, Y + 70, f"writesf~ {TILES}, f {half_chars}")
dac = e.obj(BAR_X + bar_w // 2 + 40, Y + 70, "dac~ " + " ".join(str(k + 1) for k in range(TILES)) + f", f {half_chars}")
pst = e.obj(io_x(BAR_X, bar_w, TILES + 1, TILES), Y + 35, "print floor-haptics-eq")
e.wire(fb, TILES, pst)
for k in range(TILES):
    e.wire(fb, k, dac, k)
    e.wire(fb, k, wsf, k)
rmsg = e.sub(10, Y + 40, "record-messages", rec)
e.wire(rmsg, 0, wsf)

# ---------------------------------------------------------------- the main patch
settings = ports_settings("floor-haptics", 9005, "/niw/floor/frame", [])
m = Canvas(f"#N canvas 30 30 1000 640 {FONT};")
m.text(10, 10, "floor-haptics.pd - the floor's vibrotactile display (seed section 4): force frames as "
       "/niw/floor/frame over OSC -> [niw/floor] -> each tile's load -> a footstep vibration when a foot "
       "lands on a tile -> one [niw/fbeq~ -channels 36] for the 36 tiles \\, each channel's gains following "
       "its tile's load (the load table tables/tile-loads.csv) -> 36 outputs on [dac~ 1 .. 36] \\, one "
       "actuator per tile (output 6 r + c + 1).", 120)
m.text(10, 75, "Run it over JACK with the actuators on outputs 1-36: pd -nogui -jack -outchannels 36 -open "
       "floor-haptics.pd -send \"pd dsp 1\" [-send \"floor-haptics-listen 9005\"]. Control by message:", 120)
y = 115
for name, what in [
        ("floor-haptics-listen PORT", "UDP port for /niw/floor/frame (default 9005)"),
        ("floor-haptics-rate HZ", "the frame rate for [niw/floor]'s filters (default 100)"),
        ("floor-haptics-filter MESSAGE", "a setting for [niw/floor]: tare \\, median 5 ..."),
        ("floor-haptics-eq MESSAGE", "to the equaliser: lowdelay 0 \\, table FILE \\, gains ... \\, "
                                     "channel C gains ... \\, status"),
        ("floor-haptics-volume F", "the impacts' level (default 0.5)"),
        ("floor-haptics-record FILE | stop", "record the 36 outputs into a 36-channel WAV \\, or stop"),
        ("floor-haptics-status bang", "[niw/floor]'s counters on the console"),
]:
    m.text(20, y, name)
    m.text(260, y, "- " + what, 90)
    y += 20
m.text(10, y + 4, "Each footstep prints one line: floor-haptics: step tile K amplitude A.", 120)
X, Y = 10, y + 40
rl = m.obj(X, Y, "r \\$0-listen")
nr = m.obj(X, Y + 25, "netreceive -u -b")
op0 = m.obj(X, Y + 50, "list prepend osc")
op = m.obj(X, Y + 75, "list trim")
rss = m.obj(X + 160, Y + 75, "r floor-haptics-status")
mst = m.msg(X + 160, Y + 100, "status")
rfs = m.obj(X + 300, Y + 100, "r floor-haptics-filter")
rrt = m.obj(X + 460, Y + 100, "r \\$0-rate")
fl = m.obj(X, Y + 165, "niw/floor")
rtl = m.obj(X, Y + 195, "route tiles")
stl = m.obj(X, Y + 225, "s \\$0-tiles")
pst = m.obj(X + 160, Y + 225, "print floor-haptics")
m.chain(rl, nr, op0, op, fl)
m.wire(rss, 0, mst)
m.wire(mst, 0, fl)
m.wire(rfs, 0, fl)
m.wire(rrt, 0, fl)
m.wire(fl, 2, rtl)
m.wire(rtl, 0, stl)
m.wire(fl, 3, pst)
# the steps' console lines
rstp = m.obj(X + 560, Y, "r \\$0-step")
mstp = m.msg(X + 560, Y + 25, "step tile \\$1 amplitude \\$2")
pstp = m.obj(X + 560, Y + 50, "print floor-haptics")
m.chain(rstp, mstp, pstp)
# the tiles and their equaliser
m.text(X, Y + 265, "the 36 tiles (copy K: tile K \\, row K / 6 \\, column K mod 6) -> the equaliser:", 80)
cl = m.obj(X, Y + 290, f"clone -s 0 floor-haptics-tile {TILES} \\$0")
m.sub(X + 300, Y + 290, "equaliser", e)
m.text(X + 400, Y + 290, "<- open it: the 36 channels \\, [niw/fbeq~ -channels 36] \\, [dac~ 1 .. 36]", 50)
del cl
m.sub(X + 560, Y + 110, "settings", settings)
# DSP is the caller's (-send "pd dsp 1"), as in pavement-alarm.pd: the patch opens cleanly
# anywhere, also where there is no sound card
dsp = m.msg(X + 560, Y + 160, "\\; pd dsp 1")
m.text(X + 640, Y + 160, "<- DSP on (headless: -send \"pd dsp 1\")", 40)
with open(os.path.join(here, "..", "floor-haptics.pd"), "w") as f:
    f.write(m.render())
