#!/usr/bin/python3
# Writes patches/floor-server.pd: its pressure map has 144 cells and 8 contact markers,
# too many to place by hand. Edit this file, run it, commit both.
#   /usr/bin/python3 patches/gen/floor_server.py
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import pdtidy  # noqa: E402
from pdpatch import (Canvas, demo_toggle, frame_demo, message_table, ports_settings,  # noqa: E402
                     pressure_map_cells, pressure_map_driver, stream_status, text_block, text_height)  # noqa: E402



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
MX, MY, C = 660, 190, 24  # the map's place on the main canvas, cell size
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
z2 = s.msg(KX, 200, "0")  # a frame: no marker used yet
sz2 = s.obj(KX, 230, "s \\$0-marks")
rz2 = s.obj(KX + 260, 290, "r \\$0-marks")
rz3 = s.obj(KX + 450, 200, "r \\$0-marks")
tc = s.obj(KX + 90, 200, "t l b")
ckf = s.obj(KX + 240, 320, "f")
cki = s.obj(KX + 280, 350, "+ 1")
clamp = s.obj(KX + 240, 350, "min 7")
mkm = s.obj(KX + 240, 380, "makefilename \\$0-mark-%d")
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
# a hidden marker: one pixel on the map's black top-left corner, where it cannot be seen
mh = s.msg(KX + 400, 410, f"vis_size 1 1 \\, label empty \\, pos {MX - 1} {MY - 1}")
snd3 = s.obj(KX + 400, 440, "send")
s.wire(tick, 0, open_)
s.wire(open_, 0, gate_, 1)
s.chain(rcs, gate_, rk, z2)
s.wire(z2, 0, sz2)
s.wire(rz2, 0, ckf, 1)
s.wire(rz3, 0, hide_n, 1)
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

# ---------------------------------------------------------------- the chain (subpatch)
# columns, wires straight down or short: the OSC input, [niw/floor] and [niw/contacts] down
# the left with their receivers in a row above each; what goes far goes by [s]/[r]: the
# contacts ($0-contacts) to the map and to the OSC out ([pd osc-plain], [pd osc-tagged]),
# everything for the aggregator to [r $0-to-aggregator]; the settings on the right
ch = Canvas("#N canvas 60 60 1240 780 chain 0;")
ch.text(10, 10, "the chain: OSC in -> [niw/floor] -> [niw/contacts] -> /niw/contact \\, TUIO out "
        "\\; the recorded walk of [pd demo] comes in at [r \\$0-demo-frame]", 110)
rl = ch.obj(10, 50, "r \\$0-listen")
nr = ch.obj(10, 80, "netreceive -u -b")
sosc = ch.obj(140, 110, "s \\$0-osc-in")
op0 = ch.obj(10, 120, "list prepend osc")
op = ch.obj(10, 150, "list trim")
ch.text(280, 50, "[niw/floor] reads the OSC bytes itself: [oscparse] would print a line for "
        "every malformed packet \\, [niw/floor] counts them and reports at most once a second", 50)
rdm = ch.obj(100, 200, "r \\$0-demo-frame")
rfs = ch.obj(230, 200, "r floor-server-filter")
rsq = ch.obj(395, 200, "r \\$0-status-request")
rfi = ch.obj(545, 200, "r \\$0-floor-in")
fl = ch.obj(10, 270, "niw/floor")
sfr = ch.obj(120, 320, "s \\$0-frame")
sfn = ch.obj(220, 320, "s \\$0-frame-number")
sfs = ch.obj(380, 320, "s \\$0-floor-status")
rt = ch.obj(540, 320, "route total")
wg = ch.obj(540, 350, "weight-gestures 0")
ch.text(680, 320, "crouch and jump zoom: /niw/gesture and /niw/nav/zoom to the clients (9002 \\; "
        "weight-gestures-osc HOST PORT)", 24)
