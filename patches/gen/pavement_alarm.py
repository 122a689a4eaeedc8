#!/usr/bin/python3
# Writes patches/pavement-alarm.pd: the acoustically sensitive pavement (seed section 6):
# [adc~ 1..8] -> [niw/trloc~ 8] -> a warning sound whose urgency grows with the level,
# /niw/pavement/step and /niw/pavement/alarm over OSC, and a tile map of the last steps.
# Edit this file, run it, commit both.   /usr/bin/python3 patches/gen/pavement_alarm.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import (Canvas, demo_toggle, event_demo, message_table, ports_settings,  # noqa: E402
                     text_block, text_height)

LINES, COLS = 6, 4         # the seed's monitored area: 6 lines of tiles, 4 columns
MX, MY, CW, CH = 660, 190, 60, 40

# ---------------------------------------------------------------- settings (subpatch)
# where the OSC goes (the abstraction's argument 1 = port on localhost, default 9002, or
# pavement-alarm-osc HOST PORT), and the footprint library (pavement-alarm-footprints DIR)
s = ports_settings("pavement-alarm", None, None,
                   [(1, 9002, "pavement-alarm-osc", "\\$0-osc", "/niw/pavement/step and /niw/pavement/alarm")])
# below the rate, beside [print]; the footprint library's chain on the right
lb = s.obj(10, 390, "loadbang")
none = s.msg(10, 420, "no footprints yet: send pavement-alarm-footprints DIR, f 36")
rf = s.obj(630, 120, "r pavement-alarm-footprints")
lf = s.obj(630, 145, "list")
mf = s.msg(630, 170, "footprints \\$1")
sf = s.obj(630, 200, "s \\$0-trloc")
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
fr = w.obj(350, 140, "expr if($f1 == 3 \\, 1320 \\, if($f1 == 2 \\, 880 \\, 587))")
on = w.obj(700, 140, "!= 0")  # the three in one row, each right of the one before: [t f f f]'s wires clear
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
# Each line's tiles keep the colour of its warning level (pale); a step lights its tile in
# the level's full colour until the next step or for 3 s, and the last LAST steps are
# numbered squares on their tiles (a counter over the session).
LAST = 5
LEVEL = {3: "#e02020", 2: "#f09020", 1: "#e8d020", 0: "#a0a0a0"}       # a step's colour
ZONE = ["#f4c4c4", "#f4c4c4", "#f8dcbc", "#f8dcbc", "#f6eebc", "#f6eebc"]  # line 1..6, pale
v = Canvas("#N canvas 80 80 1000 640 map-driver 0;")
v.text(10, 10, "a step lights its tile in its level's colour (3 red \\, 2 orange \\, 1 yellow \\, "
       "outside the lines' levels grey) until the next step or for 3 s \\, then the tile goes "
       f"back to its line's pale colour \\; the last {LAST} steps are numbered squares on their tiles", 110)
