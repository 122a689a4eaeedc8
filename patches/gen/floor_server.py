#!/usr/bin/python3
# Writes patches/floor-server.pd: its pressure map has 144 cells and 8 contact markers,
# too many to place by hand. Edit this file, run it, commit both.
#   /usr/bin/python3 patches/gen/floor_server.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from pdpatch import Canvas  # noqa: E402



# ---------------------------------------------------------------- settings (subpatch)
# The ports from the abstraction's arguments (0 = default), and the receivers that
# change them; every change gets one console line.
settings = Canvas("#N canvas 80 80 900 560 settings 0;")
s = settings
s.text(10, 10, "ports: the abstraction's arguments (0 or none = the default) \\, then the "
       "floor-server-* receivers. Each change prints one line.", 100)
lb = s.obj(10, 50, "loadbang")
tb = s.obj(10, 80, "t b b b")
a1 = s.obj(10, 120, "f \\$1")
s1 = s.obj(10, 145, "sel 0")
d1 = s.msg(10, 170, "9000")
rl = s.obj(80, 170, "r floor-server-listen")
ml = s.msg(10, 210, "listen \\$1")
sl = s.obj(10, 240, "s \\$0-listen")
pl = s.msg(120, 210, "listening on port \\$1 for /niw/floor/frame and /niw/floor/tile")
pr = s.obj(120, 500, "print floor-server")
s.wire(lb, 0, tb)
s.wire(tb, 2, a1)
s.chain(a1, s1, d1, ml, sl)
s.wire(s1, 1, ml)
s.wire(rl, 0, ml)
for src in (s1, d1, rl):
    s.wire(src, 1 if src == s1 else 0, pl)
s.wire(pl, 0, pr)


def connection(x, trigger_outlet, argn, default_port, receiver, send, label):
    """A [netsend] target: the abstraction argument or the default port on localhost, and
    a receiver HOST PORT that reconnects (disconnect first)."""
    a = s.obj(x, 120, f"f \\${argn}")
    z = s.obj(x, 145, "sel 0")
    d = s.msg(x, 170, f"{default_port}")
    m = s.msg(x, 195, "localhost \\$1")
    r = s.obj(x + 110, 195, f"r {receiver}")
    lst = s.obj(x, 225, "list")
    t = s.obj(x, 250, "t a a b")
    c = s.msg(x, 310, "connect \\$1 \\$2")
    disc = s.msg(x + 120, 280, "disconnect")
    p = s.msg(x + 40, 340, f"{label} to \\$1:\\$2")
    out = s.obj(x, 400, f"s {send}")
    s.wire(tb, trigger_outlet, a)
    s.chain(a, z, d, m, lst, t)
    s.wire(z, 1, m)
    s.wire(r, 0, lst)
    s.wire(t, 2, disc)
    s.wire(t, 1, p)
    s.wire(t, 0, c)
    s.wire(c, 0, out)
    s.wire(disc, 0, out)
    s.wire(p, 0, pr)


connection(300, 1, 2, 9001, "floor-server-aggregator", "\\$0-aggregator", "/niw/contact and /niw/contacts/alive")
connection(600, 0, 3, 3333, "floor-server-tuio", "\\$0-tuio", "TUIO /tuio/2Dcur")
rr = s.obj(10, 300, "r floor-server-rate")
mr = s.msg(10, 325, "rate \\$1")
sr = s.obj(10, 350, "s \\$0-rate")
s.chain(rr, mr, sr)

# ---------------------------------------------------------------- status (subpatch)
status = Canvas("#N canvas 80 80 1000 560 status 0;")
s = status
s.text(10, 10, "one console line from the counters of [niw/floor] and [niw/contacts]: on "
       "floor-server-status \\, when a stream starts \\, every 10 s while it runs \\, and when "
       "it stops (no frame for 1 s)", 120)
