#!/usr/bin/python3
# Writes patches/floor-server.pd: its pressure map has 144 cells and 8 contact markers,
# too many to place by hand. Edit this file, run it, commit both.
#   /usr/bin/python3 patches/gen/floor_server.py
import os

out = []
n = 0


def obj(line):
    """Adds one box (or a whole subpatch) and returns its index."""
    global n
    out.append(line)
    n += 1
    return n - 1


def text(x, y, s, width=None):
    return obj(f"#X text {x} {y} {s}" + (f", f {width};" if width else ";"))


links = []


def wire(a, outlet, b, inlet):
    links.append(f"#X connect {a} {outlet} {b} {inlet};")


out.append("#N canvas 30 30 1180 860 12;")
text(10, 10, "floor-server.pd - the floor's data server (seed section 1): raw force frames "
     "over OSC -> [niw/floor] (filters \\, features) -> [niw/contacts] (contact points with "
     "persistent ids) -> /niw/contact and /niw/contacts/alive to the aggregator and TUIO "
     "1.1 cursors to any TUIO client", 150)
text(10, 55, "Headless: pd -nogui -nosound -open floor-server.pd [-send \"floor-server-listen "
     "9100\"] ... or as an abstraction: [floor-server LISTEN AGGREGATOR-PORT TUIO-PORT] "
     "(0 = default). Control by message:", 150)
y = 100
for name, what in [
        ("floor-server-listen PORT", "UDP port for /niw/floor/frame and /niw/floor/tile (default 9000)"),
        ("floor-server-aggregator HOST PORT", "where /niw/contact and /niw/contacts/alive go (default localhost 9001)"),
        ("floor-server-tuio HOST PORT", "where the TUIO bundles go (default localhost 3333)"),
        ("floor-server-rate HZ", "the frame rate for the filters and TUIO velocities (default 100)"),
        ("floor-server-filter MESSAGE", "a filter setting for [niw/floor]: median 5 \\, lowpass 20 \\, tare ..."),
        ("floor-server-contacts MESSAGE", "a setting for [niw/contacts]: threshold 30 \\, reach 0.3 ..."),
        ("floor-server-status bang", "one status line on the console now"),
]:
    text(20, y, name)
    text(330, y, "- " + what, 80)
    y += 22
text(10, y + 4, "The console gets one line when a stream starts \\, every 10 s while it runs \\, "
     "and when it stops (no frame for 1 s): floor-server: frames N lost N late N badlength N "
     "nonfinite N malformed N unknown N incomplete N contacts N nextid N", 150)

