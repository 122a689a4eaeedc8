#!/usr/bin/python3
# Writes patches/pavement-alarm.pd: the acoustically sensitive pavement (seed section 6):
# [adc~ 1..8] -> [niw/trloc~ 8] -> a warning sound whose urgency grows with the level,
# /niw/pavement/step and /niw/pavement/alarm over OSC, and a tile map of the last steps.
# Edit this file, run it, commit both.   /usr/bin/python3 patches/gen/pavement_alarm.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import Canvas, ports_settings  # noqa: E402

LINES, COLS = 6, 4         # the seed's monitored area: 6 lines of tiles, 4 columns
MX, MY, CW, CH = 640, 330, 60, 40

# ---------------------------------------------------------------- settings (subpatch)
# where the OSC goes (the abstraction's argument 1 = port on localhost, default 9002, or
# pavement-alarm-osc HOST PORT), and the footprint library (pavement-alarm-footprints DIR)
s = ports_settings("pavement-alarm", None, None,
                   [(1, 9002, "pavement-alarm-osc", "\\$0-osc", "/niw/pavement/step and /niw/pavement/alarm")])
lb = s.obj(10, 300, "loadbang")
none = s.msg(10, 330, "no footprints yet: send pavement-alarm-footprints DIR")
rf = s.obj(10, 370, "r pavement-alarm-footprints")
lf = s.obj(10, 395, "list")
mf = s.msg(10, 420, "footprints \\$1")
sf = s.obj(10, 450, "s \\$0-trloc")
s.chain(lb, none)
s.wire(none, 0, s.pr)
s.chain(rf, lf, mf, sf)
settings = s

# ---------------------------------------------------------------- the warning sound
w = Canvas("#N canvas 80 80 900 560 warning 0;")
w.text(10, 10, "each alarm sets the warning for 2 s: level 1 a low beep every 0.8 s \\, level 2 "
       "a higher one every 0.4 s \\, level 3 a high one every 0.15 s \\; level 0 (or 2 s "
       "without a step) stops it. A higher level takes over at once.", 100)
ra = w.obj(10, 70, "r \\$0-alarm")
tl = w.obj(10, 100, "t f f f")
per = w.obj(10, 140, "expr if($f1 == 3 \\, 150 \\, if($f1 == 2 \\, 400 \\, 800))")
fr = w.obj(250, 140, "expr if($f1 == 3 \\, 1320 \\, if($f1 == 2 \\, 880 \\, 587))")
on = w.obj(450, 140, "!= 0")
met = w.obj(10, 200, "metro 800")
stop = w.obj(450, 200, "delay 2000")
zero = w.msg(450, 230, "0")
env = w.msg(10, 240, "1 5 \\, 0 60 5")
vl = w.obj(10, 270, "vline~")
osc = w.obj(250, 270, "osc~ 587")
mul = w.obj(10, 310, "*~")
vol = w.obj(10, 340, "*~ 0.2")
dac = w.obj(10, 380, "dac~ 1 2")
w.wire(ra, 0, tl)
w.wire(tl, 2, on)
w.wire(tl, 1, fr)
w.wire(tl, 0, per)
w.wire(per, 0, met, 1)
w.wire(fr, 0, osc)
w.wire(on, 0, met)
w.wire(on, 0, stop)
w.wire(stop, 0, zero)
w.wire(zero, 0, met)
w.chain(met, env, vl, mul)
w.wire(osc, 0, mul, 1)
w.chain(mul, vol, dac)
w.wire(vol, 0, dac, 1)
warning = w

# ---------------------------------------------------------------- the map driver
v = Canvas("#N canvas 80 80 900 500 map-driver 0;")
v.text(10, 10, "the tile of each step lights up in its level's colour (3 red \\, 2 orange \\, 1 "
       "yellow \\, outside the lines' levels grey) and fades back to white over 3 s", 100)
rs = v.obj(10, 60, "r \\$0-step")
un = v.obj(10, 90, "unpack f f f f f f")
rl = v.obj(300, 60, "r \\$0-alarm")
pk = v.obj(10, 130, "pack f f f")  # level (the alarm comes after its step), row, col
ix = v.obj(10, 160, f"expr $f2 * {COLS} + $f3 \\; $f1")
mk = v.obj(10, 200, "makefilename \\$0-tile-%d")
col = v.obj(200, 200, "sel 3 2 1")
c3 = v.msg(200, 230, "color #e02020")
c2 = v.msg(320, 230, "color #f09020")
c1 = v.msg(440, 230, "color #f0e040")
c0 = v.msg(560, 230, "color #a0a0a0")
snd = v.obj(10, 300, "send")
fade = v.obj(10, 330, "delay 3000")
white = v.msg(10, 360, "color #fcfcfc")
v.wire(rs, 0, un)
v.wire(un, 2, pk, 1)
v.wire(un, 3, pk, 2)
v.wire(rl, 0, pk, 0)
v.wire(pk, 0, ix)
v.wire(ix, 0, mk)
v.wire(mk, 0, snd, 1)
v.wire(ix, 1, col)
for k, c in enumerate((c3, c2, c1)):
    v.wire(col, k, c)
