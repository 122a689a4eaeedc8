#!/usr/bin/python3
# Writes patches/map-navigation.pd: the floor as a map's input device (seed section 2.1):
# contacts over OSC -> [niw/navigate PARADIGM] -> a map on screen that pans and zooms, and
# /niw/nav/pan and /niw/nav/zoom out. Edit this file, run it, commit both.
#   /usr/bin/python3 patches/gen/map_navigation.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import Canvas, demo_toggle, event_demo, message_table, ports_settings, text_block  # noqa: E402

MX, MY, W = 660, 200, 320   # the map window on the main canvas (pixels)
S = 5                       # map squares drawn per axis
PX = 100                    # pixels per map metre at zoom 1
HALF = W // 2

settings = ports_settings(
    "map-navigation", 9002, "/niw/contact /niw/contacts/alive and /niw/nav/zoom",
    [(2, 9003, "map-navigation-out", "\\$0-out", "/niw/nav/pan and /niw/nav/zoom")])

# ---------------------------------------------------------------- the view (subpatch)
view = Canvas("#N canvas 40 40 1260 780 view 0;")
s = view
s.text(10, 10, "each frame the view's centre moves by pan x dt (map metres: the frame's pan "
       "velocity times one frame period) \\; 20 times a second the map squares follow: "
       f"{S} x {S} squares of 2^-floor(log2 zoom) m (100 to 200 pixels) around the centre \\, "
       "a checkerboard. Drawing costs nothing when pd runs without its GUI.", 110)
rpan = s.obj(10, 70, "r \\$0-pan")
rrate = s.obj(300, 70, "r \\$0-rate")
rr = s.obj(300, 95, "route rate")
lb0 = s.obj(420, 70, "loadbang")
d100 = s.msg(420, 95, "100")
dt = s.obj(300, 125, "expr 1 / max($f1 \\, 1)")
up = s.obj(10, 100, "unpack f f")
# x: [t f b] reads the centre into the middle inlet, then the pan drives: x + pan dt
tx = s.obj(10, 125, "t f b")
ty = s.obj(170, 125, "t f b")
fbx = s.obj(80, 150, "v \\$0-vx")
fby = s.obj(240, 150, "v \\$0-vy")
accx = s.obj(10, 180, "expr $f1 * $f3 + $f2")
accy = s.obj(170, 180, "expr $f1 * $f3 + $f2")
vx = s.obj(10, 210, "v \\$0-vx")
vy = s.obj(170, 210, "v \\$0-vy")
s.chain(rrate, rr, dt)
s.chain(lb0, d100, dt)
s.wire(rpan, 0, up)
s.wire(dt, 0, accx, 2)
s.wire(dt, 0, accy, 2)
s.wire(up, 0, tx)
s.wire(up, 1, ty)
s.wire(tx, 1, fbx)
s.wire(ty, 1, fby)
s.wire(fbx, 0, accx, 1)
s.wire(fby, 0, accy, 1)
s.wire(tx, 0, accx, 0)
s.wire(ty, 0, accy, 0)
s.wire(accx, 0, vx)
s.wire(accy, 0, vy)
rz = s.obj(520, 70, "r \\$0-zoom")
one = s.msg(470, 95, "1")
vz = s.obj(520, 125, "v \\$0-vz")
s.wire(rz, 0, vz)
s.wire(lb0, 0, one)
s.wire(one, 0, vz)

lb = s.obj(10, 260, "loadbang")
met = s.obj(10, 290, "metro 50")
tick = s.obj(10, 320, "t b b")
getz = s.obj(200, 350, "v \\$0-vz")
getx = s.obj(300, 350, "v \\$0-vx")
gety = s.obj(400, 350, "v \\$0-vy")
tg = s.obj(200, 320, "t b b b")
# the squares' size and the first square's index: L = 2^-floor(log2 z) m, scale = PX z
# pixels per metre; i0 = floor((vx - HALF/scale) / L), j0 likewise
geo = s.obj(200, 395, f"expr pow(2 \\, -floor(log(max($f1 \\, 0.001)) / log(2))) \\; {PX} * max($f1 \\, 0.001)")
idx = s.obj(200, 455, "expr floor(($f3 - " + str(HALF) + " / $f2) / $f1) \\; floor(($f4 - " + str(HALF) +
            " / $f2) / $f1) \\; $f1 \\; $f2 \\; $f3 \\; $f4")
pk = s.obj(200, 565, "pack f f f f f f")
store = s.obj(200, 595, "list store")
s.chain(lb, met, tick)
s.wire(tick, 1, tg)
s.wire(tg, 2, gety)
s.wire(tg, 1, getx)
s.wire(tg, 0, getz)
s.wire(gety, 0, idx, 3)
s.wire(getx, 0, idx, 2)
s.wire(getz, 0, geo)
s.wire(geo, 1, idx, 1)
s.wire(geo, 0, idx, 0)
for k in range(6):
    s.wire(idx, 5 - k, pk, 5 - k)