rs = s.obj(10, 60, "r floor-server-status")
st = s.obj(10, 90, "t b b")
ms = s.msg(60, 120, "status")
sst = s.obj(60, 150, "s \\$0-status-request")
rf = s.obj(200, 180, "r \\$0-floor-status")
rc = s.obj(700, 180, "r \\$0-contacts-status")
route_f = s.obj(200, 210, "route frames lost late badlength nonfinite malformed unknown incomplete")
route_c = s.obj(700, 210, "route contacts nextid")
ff = s.obj(10, 250, "f")
pk = s.obj(10, 290, "pack f f f f f f f f f f")
line = s.msg(10, 320, "frames \\$1 lost \\$2 late \\$3 badlength \\$4 nonfinite \\$5 malformed \\$6 "
             "unknown \\$7 incomplete \\$8 contacts \\$9 nextid \\$10")
pr = s.obj(10, 500, "print floor-server")
s.wire(rs, 0, st)
s.wire(st, 1, ms)
s.wire(ms, 0, sst)
s.wire(st, 0, ff)
s.wire(rf, 0, route_f)
s.wire(rc, 0, route_c)
s.wire(route_f, 0, ff, 1)
for k in range(1, 8):
    s.wire(route_f, k, pk, k)
s.wire(route_c, 0, pk, 8)
s.wire(route_c, 1, pk, 9)
s.chain(ff, pk, line, pr)
# stream start / stop / every 10 s
rn = s.obj(500, 60, "r \\$0-frame-number")
tn = s.obj(500, 90, "t b b")
dl = s.obj(500, 120, "delay 1000")
sp = s.obj(600, 120, "spigot 1")
tstart = s.obj(600, 150, "t b b")
m0 = s.msg(600, 400, "0")
mstart = s.msg(660, 400, "stream started")
tstop = s.obj(500, 150, "t b b b")
m1 = s.msg(520, 430, "1")
mstop = s.msg(450, 400, "stream stopped")
status_now = s.obj(360, 60, "s floor-server-status")
met = s.obj(800, 60, "metro 10000")
lb2 = s.obj(800, 30, "loadbang")
running = s.obj(800, 90, "spigot 0")
m1b = s.msg(880, 60, "1")
m0b = s.msg(920, 60, "0")
sst2 = s.obj(800, 120, "s floor-server-status")
s.wire(rn, 0, tn)
s.wire(tn, 0, dl)
s.wire(tn, 1, sp)
s.wire(sp, 0, tstart)
s.wire(tstart, 1, mstart)
s.wire(tstart, 1, m1b)
s.wire(tstart, 0, m0)
s.wire(m0, 0, sp, 1)
s.wire(mstart, 0, pr)
s.wire(dl, 0, tstop)
s.wire(tstop, 2, mstop)
# a stream that stops may be the end of a session: the next user's weight is estimated anew
reweigh = s.msg(330, 430, "\\; weight-gestures-dtw weight auto")
s.wire(tstop, 2, reweigh)
s.wire(tstop, 1, status_now)
s.wire(tstop, 0, m1)
s.wire(tstop, 0, m0b)
s.wire(m1, 0, sp, 1)
s.wire(m1b, 0, running, 1)
s.wire(m0b, 0, running, 1)
s.wire(mstop, 0, pr)
s.wire(lb2, 0, met)
s.wire(met, 0, running)
s.wire(running, 0, sst2)

# ---------------------------------------------------------------- map driver (subpatch)
MX, MY, C = 600, 350, 24  # the map's place on the main canvas, cell size
driver = Canvas("#N canvas 80 80 1000 640 map-driver 0;")
s = driver
s.text(10, 10, "20 times a second: the latest filtered frame colours the 144 cells (white 0 N "
       "to red 250 N and more) \\, and the next frame's contacts move the markers (a marker "
       "per contact \\, labelled with its id \\; the rest shrink away). Drawing costs nothing "
       "when pd runs without its GUI.", 110)