rcs = ch.obj(130, 385, "r floor-server-contacts")
rsq2 = ch.obj(305, 385, "r \\$0-status-request")
rci = ch.obj(455, 385, "r \\$0-contacts-in")
ct = ch.obj(10, 440, "niw/contacts")
scs = ch.obj(130, 470, "s \\$0-contacts-status")
tt = ch.obj(10, 480, "t a a")
rrt = ch.obj(200, 500, "r \\$0-rate")
tu = ch.obj(10, 530, "niw/tuio")
sct = ch.obj(90, 530, "s \\$0-contacts")
rtu = ch.obj(100, 570, "r \\$0-tuio")
nt = ch.obj(10, 610, "netsend -u -b")
ch.chain(rl, nr, op0, op, fl)
ch.wire(nr, 0, sosc)
for r in (rdm, rfs, rsq, rfi):
    ch.wire(r, 0, fl)
ch.wire(fl, 0, ct, 0)
ch.wire(fl, 1, ct, 1)
ch.wire(fl, 0, sfr)
ch.wire(fl, 1, sfn)
ch.wire(fl, 3, sfs)
ch.wire(fl, 2, rt)
ch.wire(rt, 0, wg)
for r in (rcs, rsq2, rci):
    ch.wire(r, 0, ct)
ch.wire(ct, 1, scs)
ch.chain(ct, tt, tu, nt)
ch.wire(tt, 1, sct)
ch.wire(rrt, 0, tu)
ch.wire(rtu, 0, nt)
# the contacts over OSC to the aggregator: plain (/niw/contact, /niw/contacts/alive) or,
# as data server S of a distributed floor, tagged with S (/niw/server/frame i S i N,
# /niw/server/contact i S i id f x f y f force, /niw/server/alive i S i ids...) for its
# [niw/merge]; ids as OSC ints ([oscformat] sends floats after the 64th)
plain = Canvas("#N canvas 100 100 560 320 osc-plain 0;")
plain.text(10, 10, "the contacts as /niw/contact and /niw/contacts/alive \\, while the source is 0", 70)
pr_ = plain.obj(10, 40, "r \\$0-contacts")
pon = plain.obj(130, 40, "r \\$0-plain")
psp = plain.obj(10, 70, "spigot 1")
pro = plain.obj(10, 100, "route contact alive")
pof1 = plain.obj(10, 160, "oscformat -f ifff niw contact")
pof2 = plain.obj(240, 140, f"oscformat -f {'i' * 64} niw contacts alive, f 24")
pso = plain.obj(10, 240, "s \\$0-to-aggregator")
plain.chain(pr_, psp, pro, pof1, pso)
plain.wire(pon, 0, psp, 1)
plain.wire(pro, 1, pof2)
plain.wire(pof2, 0, pso)
tagged = Canvas("#N canvas 100 100 900 340 osc-tagged 0;")
tagged.text(10, 10, "the contacts and frame numbers as /niw/server/* tagged with the source S \\, while S "
            "is not 0", 90)
tr_ = tagged.obj(10, 40, "r \\$0-contacts")
ton = tagged.obj(130, 40, "r \\$0-tagged")
tsr = tagged.obj(700, 40, "r \\$0-source")
tsp = tagged.obj(10, 70, "spigot 0")
tro = tagged.obj(10, 100, "route contact alive frame")
tagged.chain(tr_, tsp, tro)
tagged.wire(ton, 0, tsp, 1)
for k, (fmt, addr, x) in enumerate((("iifff", "niw server contact", 10),
                                    ("i" * 66 + ", f 24", "niw server alive", 280),
                                    ("ii", "niw server frame", 560))):
    lp = tagged.obj(x, 150, "list prepend 0")
    fmt_, width = (fmt.split(", ") + [None])[:2]
    of = tagged.obj(x, 180, f"oscformat -f {fmt_} {addr}" + (f", {width}" if width else ""))
    tagged.wire(tro, k, lp)
    tagged.wire(tsr, 0, lp, 1)
    tagged.wire(lp, 0, of)
    if k == 1:
        tagged.wire(of, 0, so_)
    else:
        so_ = tagged.obj(x, 280 if k == 0 else 230, "s \\$0-to-aggregator")
        tagged.wire(of, 0, so_)