# --- the chain (left column)
X, Y = 10, 330
text(X, Y - 25, "the chain")
lb = obj(f"#X obj {X} {Y} loadbang;")
args = obj(f"#X obj {X} {Y + 30} t b b b b;")
# defaults from the arguments (0 or none = default)
a1 = obj(f"#X obj {X} {Y + 60} f \\$1;")
s1 = obj(f"#X obj {X} {Y + 85} sel 0;")
d1 = obj(f"#X msg {X} {Y + 110} 9000;")
rl = obj(f"#X obj {X + 80} {Y + 110} r floor-server-listen;")
ml = obj(f"#X msg {X} {Y + 140} listen \\$1;")
pl = obj(f"#X msg {X + 100} {Y + 140} listening on port \\$1 for /niw/floor/frame and /niw/floor/tile;")
pr = obj(f"#X obj {X + 100} {Y + 170} print floor-server;")
nr = obj(f"#X obj {X} {Y + 200} netreceive -u -b;")
op0 = obj(f"#X obj {X} {Y + 230} list prepend osc;")
op = obj(f"#X obj {X} {Y + 255} list trim;")
text(X + 120, Y + 195, "[niw/floor] reads the OSC bytes itself: [oscparse] would print one error line per malformed packet \\, [niw/floor] counts them and reports at most once a second", 36)
rf = obj(f"#X obj {X + 90} {Y + 260} r floor-server-filter;")
fl = obj(f"#X obj {X} {Y + 285} niw/floor;")
rc = obj(f"#X obj {X + 140} {Y + 290} r floor-server-contacts;")
ct = obj(f"#X obj {X} {Y + 315} niw/contacts;")
tt = obj(f"#X obj {X} {Y + 345} t a a a;")
tu = obj(f"#X obj {X} {Y + 375} niw/tuio;")
ro = obj(f"#X obj {X + 120} {Y + 390} route contact alive;")
of1 = obj(f"#X obj {X + 120} {Y + 420} oscformat -f ifff niw contact;")
of2 = obj(f"#X obj {X + 240} {Y + 450} oscformat -f {'i' * 64} niw contacts alive, f 30;")
na = obj(f"#X obj {X + 120} {Y + 510} netsend -u -b;")
nt = obj(f"#X obj {X} {Y + 510} netsend -u -b;")
wire(lb, 0, args, 0)
wire(args, 3, a1, 0)
wire(a1, 0, s1, 0)
wire(s1, 0, d1, 0)
wire(s1, 1, ml, 0)
wire(d1, 0, ml, 0)
wire(rl, 0, ml, 0)
wire(s1, 1, pl, 0)
wire(d1, 0, pl, 0)
wire(rl, 0, pl, 0)
wire(pl, 0, pr, 0)
wire(ml, 0, nr, 0)
wire(nr, 0, op0, 0)
wire(op0, 0, op, 0)
wire(op, 0, fl, 0)
wire(rf, 0, fl, 0)
wire(fl, 0, ct, 0)
wire(fl, 1, ct, 1)
wire(rc, 0, ct, 0)
wire(ct, 0, tt, 0)
wire(tt, 0, tu, 0)
wire(tt, 1, ro, 0)
wire(ro, 0, of1, 0)
wire(ro, 1, of2, 0)
wire(of1, 0, na, 0)
wire(of2, 0, na, 0)
wire(tu, 0, nt, 0)


def connection(x, y, trigger_outlet, argn, default_port, receiver, label):
    """[netsend] target: the abstraction argument or the default port on localhost, and a
    receiver HOST PORT that reconnects."""
    a = obj(f"#X obj {x} {y} f \\${argn};")
    s = obj(f"#X obj {x} {y + 25} sel 0;")
    d = obj(f"#X msg {x} {y + 50} {default_port};")
    m = obj(f"#X msg {x} {y + 75} localhost \\$1;")
    r = obj(f"#X obj {x + 140} {y + 75} r {receiver};")
    lst = obj(f"#X obj {x} {y + 100} list;")
    t = obj(f"#X obj {x} {y + 125} t a a b;")
    disc = obj(f"#X msg {x + 150} {y + 150} disconnect;")
    c = obj(f"#X msg {x} {y + 150} connect \\$1 \\$2;")
    p = obj(f"#X msg {x + 50} {y + 175} {label} to \\$1:\\$2;")
    wire(args, trigger_outlet, a, 0)
    wire(a, 0, s, 0)
    wire(s, 0, d, 0)
    wire(s, 1, m, 0)
    wire(d, 0, m, 0)
    wire(m, 0, lst, 0)
    wire(r, 0, lst, 0)
    wire(lst, 0, t, 0)
    wire(t, 2, disc, 0)
    wire(t, 1, p, 0)
    wire(t, 0, c, 0)
    wire(p, 0, pr, 0)
    return c, disc


c_agg, d_agg = connection(X + 450, Y + 10, 2, 2, 9001, "floor-server-aggregator",
                          "/niw/contact and /niw/contacts/alive")
wire(c_agg, 0, na, 0)
wire(d_agg, 0, na, 0)
c_tu, d_tu = connection(X + 450, Y + 200, 1, 3, 3333, "floor-server-tuio", "TUIO /tuio/2Dcur")
wire(c_tu, 0, nt, 0)
wire(d_tu, 0, nt, 0)

rr = obj(f"#X obj {X + 240} {Y + 300} r floor-server-rate;")
mr = obj(f"#X msg {X + 240} {Y + 325} rate \\$1;")
wire(rr, 0, mr, 0)
wire(mr, 0, fl, 0)
wire(mr, 0, tu, 0)

