#!/usr/bin/python3
# Writes patches/map-navigation.pd: the floor as a map's input device (seed section 2.1):
# contacts over OSC -> [niw/navigate PARADIGM] -> a map on screen that pans and zooms, and
# /niw/nav/pan and /niw/nav/zoom out. Edit this file, run it, commit both.
#   /usr/bin/python3 patches/gen/map_navigation.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import Canvas, ports_settings  # noqa: E402

MX, MY, W = 640, 350, 320   # the map window on the main canvas (pixels)
S = 5                       # map squares drawn per axis
PX = 100                    # pixels per map metre at zoom 1
HALF = W // 2

settings = ports_settings(
    "map-navigation", 9002, "/niw/contact /niw/contacts/alive and /niw/nav/zoom",
    [(2, 9003, "map-navigation-out", "\\$0-out", "/niw/nav/pan and /niw/nav/zoom")])

# ---------------------------------------------------------------- the view (subpatch)
view = Canvas("#N canvas 80 80 1100 760 view 0;")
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
ty = s.obj(150, 125, "t f b")
fbx = s.obj(80, 150, "v \\$0-vx")
fby = s.obj(220, 150, "v \\$0-vy")
accx = s.obj(10, 180, "expr $f1 * $f3 + $f2")
accy = s.obj(150, 180, "expr $f1 * $f3 + $f2")
vx = s.obj(10, 210, "v \\$0-vx")
vy = s.obj(150, 210, "v \\$0-vy")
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
geo = s.obj(200, 390, f"expr pow(2 \\, -floor(log(max($f1 \\, 0.001)) / log(2))) \\; {PX} * max($f1 \\, 0.001)")
idx = s.obj(200, 430, "expr floor(($f3 - " + str(HALF) + " / $f2) / $f1) \\; floor(($f4 - " + str(HALF) +
            " / $f2) / $f1) \\; $f1 \\; $f2 \\; $f3 \\; $f4")
pk = s.obj(200, 470, "pack f f f f f f")
store = s.obj(200, 500, "list store")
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
n = s.msg(10, 360, f"{S * S}")
zero = s.msg(60, 360, "0")
un = s.obj(10, 390, "until")
cnt = s.obj(10, 420, "f")
inc = s.obj(50, 420, "+ 1")
tk = s.obj(10, 450, "t f b")
pre = s.obj(10, 540, "list append")
s.wire(tick, 0, zero)
s.wire(tick, 0, n)
s.wire(zero, 0, cnt, 1)
s.chain(n, un, cnt, inc)
s.wire(inc, 0, cnt, 1)
s.wire(cnt, 0, tk)
s.wire(tk, 1, store)
s.wire(store, 0, pre, 1)
s.wire(tk, 0, pre)
sq = s.obj(10, 580, (
    f"expr {MX + HALF} + (($f2 + ($f1 % {S})) * $f4 - $f6) * $f5 \\; "
    f"{MY + HALF} - (($f3 + int($f1 / {S}) + 1) * $f4 - $f7) * $f5 \\; "
    f"$f4 * $f5 \\; "
    f"abs(($f2 + $f3 + ($f1 % {S}) + int($f1 / {S})) % 2) \\; $f1"))
# clipped to the window; off it: a point in its corner
OFF = f"$f1 > {MX + W} || $f2 > {MY + W} || $f1 + $f3 < {MX} || $f2 + $f3 < {MY}"
vis = s.obj(10, 620, f"expr if({OFF} \\, {MX} \\, max($f1 \\, {MX})) \\; "
                     f"if({OFF} \\, {MY} \\, max($f2 \\, {MY})) \\; "
                     f"if({OFF} \\, 1 \\, max(1 \\, min($f1 + $f3 \\, {MX + W}) - max($f1 \\, {MX}))) \\; "
                     f"if({OFF} \\, 1 \\, max(1 \\, min($f2 + $f3 \\, {MY + W}) - max($f2 \\, {MY})))")