ch.sub(300, 480, "osc-plain", plain)
ch.sub(400, 480, "osc-tagged", tagged)
rta = ch.obj(200, 570, "r \\$0-to-aggregator")
rag = ch.obj(340, 570, "r \\$0-aggregator")
na = ch.obj(200, 620, "netsend -u -b")
ch.wire(rta, 0, na)
ch.wire(rag, 0, na)
SX = 860
QX = 560
ch.text(QX, 440, "floor-server-source S: 0 plain \\, 1.. tagged /niw/server/* for [niw/merge]", 40)
rsrc = ch.obj(QX, 490, "r floor-server-source")
tsrc = ch.obj(QX, 520, "t f f f f")
ssrc = ch.obj(QX + 40, 580, "s \\$0-source")
tag_on = ch.obj(QX + 140, 560, "!= 0")
plain_on = ch.obj(QX + 200, 560, "== 0")
stag = ch.obj(QX + 140, 600, "s \\$0-tagged")
splain = ch.obj(QX + 240, 600, "s \\$0-plain")
msrc = ch.msg(QX, 620, "contacts as data server \\$1 of a distributed floor (/niw/server/*) \\, "
              "or 0: plain /niw/contact, f 40")
psrc = ch.obj(QX, 670, "print floor-server")
ch.chain(rsrc, tsrc)
ch.wire(tsrc, 0, msrc)
ch.wire(msrc, 0, psrc)
ch.wire(tsrc, 3, plain_on)
ch.wire(tsrc, 2, tag_on)
ch.wire(tsrc, 1, ssrc)
ch.wire(tag_on, 0, stag)
ch.wire(plain_on, 0, splain)
# the tile range and the id base
ch.text(SX, 40, "a part of the floor (floor-server-tiles) \\, the ids (floor-server-idbase)", 44)
rti = ch.obj(SX, 80, "r floor-server-tiles")
mti = ch.msg(SX, 110, "tiles \\$1 \\$2")
pti = ch.msg(SX + 170, 110, "serving tiles \\$1 to \\$2")
sti = ch.obj(SX, 140, "s \\$0-floor-in")
rib = ch.obj(SX, 170, "r floor-server-idbase")
fib = ch.obj(SX + 170, 200, "makefilename %d")  # 1000000, not 1e+06
mib = ch.msg(SX, 200, "idbase \\$1")
sib = ch.obj(SX, 230, "s \\$0-contacts-in")
pib = ch.msg(SX + 170, 230, "new contacts' ids from \\$1")
pts = ch.obj(SX + 170, 260, "print floor-server")
pts1 = ch.obj(SX + 170, 140, "print floor-server")
ch.chain(rti, mti, sti)
ch.wire(rti, 0, pti)
ch.wire(pti, 0, pts1)
ch.chain(rib, mib, sib)
ch.wire(rib, 0, fib)
ch.wire(fib, 0, pib)
ch.wire(pib, 0, pts)
# the frames on to the aggregator's feet tracker (patches/aggregator.pd), unchanged,
# unless floor-server-forward 0
ch.text(SX, 300, "the frames on to the aggregator (floor-server-forward)", 44)
rfw = ch.obj(SX, 340, "r floor-server-forward")
rosc = ch.obj(SX + 210, 340, "r \\$0-osc-in")
tfw = ch.obj(SX, 370, "t f f")
sfw = ch.obj(SX, 400, "sel 0 1")
fw = ch.obj(SX + 210, 400, "spigot 1")
sfa = ch.obj(SX + 210, 430, "s \\$0-to-aggregator")
mfw0 = ch.msg(SX, 430, "frames to the aggregator: off, f 12")
mfw1 = ch.msg(SX + 110, 430, "frames to the aggregator: on, f 12")
pfw = ch.obj(SX, 530, "print floor-server")
ch.chain(rfw, tfw, sfw, mfw0, pfw)
ch.chain(rosc, fw, sfa)
ch.wire(tfw, 1, fw, 1)
ch.wire(sfw, 1, mfw1)
ch.wire(mfw1, 0, pfw)