rs = v.obj(10, 70, "r \\$0-step")
un = v.obj(10, 100, "unpack f f f f f f")
rl = v.obj(300, 70, "r \\$0-alarm")
pk = v.obj(10, 140, "pack f f f")  # level (the alarm comes after its step), row, col
v.wire(rs, 0, un)
v.wire(un, 2, pk, 1)
v.wire(un, 3, pk, 2)
v.wire(rl, 0, pk, 0)
ts = v.obj(10, 170, "t l l l b")
v.wire(pk, 0, ts)
# 1. the tile lit before goes back to its pale colour (its "name colour" is kept)
last = v.obj(500, 200, f"list store \\$0-tile-0 {ZONE[0]}")
restore = v.msg(500, 230, "\\; \\$1 color \\$2")
dl = v.obj(640, 170, "delay 3000")
v.wire(ts, 3, last)
v.wire(ts, 3, dl)
v.wire(dl, 0, last)
v.wire(last, 0, restore)
# 2. this tile in its level's colour, and its pale colour kept for later (the line's
# pale colour is chosen first: [t l l l b] fires right to left)
zrow = v.obj(640, 240, "unpack f f f")
# the colours in [text]s kept with the patch, a line each: [text get] picks one
lines = lambda cs: " \\; ".join(cs)
v.obj(800, 240, f"text define -k \\$0-zone;\n#A set {lines(ZONE)} \\;")
zsel = v.obj(640, 270, "expr if($f1 == int($f1) && $f1 >= 0 && $f1 <= 4 \\, $f1 \\, 5)")
zhex = v.obj(640, 310, "text get \\$0-zone")
zpk = v.obj(640, 370, "pack s s")
v.wire(ts, 2, zrow)
v.chain(zsel, zhex)
v.wire(zrow, 1, zsel)
v.wire(zhex, 0, zpk, 1)
v.wire(zpk, 0, last, 1)
t2 = v.obj(10, 210, "t l l")
uc = v.obj(200, 240, "unpack f f f")
v.obj(360, 310, f"text define -k \\$0-level;\n#A set {lines([LEVEL[k] for k in range(4)])} \\;")
lvl = v.obj(200, 270, "expr if($f1 == 3 || $f1 == 2 || $f1 == 1 \\, $f1 \\, 0)")
lhex = v.obj(200, 310, "text get \\$0-level")
lit = v.obj(200, 370, "pack s s")
light = v.msg(200, 400, "\\; \\$1 color \\$2")
un2 = v.obj(10, 240, "unpack f f f")
ix = v.obj(10, 270, f"expr $f1 * {COLS} + $f2")
mk = v.obj(10, 300, "makefilename \\$0-tile-%d")
tn = v.obj(10, 330, "t s s")
v.wire(ts, 1, t2)
v.wire(t2, 1, uc)
v.wire(uc, 0, lvl)
v.chain(lvl, lhex)
v.wire(lhex, 0, lit, 1)
v.wire(t2, 0, un2)
v.wire(un2, 2, ix, 1)
v.wire(un2, 1, ix, 0)
v.chain(ix, mk, tn)
v.wire(tn, 1, zpk)
v.wire(tn, 0, lit)
v.chain(lit, light)
# 3. the step's numbered square: slot n mod LAST, placed in its tile by the slot
un3 = v.obj(10, 430, "unpack f f f")
cnt = v.obj(10, 460, "f")
inc = v.obj(50, 460, "+ 1")
tc = v.obj(10, 490, "t f f")
slot = v.obj(10, 520, f"mod {LAST}")
pk4 = v.obj(10, 580, "pack f f f f")
pos = v.obj(10, 610, f"expr {MX} + $f3 * {CW} + 4 + ($f1 % 3) * 18 \\; "
                     f"{MY} + $f2 * {CH} + 4 + int($f1 / 3) * 18 \\; $f4 \\; $f1")
# the square's name from the slot, its label from the step's number: both below the expr
mks = v.obj(320, 680, "makefilename \\$0-last-%d")
pk3 = v.obj(10, 710, "pack f f s s")
sq = v.msg(10, 740, "\\; \\$4 vis_size 14 14 \\, pos \\$1 \\$2 \\, label \\$3")
v.wire(ts, 0, un3)
v.wire(un3, 2, pk4, 2)
v.wire(un3, 1, pk4, 1)
tbang = v.obj(100, 430, "bang")
v.wire(un3, 0, tbang)
v.wire(tbang, 0, cnt)
v.wire(cnt, 0, inc)
v.wire(inc, 0, cnt, 1)
v.wire(inc, 0, tc)
v.wire(tc, 1, pk4, 3)
v.wire(tc, 0, slot)
v.wire(slot, 0, pk4)
v.wire(pk4, 0, pos)
num = v.obj(200, 680, "makefilename %d")  # the label is a symbol
v.wire(pos, 2, num)
v.wire(num, 0, pk3, 2)
for j in range(2):
    v.wire(pos, j, pk3, j)
v.wire(pos, 3, mks)
v.wire(mks, 0, pk3, 3)
v.chain(pk3, sq)
driver = v
# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 720 12;")
m.text(10, 10, "pavement-alarm.pd - the acoustically sensitive pavement (seed section 6): eight "
       "accelerometers on the pavement ([adc~ 1..8]) -> [niw/trloc~ 8] (each footstep located "
       "by time reversal against a footprint library) -> a warning sound whose urgency grows "
       "as the walker nears the boundary \\, /niw/pavement/step and /niw/pavement/alarm over OSC "
       "\\, and the tiles of the last steps (right).", 130)