s.wire(pre, 0, sq)
s.wire(sq, 0, vis, 0)
s.wire(sq, 1, vis, 1)
s.wire(sq, 2, vis, 2)
pk3 = s.obj(10, 700, "pack f f f f s")
mv = s.msg(10, 730, "pos \\$1 \\$2 \\, vis_size \\$3 \\$4 \\, color \\$5")
snd = s.obj(10, 760, "send")
col = s.obj(420, 620, "sel 0")
c0 = s.msg(420, 650, "symbol #e8dcc0")
c1 = s.msg(560, 650, "symbol #a8c090")
mk = s.obj(600, 580, "makefilename \\$0-square-%d")
# right to left: the name, the colour, then the place
s.wire(sq, 4, mk)
s.wire(mk, 0, snd, 1)
s.wire(sq, 3, col)
s.wire(col, 0, c0)
s.wire(col, 1, c1)
s.wire(c0, 0, pk3, 4)
s.wire(c1, 0, pk3, 4)
s.wire(vis, 3, pk3, 3)
s.wire(vis, 2, pk3, 2)
s.wire(vis, 1, pk3, 1)
s.wire(vis, 0, pk3, 0)
s.chain(pk3, mv, snd)

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 760 12;")
m.text(10, 10, "map-navigation.pd - the floor as a map's input device (seed section 2.1): the "
       "floor's contacts over OSC (/niw/contact \\, /niw/contacts/alive: point floor-server.pd's "
       "aggregator port here) -> [niw/navigate] with the chosen paradigm -> a map that pans and "
       "zooms (right) \\, and /niw/nav/pan and /niw/nav/zoom out to the map's display. Crouch and "
       "jump zoom: /niw/nav/zoom from weight-gestures (floor-server.pd sends it to 9002).", 130)
m.text(10, 90, "Headless: pd -nogui -nosound -open map-navigation.pd [-send \"map-navigation-listen "
       "9102\"] ... \\, or as an abstraction: [map-navigation LISTEN OUT-PORT] (0 = default). "
       "Control by message:", 130)
y = 135
for name, what in [
        ("map-navigation-listen PORT", "UDP port for the contacts and /niw/nav/zoom (default 9002)"),
        ("map-navigation-out HOST PORT", "where /niw/nav/pan and /niw/nav/zoom go (default localhost 9003)"),
        ("map-navigation-paradigm NAME", "classic \\, bezel \\, sliding or magic-tape (default bezel)"),
        ("map-navigation-rate HZ", "the contacts' frame rate (default 100)"),
        ("map-navigation-set MESSAGE", "a setting for [niw/navigate]: dwell 0.5 \\, radius 0.3 ..."),
        ("map-navigation-home bang", "back to the map's origin at zoom 1"),
]:
    m.text(20, y, name)
    m.text(320, y, "- " + what, 80)
    y += 22
m.text(10, y + 4, "/niw/nav/pan dx dy (metres of map per second) goes out every frame \\; "
       "/niw/nav/zoom FACTOR when the zoom changes (the new zoom over the old). The console: "
       "one line per setting \\, pivot set and released.", 80)