v.wire(col, 3, c0)
tc = v.obj(200, 270, "t a b")  # the colour now, the fade back in 3 s
for c in (c3, c2, c1, c0):
    v.wire(c, 0, tc)
v.wire(tc, 1, fade)
v.wire(tc, 0, snd)
v.chain(fade, white, snd)
driver = v

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 720 12;")
m.text(10, 10, "pavement-alarm.pd - the acoustically sensitive pavement (seed section 6): eight "
       "accelerometers on the pavement ([adc~ 1..8]) -> [niw/trloc~ 8] (each footstep located "
       "by time reversal against a footprint library) -> a warning sound whose urgency grows "
       "as the walker nears the boundary \\, /niw/pavement/step and /niw/pavement/alarm over OSC "
       "\\, and the tiles of the last steps (right).", 130)
m.text(10, 90, "Headless: pd -nogui -jack -inchannels 8 -open pavement-alarm.pd -send "
       "\"pavement-alarm-footprints DIR\" (DIR from niw sim pavement --library \\, or measured: "
       "footprints.csv and its WAVs \\, CONTRACTS.md section 3) \\, or as an abstraction "
       "[pavement-alarm OSC-PORT]. The library's sample rate must be Pd's.", 130)
y = 160
for name, what in [
        ("pavement-alarm-footprints DIR", "load a footprint library (the old one stays until it is ready)"),
        ("pavement-alarm-osc HOST PORT", "where the OSC goes (default localhost 9002)"),
        ("pavement-alarm-estimator NAME", "median-of-corner-means (default) \\, median-of-corner-medians \\, ..."),
        ("pavement-alarm-status bang", "counters on the console"),
]:
    m.text(20, y, name)
    m.text(320, y, "- " + what, 80)
    y += 22
X, Y = 10, 280
adc = m.obj(X, Y, "adc~ 1 2 3 4 5 6 7 8")
tr = m.obj(X, Y + 60, "niw/trloc~ 8")
for k in range(8):
    m.wire(adc, k, tr, k)
rt = m.obj(X + 150, Y + 30, "r \\$0-trloc")
re = m.obj(X + 270, Y + 30, "r pavement-alarm-estimator")
me = m.msg(X + 270, Y + 55, "estimator \\$1")
rst = m.obj(X + 480, Y + 30, "r pavement-alarm-status")
mst = m.msg(X + 480, Y + 55, "status")
m.wire(rt, 0, tr)
m.chain(re, me, tr)
m.chain(rst, mst, tr)
ro = m.obj(X, Y + 100, "route step alarm")
m.wire(tr, 0, ro)
tstep = m.obj(X, Y + 130, "t a a a")
sst = m.obj(X + 100, Y + 160, "s \\$0-step")
ofs = m.obj(X, Y + 200, "oscformat -f ffiiif niw pavement step")
ta = m.obj(X + 260, Y + 130, "t f f f")
sal = m.obj(X + 380, Y + 160, "s \\$0-alarm")
ofa = m.obj(X + 260, Y + 200, "oscformat -f i niw pavement alarm")
ns = m.obj(X, Y + 250, "netsend -u -b")
rosc = m.obj(X + 150, Y + 225, "r \\$0-osc")
line = m.msg(X + 500, Y + 200, "step at \\$1 \\$2 m: tile \\$3 \\$4 \\, line \\$5 \\, score \\$6")
lvl = m.msg(X + 500, Y + 230, "alarm level \\$1")
prn = m.obj(X + 500, Y + 260, "print pavement-alarm")
pinfo = m.obj(X + 300, Y + 100, "print pavement-alarm")
m.wire(ro, 0, tstep)
m.wire(tstep, 2, line)
m.wire(tstep, 1, sst)
m.wire(tstep, 0, ofs)
m.wire(ro, 1, ta)
m.wire(ta, 2, lvl)
m.wire(ta, 1, sal)
m.wire(ta, 0, ofa)
m.wire(ofs, 0, ns)
m.wire(ofa, 0, ns)
m.wire(rosc, 0, ns)
m.wire(line, 0, prn)
m.wire(lvl, 0, prn)
m.wire(tr, 1, pinfo)
m.sub(X, Y + 300, "settings", settings)
m.sub(X + 100, Y + 300, "warning", warning)
m.sub(X + 200, Y + 300, "map-driver", driver)
m.text(X, Y + 330, "settings \\, the warning sound \\, the map", 40)

# the tile map: line 1 (the boundary) at the top
m.text(MX, MY - 50, "the monitored area: 6 lines x 4 tiles \\, line 1 at the boundary (top) \\; "
       "each step's tile lights up in its level's colour", 44)
m.obj(MX - 4, MY - 8, f"cnv 1 {COLS * CW + 8} 4 empty empty boundary 0 -8 0 10 #202020 #202020 0")
for r in range(LINES):
    for c in range(COLS):
        m.obj(MX + c * CW, MY + r * CH, f"cnv 1 {CW - 2} {CH - 2} empty \\$0-tile-{r * COLS + c} empty 0 0 0 8 "
              "#fcfcfc #404040 0")
    m.text(MX + COLS * CW + 8, MY + r * CH + 10, f"line {r + 1}")

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pavement-alarm.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render()))