# ---------------------------------------------------------------- the main canvas
m = Canvas("#N canvas 30 30 1000 760 12;")
m.text(10, 10, "floor-server.pd - the floor's data server (seed section 1): raw force frames "
       "over OSC -> [niw/floor] (filters \\, features) -> [niw/contacts] (contact points with "
       "persistent ids) -> /niw/contact and /niw/contacts/alive to the aggregator (with the frames "
       "as received \\, for its feet tracker) \\, and TUIO "
       "1.1 cursors to any TUIO client", 130)
m.text(10, 78, "Headless: pd -nogui -nosound -open floor-server.pd [-send \"floor-server-listen "
       "9100\"] ... \\, or as an abstraction: [floor-server LISTEN AGGREGATOR-PORT TUIO-PORT] "
       "(0 = default). Control by message:", 84)
y = message_table(m, 10, 134, [
        ("floor-server-listen PORT", "UDP port for /niw/floor/frame and /niw/floor/tile (default 9000)"),
        ("floor-server-aggregator HOST PORT", "where contacts and the frames go (default localhost 9001)"),
        ("floor-server-tuio HOST PORT", "where the TUIO bundles go (default localhost 3333)"),
        ("floor-server-rate HZ", "the frame rate for the filters and TUIO velocities (default 100)"),
        ("floor-server-forward 0|1", "pass the frames on to the aggregator (default 1)"),
        ("floor-server-filter MESSAGE", "a setting for [niw/floor]: median 5 \\, lowpass 20 \\, tare ..."),
        ("floor-server-contacts MESSAGE", "a setting for [niw/contacts]: threshold 30 \\, reach 0.3 ..."),
        ("floor-server-tiles FIRST LAST", "serve only tiles FIRST..LAST (r * 6 + c \\; a distributed floor: 0 17 and 18 35)"),
        ("floor-server-idbase N", "new contacts' ids count up from N (e.g. a million on a second server)"),
        ("floor-server-source S", "S = 1.. : data server S of a distributed floor: /niw/server/* to the aggregator's [niw/merge] \\; 0: /niw/contact (default)"),
        ("floor-server-status bang", "one status line on the console now"),
], name_w=34, desc_w=46)
y = text_block(m, 10, y + 6, "The console: one line per setting \\, and frames N lost N late N badlength N "
       "nonfinite N malformed N unknown N incomplete N contacts N nextid N when a stream starts "
       "\\, every 10 s while it runs \\, and when it stops.", 84)
y += 14
y = demo_toggle(m, 10, y, "<- a recorded walk (two people crossing \\, from niw sim floor) into the "
            "chain: the map comes alive without any other program (floor-server-demo 1|0)", "floor-server-demo", 80)
m.sub(10, y, "chain", ch)
m.sub(80, y, "demo", frame_demo("data/two-walkers.txt", "Two people crossing the floor in "
      "opposite directions (patches/data/two-walkers.txt: niw sim floor --script two-walkers "
      "--seconds 6 \\, every 4th frame \\, newtons rounded).", "\\$0-demo-frame"))
m.sub(150, y, "settings", settings)
m.sub(240, y, "status", status)
m.sub(320, y, "map-driver", driver)
m.text(10, y + 28, "the processing \\, the recording \\, ports \\, console lines \\, drawing", 80)

# the pressure map: 12 x 12 sensor cells, 2 x 2 per tile, y up
caption = ("the pressure map: the 12 x 12 sensors (2 x 2 per tile \\, y up) \\, white 0 "
       "to red 250 N and more \\, and the contacts with their ids")
m.text(MX, MY - text_height(caption, 42) - 6, caption, 42)
pressure_map_cells(m, MX, MY, C)
for k in range(8):  # the contact markers, parked out of sight (see [pd map-driver])
    m.obj(MX - 1, MY - 1, f"cnv 1 1 1 empty \\$0-mark-{k} empty 16 6 0 12 #0000ff #0000ff 0")
m.text(MX, MY + 12 * C + 5, "(0 \\, 0) at the bottom left \\, x to the right \\; a tile is 0.3048 m", 42)

path = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "floor-server.pd")
with open(path, "w") as f:
    f.write(pdtidy.tidy(m.render(), strict=True, wires=os.environ.get("NIW_UNTANGLE", "1") == "1"))