X, Y = 10, 340
rl = m.obj(X, Y, "r \\$0-listen")
nr = m.obj(X, Y + 30, "netreceive -u -b")
op = m.obj(X, Y + 60, "oscparse")
lt = m.obj(X, Y + 85, "list trim")
rn = m.obj(X, Y + 110, "route niw")
rk = m.obj(X, Y + 135, "route contact contacts nav")
pc = m.obj(X, Y + 170, "list prepend contact")
ra = m.obj(X + 150, Y + 170, "route alive")
pa = m.obj(X + 150, Y + 200, "list prepend alive")
rzm = m.obj(X + 300, Y + 170, "route zoom")
pz = m.obj(X + 300, Y + 200, "list prepend zoom")
t1 = m.obj(X, Y + 230, "list trim")
m.chain(rl, nr, op, lt, rn, rk, pc, t1)
m.wire(rk, 1, ra)
m.wire(ra, 0, pa)
m.wire(pa, 0, t1)
m.wire(rk, 2, rzm)
m.wire(rzm, 0, pz)
m.wire(pz, 0, t1)
rpar = m.obj(X + 300, Y + 230, "r map-navigation-paradigm")
lpar = m.obj(X + 480, Y + 230, "list")
mpar = m.msg(X + 300, Y + 255, "paradigm \\$1")
rset = m.obj(X + 150, Y + 255, "r map-navigation-set")
rrt = m.obj(X + 150, Y + 230, "r \\$0-rate")
nav = m.obj(X, Y + 290, "niw/navigate bezel")
m.chain(rpar, lpar, mpar, nav)
m.wire(rset, 0, nav)
m.wire(rrt, 0, nav)
m.wire(t1, 0, nav)
ro = m.obj(X, Y + 325, "route pan zoom")
m.wire(nav, 0, ro)
spn = m.obj(X, Y + 360, "s \\$0-pan")
m.wire(ro, 0, spn)
# pan out every frame; zoom out as a factor when it changes
ofp = m.obj(X, Y + 395, "oscformat niw nav pan")
m.wire(ro, 0, ofp)
tz = m.obj(X + 150, Y + 360, "t f f")
chg = m.obj(X + 150, Y + 395, "change 1")
szm = m.obj(X + 250, Y + 395, "s \\$0-zoom")
m.wire(ro, 1, chg)
m.wire(chg, 0, tz)
m.wire(tz, 1, szm)
# the factor: new zoom / old zoom: the old one from [f 1], then the new one stored there
tf = m.obj(X + 150, Y + 400, "t f f b")
prev = m.obj(X + 300, Y + 430, "f 1")
old = m.obj(X + 150, Y + 430, "expr $f1 / max($f2 \\, 1e-9)")
m.wire(tz, 0, tf)
m.wire(tf, 2, prev)
m.wire(prev, 0, old, 1)
m.wire(tf, 1, old, 0)
m.wire(tf, 0, prev, 1)
ofz = m.obj(X + 150, Y + 465, "oscformat niw nav zoom")
m.wire(old, 0, ofz)
ns = m.obj(X, Y + 510, "netsend -u -b")
rout = m.obj(X + 200, Y + 510, "r \\$0-out")
m.wire(ofp, 0, ns)
m.wire(ofz, 0, ns)
m.wire(rout, 0, ns)
# the pivot on the console
rpv = m.obj(X + 330, Y + 325, "route pivot release")
mpv = m.msg(X + 330, Y + 360, "pivot set: contact \\$1 at \\$2 \\$3")
mrl = m.msg(X + 500, Y + 390, "pivot released")
prn = m.obj(X + 330, Y + 420, "print map-navigation")
m.wire(nav, 1, rpv)
m.wire(rpv, 0, mpv)
m.wire(rpv, 1, mrl)
m.wire(mpv, 0, prn)
m.wire(mrl, 0, prn)
# home: the view back to the origin, zoom 1 (the navigator's own zoom too)
rh = m.obj(X + 330, Y + 470, "r map-navigation-home")
th = m.obj(X + 330, Y + 500, "t b b")
mh = m.msg(X + 420, Y + 530, "reset")
zx = m.msg(X + 330, Y + 560, "0")
svx = m.obj(X + 330, Y + 590, "v \\$0-vx")
svy = m.obj(X + 420, Y + 590, "v \\$0-vy")
m.wire(rh, 0, th)
m.wire(th, 1, mh)
m.wire(mh, 0, nav)
m.wire(th, 0, zx)
m.wire(zx, 0, svx)
m.wire(zx, 0, svy)
m.sub(X + 520, Y + 560, "settings", settings)
m.sub(X + 520, Y + 590, "view", view)

# the paradigm chooser and the readouts
m.text(MX, MY - 80, "paradigm:")
spar = m.obj(MX - 230, MY - 45, "s map-navigation-paradigm")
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
    m.obj(MX + 80 * (k % S), MY + 80 * (k // S), f"cnv 1 80 80 empty \\$0-square-{k} empty 0 0 0 8 #e8dcc0 #404040 0")
m.obj(MX + HALF - 10, MY + HALF, "cnv 1 21 1 empty empty empty 0 0 0 8 #c00000 #c00000 0")
m.obj(MX + HALF, MY + HALF - 10, "cnv 1 1 21 empty empty empty 0 0 0 8 #c00000 #c00000 0")
m.text(MX, MY + W + 8, "the map: squares of 1 m at zoom 1 (a checkerboard) \\, the view's centre "
       "at the cross", 42)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "map-navigation.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render()))