lb = s.obj(10, 80, "loadbang")
tick = s.obj(10, 110, "metro 50")
rfr = s.obj(200, 80, "r \\$0-frame")
fs = s.obj(200, 140, "list store")
ase = s.obj(200, 170, "array set \\$0-map")
arr = s.add("#N canvas 0 50 450 250 (subpatch) 0;\n#X array \\$0-map 144 float 0;\n"
            "#X coords 0 400 144 0 200 140 1 0 0;\n#X restore 700 440 graph;")
td = s.obj(10, 140, "t b b b")
m144 = s.msg(10, 200, "144")
un = s.obj(10, 230, "until")
cnt = s.obj(10, 260, "f")
inc = s.obj(50, 260, "+ 1")
z = s.msg(60, 200, "0")
tff = s.obj(10, 290, "t f f")
mk = s.obj(110, 320, "makefilename \\$0-cell-%d")
tr = s.obj(10, 320, "tabread \\$0-map")
ex = s.obj(10, 350, "expr int(255*(1 - min(max($f1/250 \\, 0) \\, 1)))*257")
mfc = s.obj(10, 375, "makefilename #ff%04x")
mc = s.msg(10, 400, "color \\$1")
snd = s.obj(10, 430, "send")
s.chain(lb, tick, td)
s.wire(rfr, 0, fs, 1)
s.wire(td, 2, fs)
s.wire(fs, 0, ase)
s.wire(td, 1, z)
s.wire(z, 0, cnt, 1)
s.wire(td, 0, m144)
s.chain(m144, un, cnt, inc)
s.wire(inc, 0, cnt, 1)
s.wire(cnt, 0, tff)
s.wire(tff, 1, mk)
s.wire(mk, 0, snd, 1)
s.chain(tff, tr, ex, mfc, mc, snd)
# markers
KX = 420
open_ = s.msg(KX + 250, 110, "1")
rcs = s.obj(KX, 80, "r \\$0-contacts")
gate_ = s.obj(KX, 140, "spigot")
rk = s.obj(KX, 170, "route frame contact alive")
z2 = s.msg(KX, 200, "0")
tc = s.obj(KX + 90, 200, "t l b")
ckf = s.obj(KX + 90, 320, "f")
cki = s.obj(KX + 130, 350, "+ 1")
clamp = s.obj(KX + 200, 320, "min 7")
mkm = s.obj(KX + 200, 350, "makefilename \\$0-mark-%d")
un2 = s.obj(KX + 90, 230, "unpack f f f")
pxe = s.obj(KX + 90, 260, f"expr {MX} + $f2 / 1.8288 * {12 * C} - 7 \\; {MY + 12 * C} - $f3 / 1.8288 * {12 * C} - 7 \\; $f1")
mf = s.obj(KX + 330, 290, "makefilename %d")
pk3 = s.obj(KX + 90, 380, "pack f f s")
msgp = s.msg(KX + 90, 410, "vis_size 14 14 \\, pos \\$1 \\$2 \\, label \\$3")
snd2 = s.obj(KX + 90, 440, "send")
ta = s.obj(KX + 400, 200, "t b b")
hide_n = s.obj(KX + 400, 230, "f")
hide_loop = s.obj(KX + 400, 260, "expr max(8 - $f1 \\, 0)")
msg0 = s.msg(KX + 490, 230, "0")
un3 = s.obj(KX + 400, 290, "until")
hk = s.obj(KX + 400, 320, "f")
hki = s.obj(KX + 450, 320, "+ 1")
thk = s.obj(KX + 400, 350, "t b f")
mkh = s.obj(KX + 490, 380, "makefilename \\$0-mark-%d")
mh = s.msg(KX + 400, 410, "vis_size 1 1 \\, label empty")
snd3 = s.obj(KX + 400, 440, "send")
s.wire(tick, 0, open_)
s.wire(open_, 0, gate_, 1)
s.chain(rcs, gate_, rk, z2)
s.wire(z2, 0, ckf, 1)
s.wire(z2, 0, hide_n, 1)
s.wire(rk, 1, tc)
s.wire(tc, 1, ckf)
s.wire(ckf, 0, cki)
s.wire(cki, 0, ckf, 1)
s.wire(cki, 0, hide_n, 1)
s.chain(ckf, clamp, mkm)
s.wire(mkm, 0, snd2, 1)
s.wire(tc, 0, un2)
for k in range(3):
    s.wire(un2, k, pxe, k)