s.wire(pk, 0, store, 1)
# the loop over the squares k = 0 .. S*S - 1: k, then i0 j0 L scale vx vy
n = s.msg(10, 380, f"{S * S}")
zero = s.msg(60, 380, "0")
un = s.obj(10, 410, "until")
cnt = s.obj(10, 440, "f")
inc = s.obj(50, 440, "+ 1")
tk = s.obj(10, 470, "t f b")
pre = s.obj(470, 455, "list append")
s.wire(tick, 0, zero)
s.wire(tick, 0, n)
s.wire(zero, 0, cnt, 1)
s.chain(n, un, cnt, inc)
s.wire(inc, 0, cnt, 1)
s.wire(cnt, 0, tk)
s.wire(tk, 1, store)
# the square's index and the view's geometry to [list append] above the drawing, by name
sgeo = s.obj(200, 625, "s \\$0-geometry")
rgeo = s.obj(700, 420, "r \\$0-geometry")
ssq = s.obj(10, 520, "s \\$0-square")
rsq = s.obj(600, 420, "r \\$0-square")
s.wire(store, 0, sgeo)
s.wire(rgeo, 0, pre, 1)
s.wire(tk, 0, ssq)
s.wire(rsq, 0, pre)
sq = s.obj(470, 480, (
    f"expr {MX + HALF} + (($f2 + ($f1 % {S})) * $f4 - $f6) * $f5 \\; "
    f"{MY + HALF} - (($f3 + int($f1 / {S}) + 1) * $f4 - $f7) * $f5 \\; "
    f"$f4 * $f5 \\; "
    f"$f1 \\; abs(($f2 + $f3 + ($f1 % {S}) + int($f1 / {S})) % 2), f 88"))
# clipped to the window; off it: a point in its corner
OFF = f"$f1 > {MX + W} || $f2 > {MY + W} || $f1 + $f3 < {MX} || $f2 + $f3 < {MY}"
vis = s.obj(470, 575, f"expr if({OFF} \\, {MX} \\, max($f1 \\, {MX})) \\; "
                     f"if({OFF} \\, {MY} \\, max($f2 \\, {MY})) \\; "
                     f"if({OFF} \\, 1 \\, max(1 \\, min($f1 + $f3 \\, {MX + W}) - max($f1 \\, {MX}))) \\; "
                     f"if({OFF} \\, 1 \\, max(1 \\, min($f2 + $f3 \\, {MY + W}) - max($f2 \\, {MY}))), f 60")
s.wire(pre, 0, sq)
s.wire(sq, 0, vis, 0)
s.wire(sq, 1, vis, 1)
s.wire(sq, 2, vis, 2)
# right to left: the colour (a line of a [text] kept with the patch), the name, then the place
s.obj(1080, 450, "text define -k \\$0-colours;\n#A set #e8dcc0 \\; #a8c090 \\;")
col = s.obj(1120, 600, "text get \\$0-colours")
mk = s.obj(930, 600, "makefilename \\$0-square-%d")
pk3 = s.obj(930, 715, "pack f f f f s s")
mv = s.msg(930, 745, "\\; \\$6 pos \\$1 \\$2 \\, vis_size \\$3 \\$4 \\, color \\$5")
s.wire(sq, 4, col)
s.wire(sq, 3, mk)
s.wire(col, 0, pk3, 4)
s.wire(mk, 0, pk3, 5)
s.wire(vis, 3, pk3, 3)
s.wire(vis, 2, pk3, 2)
s.wire(vis, 1, pk3, 1)
s.wire(vis, 0, pk3, 0)
s.chain(pk3, mv)