# --- status: counters of both objects into one line
SX, SY = 10, 880
text(SX, SY - 25, "status: one line from the counters of [niw/floor] and [niw/contacts]")
rs = obj(f"#X obj {SX} {SY} r floor-server-status;")
st = obj(f"#X obj {SX} {SY + 30} t b b;")
ms = obj(f"#X msg {SX + 60} {SY + 60} status;")
route_f = obj(f"#X obj {SX + 60} {SY + 120} route frames lost late badlength nonfinite malformed unknown incomplete;")
route_c = obj(f"#X obj {SX + 660} {SY + 120} route contacts nextid;")
ff = obj(f"#X obj {SX} {SY + 160} f;")
pk = obj(f"#X obj {SX} {SY + 200} pack f f f f f f f f f f;")
line = obj(f"#X msg {SX} {SY + 230} frames \\$1 lost \\$2 late \\$3 badlength \\$4 nonfinite \\$5 "
           f"malformed \\$6 unknown \\$7 incomplete \\$8 contacts \\$9 nextid \\$10;")
wire(rs, 0, st, 0)
wire(st, 1, ms, 0)
wire(st, 0, ff, 0)
wire(ms, 0, fl, 0)
wire(ms, 0, ct, 0)
wire(fl, 3, route_f, 0)
wire(ct, 1, route_c, 0)
wire(route_f, 0, ff, 1)
for k in range(1, 8):
    wire(route_f, k, pk, k)
wire(route_c, 0, pk, 8)
wire(route_c, 1, pk, 9)
wire(ff, 0, pk, 0)
wire(pk, 0, line, 0)
wire(line, 0, pr, 0)

# stream start / stop / every 10 s
WX, WY = 450, 620
text(WX, WY - 25, "stream start \\, stop (1 s without a frame) \\, and every 10 s")
tn = obj(f"#X obj {WX} {WY} t b b;")
dl = obj(f"#X obj {WX} {WY + 30} delay 1000;")
sp = obj(f"#X obj {WX + 100} {WY + 30} spigot 1;")
tstart = obj(f"#X obj {WX + 100} {WY + 60} t b b;")
m0 = obj(f"#X msg {WX + 100} {WY + 90} 0;")
mstart = obj(f"#X msg {WX + 160} {WY + 90} stream started;")
tstop = obj(f"#X obj {WX} {WY + 60} t b b b;")
m1 = obj(f"#X msg {WX + 20} {WY + 150} 1;")
mstop = obj(f"#X msg {WX + 60} {WY + 120} stream stopped;")
sst = obj(f"#X obj {WX} {WY + 180} s floor-server-status;")
met = obj(f"#X obj {WX + 330} {WY + 30} metro 10000;")
running = obj(f"#X obj {WX + 330} {WY + 60} spigot 0;")
m1b = obj(f"#X msg {WX + 400} {WY + 30} 1;")
m0b = obj(f"#X msg {WX + 440} {WY + 30} 0;")
wire(fl, 1, tn, 0)
wire(tn, 0, dl, 0)
wire(tn, 1, sp, 0)
wire(sp, 0, tstart, 0)
wire(tstart, 1, mstart, 0)
wire(tstart, 1, m1b, 0)
wire(tstart, 0, m0, 0)
wire(m0, 0, sp, 1)
wire(mstart, 0, pr, 0)
wire(dl, 0, tstop, 0)
wire(tstop, 2, mstop, 0)
wire(tstop, 1, sst, 0)
wire(tstop, 0, m1, 0)
wire(tstop, 0, m0b, 0)
wire(m1, 0, sp, 1)
wire(m1b, 0, running, 1)
wire(m0b, 0, running, 1)
wire(mstop, 0, pr, 0)
wire(lb, 0, met, 0)
wire(met, 0, running, 0)
wire(running, 0, sst, 0)

# --- the pressure map (right): 12 x 12 sensor cells, 2 x 2 per tile, y up
MX, MY, C = 840, 330, 24
text(MX, MY - 50, "the pressure map: 12 x 12 sensors (2 x 2 per tile \\, y up) \\, white 0 to red "
     "250 N and more \\, contacts with their ids \\; redrawn 20 times a second", 42)
