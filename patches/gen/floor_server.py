#!/usr/bin/python3
# Writes patches/floor-server.pd: its pressure map has 144 cells and 8 contact markers,
# too many to place by hand. Edit this file, run it, commit both.
#   /usr/bin/python3 patches/gen/floor_server.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import Canvas, ports_settings, pressure_map_cells, pressure_map_driver, stream_status  # noqa: E402



# ---------------------------------------------------------------- settings, status (subpatches)
settings = ports_settings(
    "floor-server", 9000, "/niw/floor/frame and /niw/floor/tile",
    [(2, 9001, "floor-server-aggregator", "\\$0-aggregator",
      "/niw/contact /niw/contacts/alive and the frames as received"),
     (3, 3333, "floor-server-tuio", "\\$0-tuio", "TUIO /tuio/2Dcur")])
# a stream that stops may be the end of a session: the next user's weight is estimated anew
status = stream_status(
    "floor-server", "[niw/floor] and [niw/contacts]", "\\$0-contacts-status", ["contacts", "nextid"],
    on_stop="\\; weight-gestures-dtw weight auto")

# ---------------------------------------------------------------- map driver (subpatch)
MX, MY, C = 600, 375, 24  # the map's place on the main canvas, cell size
driver = Canvas("#N canvas 80 80 1000 640 map-driver 0;")
s = driver
s.text(10, 10, "20 times a second: the latest filtered frame colours the 144 cells (white 0 N "
       "to red 250 N and more) \\, and the next frame's contacts move the markers (a marker "
       "per contact \\, labelled with its id \\; the rest shrink away). Drawing costs nothing "
       "when pd runs without its GUI.", 110)
tick = pressure_map_driver(s, "\\$0-frame")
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
       "persistent ids) -> /niw/contact and /niw/contacts/alive to the aggregator (with the frames "
       "as received \\, for its feet tracker) \\, and TUIO "
       "1.1 cursors to any TUIO client", 130)
m.text(10, 55, "Headless: pd -nogui -nosound -open floor-server.pd [-send \"floor-server-listen "
       "9100\"] ... \\, or as an abstraction: [floor-server LISTEN AGGREGATOR-PORT TUIO-PORT] "
       "(0 = default). Control by message:", 130)
y = 100
for name, what in [
        ("floor-server-listen PORT", "UDP port for /niw/floor/frame and /niw/floor/tile (default 9000)"),
        ("floor-server-aggregator HOST PORT", "where contacts and the frames go (default localhost 9001)"),
        ("floor-server-tuio HOST PORT", "where the TUIO bundles go (default localhost 3333)"),
        ("floor-server-rate HZ", "the frame rate for the filters and TUIO velocities (default 100)"),
        ("floor-server-forward 0|1", "pass the frames on to the aggregator (default 1)"),
        ("floor-server-filter MESSAGE", "a setting for [niw/floor]: median 5 \\, lowpass 20 \\, tare ..."),
        ("floor-server-contacts MESSAGE", "a setting for [niw/contacts]: threshold 30 \\, reach 0.3 ..."),
        ("floor-server-tiles FIRST LAST", "serve only tiles FIRST..LAST (r * 6 + c \\; a distributed floor: 0 17 and 18 35)"),
        ("floor-server-idbase N", "new contacts' ids count up from N (e.g. 1000000 on a second server)"),
        ("floor-server-source S", "S = 1.. : data server S of a distributed floor: /niw/server/* to the aggregator's [niw/merge] \\; 0: /niw/contact (default)"),
        ("floor-server-status bang", "one status line on the console now"),
]:
    m.text(20, y, name)
    m.text(320, y, "- " + what, 80)
    y += 22
m.text(10, y + 4, "The console: one line per setting \\, and frames N lost N late N badlength N "
       "nonfinite N malformed N unknown N incomplete N contacts N nextid N when a stream starts "
       "\\, every 10 s while it runs \\, and when it stops.", 130)