# ---------------------------------------------------------------- the chain (subpatch)
ch = Canvas("#N canvas 60 60 900 700 chain 0;")
ch.text(10, 10, "the chain: contacts over OSC -> [niw/navigate] -> pan and zoom to the view and out over OSC \\; the recorded contacts of [pd demo] come in at [r \\$0-demo-event]", 100)
X, Y = 10, 50
rl = ch.obj(X, Y, "r \\$0-listen")
nr = ch.obj(X, Y + 30, "netreceive -u -b")
op = ch.obj(X, Y + 60, "oscparse")
lt = ch.obj(X, Y + 85, "list trim")
rn = ch.obj(X, Y + 110, "route niw")
rk = ch.obj(X, Y + 135, "route contact contacts nav")
pc = ch.obj(X, Y + 170, "list prepend contact")
ra = ch.obj(X + 150, Y + 170, "route alive")
pa = ch.obj(X + 150, Y + 200, "list prepend alive")
rzm = ch.obj(X + 300, Y + 170, "route zoom")
pz = ch.obj(X + 300, Y + 200, "list prepend zoom")
t1 = ch.obj(X, Y + 230, "list trim")
rdm = ch.obj(X + 450, Y + 200, "r \\$0-demo-event")  # on the row above [list trim]: its wire passes under the others
ch.wire(rdm, 0, t1)
ch.chain(rl, nr, op, lt, rn, rk, pc, t1)
ch.wire(rk, 1, ra)
ch.wire(ra, 0, pa)
ch.wire(pa, 0, t1)
ch.wire(rk, 2, rzm)
ch.wire(rzm, 0, pz)
ch.wire(pz, 0, t1)
rpar = ch.obj(X + 300, Y + 230, "r map-navigation-paradigm")
lpar = ch.obj(X + 480, Y + 230, "list")
mpar = ch.msg(X + 300, Y + 255, "paradigm \\$1")
rset = ch.obj(X + 150, Y + 255, "r map-navigation-set")
rrt = ch.obj(X + 150, Y + 230, "r \\$0-rate")
nav = ch.obj(X, Y + 290, "niw/navigate bezel")
ch.chain(rpar, lpar, mpar, nav)
ch.wire(rset, 0, nav)
ch.wire(rrt, 0, nav)
ch.wire(t1, 0, nav)
ro = ch.obj(X, Y + 325, "route pan zoom")
ch.wire(nav, 0, ro)
spn = ch.obj(X, Y + 360, "s \\$0-pan")
ch.wire(ro, 0, spn)
# pan out every frame; zoom out as a factor when it changes
ofp = ch.obj(X, Y + 395, "oscformat niw nav pan")
ch.wire(ro, 0, ofp)
chg = ch.obj(X + 170, Y + 360, "change 1")
tz = ch.obj(X + 170, Y + 390, "t f f")
szm = ch.obj(X + 250, Y + 420, "s \\$0-zoom")
ch.wire(ro, 1, chg)
ch.wire(chg, 0, tz)
ch.wire(tz, 1, szm)
# the factor: new zoom / old zoom: the old one from [f 1], then the new one stored there
tf = ch.obj(X + 170, Y + 420, "t f f b")
prev = ch.obj(X + 370, Y + 450, "f 1")
old = ch.obj(X + 170, Y + 450, "expr $f1 / max($f2 \\, 1e-9)")
ch.wire(tz, 0, tf)
ch.wire(tf, 2, prev)
ch.wire(prev, 0, old, 1)
ch.wire(tf, 1, old, 0)
ch.wire(tf, 0, prev, 1)
ofz = ch.obj(X + 170, Y + 480, "oscformat niw nav zoom")
ch.wire(old, 0, ofz)
ns = ch.obj(X, Y + 510, "netsend -u -b")
rout = ch.obj(X + 200, Y + 510, "r \\$0-out")
ch.wire(ofp, 0, ns)
ch.wire(ofz, 0, ns)
ch.wire(rout, 0, ns)
# the pivot on the console
rpv = ch.obj(X + 330, Y + 325, "route pivot release")
mpv = ch.msg(X + 330, Y + 360, "pivot set: contact \\$1 at \\$2 \\$3")
mrl = ch.msg(X + 560, Y + 360, "pivot released")  # beside the pivot line, clear of its wire
prn = ch.obj(X + 330, Y + 420, "print map-navigation")
ch.wire(nav, 1, rpv)
ch.wire(rpv, 0, mpv)
ch.wire(rpv, 1, mrl)
ch.wire(mpv, 0, prn)
ch.wire(mrl, 0, prn)
# home: the view back to the origin, zoom 1 (the navigator's own zoom too)
rh = ch.obj(X + 450, Y + 470, "r map-navigation-home")
th = ch.obj(X + 450, Y + 500, "t b b")
mh = ch.msg(X + 560, Y + 500, "reset")
zx = ch.msg(X + 450, Y + 560, "0")
svx = ch.obj(X + 450, Y + 590, "v \\$0-vx")
svy = ch.obj(X + 540, Y + 590, "v \\$0-vy")
ch.wire(rh, 0, th)
ch.wire(th, 1, mh)
ch.wire(mh, 0, nav)
ch.wire(th, 0, zx)
ch.wire(zx, 0, svx)
ch.wire(zx, 0, svy)

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 760 12;")
m.text(10, 10, "map-navigation.pd - the floor as a map's input device (seed section 2.1): the "
       "floor's contacts over OSC (/niw/contact \\, /niw/contacts/alive: point floor-server.pd's "
       "aggregator port here) -> [niw/navigate] with the chosen paradigm -> a map that pans and "
       "zooms (right) \\, and /niw/nav/pan and /niw/nav/zoom out to the map's display. Crouch and "
       "jump zoom: /niw/nav/zoom from weight-gestures (floor-server.pd sends it to 9002).", 130)