s.wire(pxe, 2, mf)
s.wire(mf, 0, pk3, 2)
s.wire(pxe, 1, pk3, 1)
s.wire(pxe, 0, pk3, 0)
s.chain(pk3, msgp, snd2)
s.wire(rk, 2, ta)
s.wire(ta, 1, hide_n)
s.wire(hide_n, 0, hk, 1)
s.chain(hide_n, hide_loop, un3, hk, hki)
s.wire(hki, 0, hk, 1)
s.wire(hk, 0, thk)
s.wire(thk, 1, mkh)
s.wire(mkh, 0, snd3, 1)
s.chain(thk, mh, snd3)
s.wire(ta, 0, msg0)
s.wire(msg0, 0, gate_, 1)

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 760 12;")
m.text(10, 10, "floor-server.pd - the floor's data server (seed section 1): raw force frames "
       "over OSC -> [niw/floor] (filters \\, features) -> [niw/contacts] (contact points with "
       "persistent ids) -> /niw/contact and /niw/contacts/alive to the aggregator \\, and TUIO "
       "1.1 cursors to any TUIO client", 130)
m.text(10, 55, "Headless: pd -nogui -nosound -open floor-server.pd [-send \"floor-server-listen "
       "9100\"] ... \\, or as an abstraction: [floor-server LISTEN AGGREGATOR-PORT TUIO-PORT] "
       "(0 = default). Control by message:", 130)
y = 100
for name, what in [
        ("floor-server-listen PORT", "UDP port for /niw/floor/frame and /niw/floor/tile (default 9000)"),
        ("floor-server-aggregator HOST PORT", "where /niw/contact and /niw/contacts/alive go (default localhost 9001)"),
        ("floor-server-tuio HOST PORT", "where the TUIO bundles go (default localhost 3333)"),
        ("floor-server-rate HZ", "the frame rate for the filters and TUIO velocities (default 100)"),
        ("floor-server-filter MESSAGE", "a setting for [niw/floor]: median 5 \\, lowpass 20 \\, tare ..."),
        ("floor-server-contacts MESSAGE", "a setting for [niw/contacts]: threshold 30 \\, reach 0.3 ..."),
        ("floor-server-status bang", "one status line on the console now"),
]:
    m.text(20, y, name)
    m.text(320, y, "- " + what, 80)
    y += 22
m.text(10, y + 4, "The console: one line per setting \\, and frames N lost N late N badlength N "
       "nonfinite N malformed N unknown N incomplete N contacts N nextid N when a stream starts "
       "\\, every 10 s while it runs \\, and when it stops.", 130)

X, Y = 10, 320
m.text(X, Y - 25, "the chain")
rl = m.obj(X, Y, "r \\$0-listen")
nr = m.obj(X, Y + 30, "netreceive -u -b")
op0 = m.obj(X, Y + 60, "list prepend osc")
op = m.obj(X, Y + 85, "list trim")
m.text(X + 150, Y + 45, "[niw/floor] reads the OSC bytes itself: [oscparse] would print a "
       "line for every malformed packet \\, [niw/floor] counts them and reports at most once "
       "a second", 44)