y = text_block(m, 10, 90, "Headless: pd -nogui -jack -inchannels 8 -open pavement-alarm.pd -send "
       "\"pavement-alarm-footprints DIR\" (DIR from niw sim pavement --library \\, or measured: "
       "footprints.csv and its WAVs \\, docs/formats.md) \\, or as an abstraction "
       "[pavement-alarm OSC-PORT]. The library's sample rate must be Pd's.", 84)
y = message_table(m, 10, y + 8, [
        ("pavement-alarm-footprints DIR", "load a footprint library (the old one stays until it is ready)"),
        ("pavement-alarm-osc HOST PORT", "where the OSC goes (default localhost 9002)"),
        ("pavement-alarm-estimator NAME", "median-of-corner-means (default) \\, median-of-corner-medians \\, ..."),
        ("pavement-alarm-status bang", "counters on the console"),
], name_w=30, desc_w=52)
X, Y = 10, y + 20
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
rdm = m.obj(X + 150, Y + 70, "r \\$0-demo-event")
m.wire(rdm, 0, ro)
tstep = m.obj(X, Y + 130, "t a a a")
sst = m.obj(X + 100, Y + 160, "s \\$0-step")
ofs = m.obj(X, Y + 200, "oscformat -f ffiiif niw pavement step")
ta = m.obj(X + 290, Y + 130, "t f f f")
sal = m.obj(X + 410, Y + 160, "s \\$0-alarm")
ofa = m.obj(X + 290, Y + 200, "oscformat -f i niw pavement alarm")
ns = m.obj(X, Y + 250, "netsend -u -b")
rosc = m.obj(X + 150, Y + 225, "r \\$0-osc")
line = m.msg(X + 560, Y + 200, "step at \\$1 \\$2 m: tile \\$3 \\$4 line \\$5 score \\$6")
lvl = m.msg(X + 560, Y + 230, "alarm level \\$1")
prn = m.obj(X + 560, Y + 260, "print pavement-alarm")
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
yd = demo_toggle(m, X, Y + 300, "<- recorded footsteps (16 steps towards the boundary as "
            "[niw/trloc~] located them in a simulated walk) into the chain: the map \\, the "
            "console and the OSC come alive without accelerometers (pavement-alarm-demo 1|0 \\; "
            "DSP on for the warning sound)", "pavement-alarm-demo", 80)
m.sub(X, yd, "demo", event_demo("data/pavement-steps.txt", "Footsteps as [niw/trloc~] "
      "reports them (patches/data/pavement-steps.txt: niw sim pavement --script towards --steps "
      "16 \\, located by niw locate).", "\\$0-demo-event"))
m.sub(X + 70, yd, "settings", settings)
m.sub(X + 160, yd, "warning", warning)
m.sub(X + 250, yd, "map-driver", driver)
m.text(X, yd + 28, "the recording \\, settings \\, the warning sound \\, the map", 60)

# the tile map: line 1 (the boundary) at the top; a dark panel under the tiles shows
# between them as the grid
caption = ("the monitored area: 6 lines x 4 tiles \\, line 1 at the boundary (top) \\; "
           "each line in its warning level's colour \\, each step's tile lit \\, the last "
           f"{LAST} steps numbered")
m.text(MX, MY - text_height(caption, 44) - 24, caption, 44)
m.obj(MX - 4, MY - 8, f"cnv 1 {COLS * CW + 6} {LINES * CH + 10} empty empty boundary 0 -8 0 10 #303030 #202020 0")
for r in range(LINES):
    for c in range(COLS):
        m.obj(MX + c * CW, MY + r * CH, f"cnv 1 {CW - 2} {CH - 2} empty \\$0-tile-{r * COLS + c} empty 0 0 0 8 "
              f"{ZONE[r]} #404040 0")
    m.text(MX + COLS * CW + 8, MY + r * CH + 10, f"line {r + 1} (level {3 - r // 2})")
for k in range(LAST):
    m.obj(MX, MY, f"cnv 1 1 1 empty \\$0-last-{k} empty 2 7 0 10 #202020 #ffffff 0")
m.text(MX, MY + LINES * CH + 8, "red: a step on line 1 or 2 (level 3) \\, orange: 3 or 4 (2) "
       "\\, yellow: 5 or 6 (1) \\, grey: outside the lines", 44)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "pavement-alarm.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render(), strict=True, wires=os.environ.get("NIW_UNTANGLE", "1") == "1"))