X, Y = 10, 440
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
ro = m.obj(X + 90, Y + 350, "route contact alive frame")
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
# plain (/niw/contact, /niw/contacts/alive) or, as data server S of a distributed floor,
# tagged with S (/niw/server/frame i S i N, /niw/server/contact i S i id f x f y f force,
# /niw/server/alive i S i ids...) for the aggregator's [niw/merge]
SX = X + 620
m.text(SX, Y + 300, "floor-server-source S: 0 plain \\, 1.. tagged /niw/server/* for [niw/merge]", 40)
rsrc = m.obj(SX, Y + 350, "r floor-server-source")
tsrc = m.obj(SX, Y + 380, "t f f f f")
plain_on = m.obj(SX + 250, Y + 410, "== 0")
tag_on = m.obj(SX + 200, Y + 440, "!= 0")
msrc = m.msg(SX + 300, Y + 470, "contacts as data server \\$1 of a distributed floor (/niw/server/*) \\, or 0: plain /niw/contact")
psrc = m.obj(SX + 300, Y + 500, "print floor-server")
m.chain(rsrc, tsrc)
m.wire(tsrc, 3, msrc)
m.wire(msrc, 0, psrc)
m.wire(tsrc, 2, plain_on)
m.wire(tsrc, 1, tag_on)
sp_pc = m.obj(X + 90, Y + 380 - 0, "spigot 1")
sp_pa = m.obj(X + 250, Y + 380, "spigot 1")
m.wire(ro, 0, sp_pc)
m.wire(ro, 1, sp_pa)
m.wire(plain_on, 0, sp_pc, 1)
m.wire(plain_on, 0, sp_pa, 1)
# [oscformat] boxes one line lower
tagged = []
for k, (outlet, fmt, addr) in enumerate(((0, "iifff", "niw server contact"), (1, "i" * 66 + ", f 24", "niw server alive"),
                                         (2, "ii", "niw server frame"))):
    x = SX + 150 * k
    sp = m.obj(x, Y + 530, "spigot 0")
    lp = m.obj(x, Y + 560, "list prepend 0")
    fmt_, width = (fmt.split(", ") + [None])[:2]
    of = m.obj(x, Y + 590, f"oscformat -f {fmt_} {addr}" + (f", {width}" if width else ""))
    m.wire(ro, outlet, sp)
    m.wire(tag_on, 0, sp, 1)
    m.chain(sp, lp, of)
    m.wire(tsrc, 0, lp, 1)
    tagged.append(of)
m.wire(sp_pc, 0, of1)
m.wire(sp_pa, 0, of2)
m.wire(of1, 0, na)
m.wire(of2, 0, na)
for of in tagged:
    m.wire(of, 0, na)
# the tile range and the id base
TX, TY = SX, Y + 650
m.text(TX, TY - 25, "a part of the floor (floor-server-tiles) \\, the ids (floor-server-idbase)")
rti = m.obj(TX, TY, "r floor-server-tiles")
mti = m.msg(TX, TY + 30, "tiles \\$1 \\$2")
pti = m.msg(TX + 170, TY + 30, "serving tiles \\$1 to \\$2")
rib = m.obj(TX, TY + 70, "r floor-server-idbase")
mib = m.msg(TX, TY + 100, "idbase \\$1")
pib = m.msg(TX + 170, TY + 100, "new contacts' ids from \\$1")
pts = m.obj(TX + 170, TY + 130, "print floor-server")
m.chain(rti, mti, fl)
m.wire(rti, 0, pti)
m.wire(pti, 0, pts)
m.chain(rib, mib, ct)
fib = m.obj(TX + 170, TY + 70, "makefilename %d")  # 1000000, not 1e+06
m.wire(rib, 0, fib)
m.wire(fib, 0, pib)
m.wire(pib, 0, pts)
m.wire(rag, 0, na)
# the frames on to the aggregator's feet tracker (patches/aggregator.pd), unchanged,
# unless floor-server-forward 0
FY = Y + 640
m.text(X, FY - 25, "the frames on to the aggregator (floor-server-forward)")
fw = m.obj(X, FY + 30, "spigot 1")
rfw = m.obj(X + 80, FY, "r floor-server-forward")
tfw = m.obj(X + 80, FY + 30, "t f f")
sfw = m.obj(X + 230, FY + 30, "sel 0 1")
mfw0 = m.msg(X + 230, FY + 60, "frames to the aggregator: off")
mfw1 = m.msg(X + 230, FY + 85, "frames to the aggregator: on")
pfw = m.obj(X + 230, FY + 110, "print floor-server")
m.wire(nr, 0, fw)
m.wire(fw, 0, na)
m.chain(rfw, tfw)
m.wire(tfw, 1, fw, 1)
m.wire(tfw, 0, sfw)
m.wire(sfw, 0, mfw0)
m.wire(sfw, 1, mfw1)
m.wire(mfw0, 0, pfw)
m.wire(mfw1, 0, pfw)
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
pressure_map_cells(m, MX, MY, C)
for k in range(8):
    m.obj(MX + 12 * C + 20, MY + 20 * k, f"cnv 1 1 1 empty \\$0-mark-{k} empty 16 6 0 12 #0000ff #0000ff 0")
m.text(MX, MY + 12 * C + 5, "(0 \\, 0) at the bottom left \\, x to the right \\; a tile is 0.3048 m", 42)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "floor-server.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render()))