for i in range(12):
    for j in range(12):
        k = 12 * i + j
        x = MX + j * C
        yy = MY + (11 - i) * C
        obj(f"#X obj {x} {yy} cnv 1 {C - 1} {C - 1} empty \\$0-cell-{k} empty 0 0 0 8 #fcfcfc #404040 0;")
# tile grid lines every two cells
for t in range(7):
    obj(f"#X obj {MX + 2 * t * C - 1} {MY} cnv 1 1 {12 * C} empty empty empty 0 0 0 8 #000000 #000000 0;")
    obj(f"#X obj {MX} {MY + 2 * t * C - 1} cnv 1 {12 * C} 1 empty empty empty 0 0 0 8 #000000 #000000 0;")
text(MX, MY + 12 * C + 5, "x ->  (0 \\, 0) at the bottom left \\, 0.3048 m a tile", 42)
markers = []
for k in range(8):
    markers.append(obj(f"#X obj {MX + 12 * C + 20} {MY + 20 * k} cnv 1 1 1 empty \\$0-mark-{k} empty 16 6 0 12 #0000ff #0000ff 0;"))

# map driver: 20 Hz ticks; each tick draws the latest frame and the next frame's contacts
DX, DY = 450, 850
text(DX, DY - 25, "map driver")
tick = obj(f"#X obj {DX} {DY} metro 50;")
fs = obj(f"#X obj {DX + 100} {DY} list store;")
arr = obj(f"#N canvas 0 50 450 250 (subpatch) 0;\n#X array \\$0-map 144 float 0;\n#X coords 0 400 144 0 200 140 1 0 0;\n#X restore {DX + 400} {DY + 300} graph;")
ase = obj(f"#X obj {DX + 100} {DY + 60} array set \\$0-map;")
td = obj(f"#X obj {DX} {DY + 30} t b b b;")
m144 = obj(f"#X msg {DX} {DY + 60} 144;")
un = obj(f"#X obj {DX} {DY + 90} until;")
cnt = obj(f"#X obj {DX} {DY + 120} f;")
inc = obj(f"#X obj {DX + 40} {DY + 120} + 1;")
z = obj(f"#X msg {DX + 60} {DY + 90} 0;")
tff = obj(f"#X obj {DX} {DY + 150} t f f;")
mk = obj(f"#X obj {DX + 100} {DY + 180} makefilename \\$0-cell-%d;")
tr = obj(f"#X obj {DX} {DY + 180} tabread \\$0-map;")
ex = obj(f"#X obj {DX} {DY + 210} expr -1 - (63*4096 + int(63*(1 - min(max($f1/250 \\, 0) \\, 1)))*65);")
mc = obj(f"#X msg {DX} {DY + 240} color \\$1;")
snd = obj(f"#X obj {DX} {DY + 270} send;")
wire(lb, 0, tick, 0)
wire(fl, 0, fs, 1)
wire(tick, 0, td, 0)
wire(td, 2, fs, 0)
wire(fs, 0, ase, 0)
wire(td, 1, z, 0)
wire(z, 0, cnt, 1)
wire(td, 0, m144, 0)
wire(m144, 0, un, 0)
wire(un, 0, cnt, 0)
wire(cnt, 0, inc, 0)
wire(inc, 0, cnt, 1)
wire(cnt, 0, tff, 0)
wire(tff, 1, mk, 0)
wire(mk, 0, snd, 1)
wire(tff, 0, tr, 0)
wire(tr, 0, ex, 0)
wire(ex, 0, mc, 0)
wire(mc, 0, snd, 0)