rfs = m.obj(X + 150, Y + 115, "r floor-server-filter")
rrt = m.obj(X + 480, Y + 115, "r \\$0-rate")
fl = m.obj(X, Y + 145, "niw/floor")
sfn = m.obj(X + 140, Y + 180, "s \\$0-frame-number")
sfr = m.obj(X + 300, Y + 180, "s \\$0-frame")
sfs = m.obj(X + 300, Y + 210, "s \\$0-floor-status")
rcs = m.obj(X + 150, Y + 215, "r floor-server-contacts")
ct = m.obj(X, Y + 245, "niw/contacts")
scs = m.obj(X + 300, Y + 275, "s \\$0-contacts-status")
rsq = m.obj(X + 320, Y + 115, "r \\$0-status-request")
tt = m.obj(X, Y + 280, "t a a a")
sct = m.obj(X + 170, Y + 310, "s \\$0-contacts")
tu = m.obj(X, Y + 320, "niw/tuio")
ro = m.obj(X + 90, Y + 350, "route contact alive")
of1 = m.obj(X + 90, Y + 380, "oscformat -f ifff niw contact")
of2 = m.obj(X + 250, Y + 410, f"oscformat -f {'i' * 64} niw contacts alive, f 24")
rag = m.obj(X + 200, Y + 470, "r \\$0-aggregator")
na = m.obj(X + 90, Y + 500, "netsend -u -b")
rtu = m.obj(X + 10, Y + 440, "r \\$0-tuio")
nt = m.obj(X, Y + 500, "netsend -u -b")
m.text(X + 450, Y + 380, "(ids as OSC ints \\; [oscformat] sends floats after the 64th)", 22)
m.chain(rl, nr, op0, op, fl)
m.wire(rfs, 0, fl)
m.wire(rrt, 0, fl)
m.wire(rrt, 0, tu)
m.wire(rsq, 0, fl)
m.wire(rsq, 0, ct)
m.wire(fl, 0, ct, 0)
m.wire(fl, 1, ct, 1)
m.wire(fl, 1, sfn)
m.wire(fl, 0, sfr)
m.wire(fl, 3, sfs)
m.wire(rcs, 0, ct)
m.wire(ct, 1, scs)
m.wire(ct, 0, tt)
m.wire(tt, 0, tu)
m.wire(tt, 1, ro)
m.wire(tt, 2, sct)
m.wire(ro, 0, of1)
m.wire(ro, 1, of2)
m.wire(of1, 0, na)
m.wire(of2, 0, na)
m.wire(rag, 0, na)
m.wire(tu, 0, nt)
m.wire(rtu, 0, nt)
rt = m.obj(X + 330, Y + 500, "route total")
wg = m.obj(X + 330, Y + 530, "weight-gestures 0")
m.text(X + 330, Y + 560, "crouch and jump zoom: /niw/gesture and /niw/nav/zoom to the clients (9002 \\; weight-gestures-osc HOST PORT)", 28)
m.wire(fl, 2, rt)
m.wire(rt, 0, wg)
m.sub(X, Y + 560, "settings", settings)
m.sub(X + 110, Y + 560, "status", status)
m.sub(X + 200, Y + 560, "map-driver", driver)
m.text(X, Y + 595, "ports \\, console lines \\, drawing", 40)

# the pressure map: 12 x 12 sensor cells, 2 x 2 per tile, y up
m.text(MX, MY - 50, "the pressure map: the 12 x 12 sensors (2 x 2 per tile \\, y up) \\, white 0 "
       "to red 250 N and more \\, and the contacts with their ids", 42)
for i in range(12):
    for j in range(12):
        k = 12 * i + j
        m.obj(MX + j * C, MY + (11 - i) * C,
              f"cnv 1 {C - 1} {C - 1} empty \\$0-cell-{k} empty 0 0 0 8 #fcfcfc #404040 0")
for t in range(7):  # tile edges every two cells
    m.obj(MX + 2 * t * C - 1, MY, f"cnv 1 1 {12 * C} empty empty empty 0 0 0 8 #000000 #000000 0")
    m.obj(MX, MY + 2 * t * C - 1, f"cnv 1 {12 * C} 1 empty empty empty 0 0 0 8 #000000 #000000 0")
for k in range(8):
    m.obj(MX + 12 * C + 20, MY + 20 * k, f"cnv 1 1 1 empty \\$0-mark-{k} empty 16 6 0 12 #0000ff #0000ff 0")
m.text(MX, MY + 12 * C + 5, "(0 \\, 0) at the bottom left \\, x to the right \\; a tile is 0.3048 m", 42)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "floor-server.pd")
with open(path, "w") as f:
    f.write(m.render())