y = text_block(m, 10, 90, "Headless: pd -nogui -nosound -open map-navigation.pd [-send \"map-navigation-listen "
       "9102\"] ... \\, or as an abstraction: [map-navigation LISTEN OUT-PORT] (0 = default). "
       "Control by message:", 84)
y = message_table(m, 10, y + 8, [
        ("map-navigation-listen PORT", "UDP port for the contacts and /niw/nav/zoom (default 9002)"),
        ("map-navigation-out HOST PORT", "where /niw/nav/pan and /niw/nav/zoom go (default localhost 9003)"),
        ("map-navigation-paradigm NAME", "classic \\, bezel \\, sliding or magic-tape (default bezel)"),
        ("map-navigation-rate HZ", "the contacts' frame rate (default 100)"),
        ("map-navigation-set MESSAGE", "a setting for [niw/navigate]: dwell 0.5 \\, radius 0.3 ..."),
        ("map-navigation-home bang", "back to the map's origin at zoom 1"),
], name_w=30, desc_w=52)
y = text_block(m, 10, y + 6, "/niw/nav/pan dx dy (metres of map per second) goes out every frame \\; "
       "/niw/nav/zoom FACTOR when the zoom changes (the new zoom over the old). The console: "
       "one line per setting \\, pivot set and released.", 84)

y += 14
y = demo_toggle(m, 10, y, "<- recorded contacts (a foot steps out from the other and back: the "
            "pivot \\, from niw sim floor and niw contacts) into the chain: the map pans "
            "without a floor (map-navigation-demo 1|0)", "map-navigation-demo", 80)
m.sub(10, y, "chain", ch)
m.sub(80, y, "demo", event_demo("data/pivot-contacts.txt", "Contacts of a foot stepping out "
      "north-east of the other \\, staying 2 s and coming back (patches/data/pivot-contacts.txt: "
      "niw sim floor --script pivot --seconds 6 \\, then niw contacts).", "\\$0-demo-event"))
m.sub(150, y, "settings", settings)
m.sub(240, y, "view", view)
m.text(10, y + 28, "the processing \\, the recording \\, ports \\, drawing", 80)

# the paradigm chooser and the readouts
m.text(MX, MY - 80, "paradigm:")
spar = m.obj(MX + 80, MY - 50, "s map-navigation-paradigm")
for k, name in enumerate(["classic", "bezel", "sliding", "magic-tape"]):
    b = m.msg(MX + 80 + [0, 70, 130, 210][k], MY - 80, name)
    m.wire(b, 0, spar)
# readouts: the view's centre and zoom, 5 times a second
RY = MY + W + 60
lb2 = m.obj(MX, RY, "loadbang")
rx = m.obj(MX, RY + 25, "metro 200")
t3 = m.obj(MX, RY + 50, "t b b b")
gx = m.obj(MX, RY + 75, "v \\$0-vx")
gy = m.obj(MX + 100, RY + 75, "v \\$0-vy")
gz = m.obj(MX + 200, RY + 75, "v \\$0-vz")
fx = m.add(f"#X floatatom {MX} {RY + 105} 6 0 0 1 x_(m) - - 0;")
fy = m.add(f"#X floatatom {MX + 100} {RY + 105} 6 0 0 1 y_(m) - - 0;")
fz = m.add(f"#X floatatom {MX + 200} {RY + 105} 6 0 0 1 zoom - - 0;")
m.chain(lb2, rx, t3)
m.wire(t3, 2, gx)
m.wire(t3, 1, gy)
m.wire(t3, 0, gz)
m.wire(gx, 0, fx)
m.wire(gy, 0, fy)
m.wire(gz, 0, fz)
# the map: a frame, the squares, a crosshair at the view's centre
m.obj(MX - 2, MY - 2, f"cnv 1 {W + 4} {W + 4} empty empty empty 0 0 0 8 #404040 #404040 0")
for k in range(S * S):
    # until the view draws them: a checkerboard that fills the window
    q = W // S
    m.obj(MX + q * (k % S), MY + q * (k // S), f"cnv 1 {q} {q} empty \\$0-square-{k} empty 0 0 0 8 "
          f"{'#e8dcc0' if (k % S + k // S) % 2 == 0 else '#a8c090'} #404040 0")
m.obj(MX + HALF - 10, MY + HALF, "cnv 1 21 1 empty empty empty 0 0 0 8 #c00000 #c00000 0")
m.obj(MX + HALF, MY + HALF - 10, "cnv 1 1 21 empty empty empty 0 0 0 8 #c00000 #c00000 0")
m.text(MX, MY + W + 8, "the map: squares of 1 m at zoom 1 (a checkerboard) \\, the view's centre "
       "at the cross", 42)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "map-navigation.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render(), strict=True, wires=os.environ.get("NIW_UNTANGLE", "1") == "1"))