# markers: after a tick, the next frame's contacts move markers 0, 1, ... and alive hides the rest
KX, KY = 840, 700
text(KX, KY - 25, "contact markers")
open_ = obj(f"#X msg {KX + 250} {KY} 1;")
gate_ = obj(f"#X obj {KX} {KY + 30} spigot;")
rk = obj(f"#X obj {KX} {KY + 60} route frame contact alive;")
z2 = obj(f"#X msg {KX} {KY + 90} 0;")
ckf = obj(f"#X obj {KX + 90} {KY + 210} f;")
cki = obj(f"#X obj {KX + 130} {KY + 240} + 1;")
tc = obj(f"#X obj {KX + 90} {KY + 90} t l b;")
un2 = obj(f"#X obj {KX + 90} {KY + 120} unpack f f f;")
pxe = obj(f"#X obj {KX + 90} {KY + 150} expr {MX} + $f2 / 1.8288 * {12 * C} - 7 \\; {MY + 12 * C} - $f3 / 1.8288 * {12 * C} - 7 \\; $f1;")
msgp = obj(f"#X msg {KX + 90} {KY + 270} vis_size 14 14 \\, pos \\$1 \\$2 \\, label \\$3;")
pk3 = obj(f"#X obj {KX + 90} {KY + 240} pack f f s;")
mf = obj(f"#X obj {KX + 330} {KY + 180} makefilename %d;")
clamp = obj(f"#X obj {KX + 200} {KY + 210} min 7;")
mkm = obj(f"#X obj {KX + 200} {KY + 240} makefilename \\$0-mark-%d;")
snd2 = obj(f"#X obj {KX + 90} {KY + 300} send;")
# alive: hide markers from the counter on, then close the gate
ta = obj(f"#X obj {KX + 330} {KY + 90} t b b;")
hide_n = obj(f"#X obj {KX + 330} {KY + 120} f;")
hide_loop = obj(f"#X obj {KX + 330} {KY + 150} expr max(8 - $f1 \\, 0);")
msg0 = obj(f"#X msg {KX + 420} {KY + 120} 0;")
wire(tick, 0, open_, 0)
wire(open_, 0, gate_, 1)
wire(ct, 0, gate_, 0)
wire(gate_, 0, rk, 0)
wire(rk, 0, z2, 0)
wire(z2, 0, ckf, 1)
wire(rk, 1, tc, 0)
wire(tc, 1, ckf, 0)
wire(ckf, 0, cki, 0)
wire(cki, 0, ckf, 1)
wire(ckf, 0, clamp, 0)
wire(clamp, 0, mkm, 0)
wire(mkm, 0, snd2, 1)
wire(tc, 0, un2, 0)
wire(un2, 0, pxe, 0)
wire(un2, 1, pxe, 1)
wire(un2, 2, pxe, 2)
wire(pxe, 2, mf, 0)
wire(mf, 0, pk3, 2)
wire(pxe, 1, pk3, 1)
wire(pxe, 0, pk3, 0)
wire(pk3, 0, msgp, 0)
wire(msgp, 0, snd2, 0)
# hiding: [until] over the markers left; each gets vis_size 1 1 and an empty label
un3 = obj(f"#X obj {KX + 330} {KY + 210} until;")
hk = obj(f"#X obj {KX + 330} {KY + 240} f;")
hki = obj(f"#X obj {KX + 380} {KY + 240} + 1;")
thk = obj(f"#X obj {KX + 330} {KY + 270} t b f;")
mkh = obj(f"#X obj {KX + 420} {KY + 300} makefilename \\$0-mark-%d;")
mh = obj(f"#X msg {KX + 330} {KY + 330} vis_size 1 1 \\, label empty;")
snd3 = obj(f"#X obj {KX + 330} {KY + 360} send;")
wire(rk, 2, ta, 0)
wire(ta, 1, hide_n, 0)
wire(cki, 0, hide_n, 1)
wire(z2, 0, hide_n, 1)
wire(hide_n, 0, hk, 1)
wire(hide_n, 0, hide_loop, 0)
wire(hide_loop, 0, un3, 0)
wire(un3, 0, hk, 0)
wire(hk, 0, hki, 0)
wire(hki, 0, hk, 1)
wire(hk, 0, thk, 0)
wire(thk, 1, mkh, 0)
wire(mkh, 0, snd3, 1)
wire(thk, 0, mh, 0)
wire(mh, 0, snd3, 0)
wire(ta, 0, msg0, 0)
wire(msg0, 0, gate_, 1)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "floor-server.pd")
with open(path, "w") as f:
    f.write("\n".join(out + links) + "\n")
