"""Where Pd 0.53 draws each wire of a .pd file, and which boxes a wire runs through.

A wire runs from the middle of its outlet on the source box's bottom edge to the middle of
its inlet on the sink's top edge (g_canvas.c's line traverser): iolet n of N on a box
x1..x2 starts at x1 + (x2 - x1 - 7) * n / (N - 1), integer division, and its middle is 3
pixels further (IOWIDTH 7, IOMIDDLE 3 at zoom 1). That needs each box's inlet and outlet
counts: IOLETS and the rules below for the classes the patches use (arguments decide many:
[t b b], [pack f f], [route a b], [expr], the objects' channel counts), the [inlet] and
[outlet] objects of a subpatch or abstraction, and the send and receive names that hide a
GUI's or number box's iolets. The rectangle a wire attaches to is Pd's getrect, which
differs from the drawn outline for a message box (its flag lies outside) and for sliders
(their margins). tests/e2e/gui_patches.sh compares these wires and iolet counts with the
ones the real GUI draws; tests/e2e/patch_layout.py fails on a wire through a box.
"""
import os
import re

import pdbox

IOWIDTH, IOMIDDLE = 7, 3
GRAZE = 1  # a wire this close to a box's edge is drawn touching it

# (inlets, outlets) of classes whose counts do not depend on their arguments (only those
# checked against the GUI: add a class here when a patch uses it, the GUI test confirms it)
_FIXED = {
    (2, 1): "* / + - == != > < >= <= && || % mod div max min pow atan2 "
            "*~ /~ +~ -~ max~ min~ pow~ f i int symbol metro delay del timer spigot until "
            "line~ lop~ hip~ osc~ phasor~ tabread4~ list_append list_prepend text_get".split(),
    (1, 1): "bang b change noise~ sig~ snapshot~ env~ makefilename oscformat oscparse abs sqrt "
            "exp log mtof ftom dbtorms rmstodb wrap wrap~ abs~ sqrt~ tabread list_trim "
            "list_length list_fromsymbol list_tosymbol text_define text_size array_define v "
            "value tabread~".split(),
    (0, 1): "loadbang inlet inlet~ catch~".split(),
    (1, 0): "print outlet outlet~ throw~ tabwrite~".split(),
    (2, 2): "moses list_store".split(),
    (3, 1): "vline~ bp~".split(),
    (2, 3): "list_split".split(),
    (1, 2): "netsend tabplay~ soundfiler".split(),
    (3, 0): "array_set".split(),
}
IOLETS = {name: io for io, names in _FIXED.items() for name in names}
IOLETS.update({
    # the niw objects (externals/*.cpp); those with channel arguments are in _rules
    "niw/contacts": (2, 2), "niw/dtw": (1, 2), "niw/feet": (2, 3), "niw/fir~": (1, 2),
    "niw/floor": (1, 4), "niw/fsr": (1, 6), "niw/fuse": (1, 2), "niw/merge": (1, 2),
    "niw/navigate": (1, 2), "niw/pivot": (1, 2), "niw/tuio": (1, 2), "niw/widget": (1, 2),
})
_ALIASES = {"trigger": "t", "select": "sel", "receive": "r", "send": "s", "float": "f"}
_SEND_ARG = {"tgl": (2, 3), "bng": (4, 5), "hsl": (6, 7), "vsl": (6, 7), "hslider": (6, 7),
             "vslider": (6, 7), "nbx": (6, 7), "hradio": (4, 5), "vradio": (4, 5), "hdl": (4, 5),
             "vdl": (4, 5)}


def _number(w):
    return re.fullmatch(r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", w) is not None


def _named(w):
    return w not in ("empty", "-", "")


def _rules(cls, args):
    """(inlets, outlets) of a class whose arguments decide them, or None."""
    n = len(args)
    if cls == "t":
        return (1, n or 2)
    if cls == "pack":
        return (n or 2, 1)
    if cls == "unpack":
        return (1, n or 2)
    if cls in ("route", "sel"):
        k = n or 1
        return (2 if k == 1 else 1, k + 1)
    if cls == "expr" or cls == "expr~" or cls == "fexpr~":
        text = " ".join(args)
        ins = [int(v) for v in re.findall(r"\$[fisv](\d+)", text)]
        return (max(ins + [1]), text.count("\\;") + 1)
    if cls == "dac~":
        return (n or 2, 0)
    if cls == "adc~":
        return (1, n or 2)
    if cls == "readsf~":
        return (1, (int(float(args[0])) if n else 1) + 1)
    if cls == "writesf~":
        return (int(float(args[0])) if n else 1, 0)
    if cls in ("s", "s~"):
        return (1 if n else 2, 0) if cls == "s" else (1, 0)
    if cls == "r":
        return (0, 1) if n else (1, 1)
    if cls == "r~":
        return (1, 1) if not n else (0, 1)
    if cls == "netreceive":
        return (1, 1) if "-u" in args else (1, 2)
    if cls == "list":
        sub = args[0] if args and not _number(args[0]) else "append"
        return IOLETS.get("list_" + sub.rstrip(";"))
    if cls in ("text", "array"):
        return IOLETS.get(cls + "_" + args[0].rstrip(";")) if args else None
    if cls == "niw/dtw~":
        k = int(float(args[0])) if args and _number(args[0]) else 1
        return (k, 2)
    if cls == "niw/trloc~":
        k = int(float(args[0])) if args and _number(args[0]) else 8
        return (k, 2)
    if cls == "niw/fbeq~":
        k = 1
        if "-channels" in args:
            i = args.index("-channels")
            k = int(float(args[i + 1])) if i + 1 < n and _number(args[i + 1]) else 1
        return (k, k + 1)
    return None


def _ports(canvas):
    """(inlets, outlets) of a subpatch or abstraction: its [inlet]/[outlet] objects."""
    ins = outs = 0
    for b in canvas.boxes:
        head = b.text.split()[:1]
        if b.kind == "obj" and head in (["inlet"], ["inlet~"]):
            ins += 1
        elif b.kind == "obj" and head in (["outlet"], ["outlet~"]):
            outs += 1
    return ins, outs


_ABSTRACTIONS = {}


def _abstraction(name, where):
    """The top canvas of abstraction NAME.pd beside the patch, or in patches/ or help/."""
    here = os.path.dirname(os.path.abspath(__file__))
    for d in ([where] if where else []) + [os.path.join(here, ".."), os.path.join(here, "..", "..", "help")]:
        path = os.path.normpath(os.path.join(d, name + ".pd"))
        if os.path.exists(path):
            if path not in _ABSTRACTIONS:
                _ABSTRACTIONS[path] = pdbox.parse(path)
            return _ABSTRACTIONS[path]
    return None


def iolets(box, where=None):
    """(inlets, outlets) of a box as Pd 0.53 creates it, or None for a class not known
    here. `where`: the folder of the patch (for its abstractions)."""
    if box.kind in ("text", "label", "point"):
        return (0, 0)
    if box.kind == "msg":
        return (1, 1)
    rec = box.words
    if box.kind == "atom":
        words = rec[4:]
        rcv = len(words) > 5 and _named(words[5])
        snd = len(words) > 6 and _named(words[6])
        return (0 if rcv else 1, 0 if snd else 1)
    if box.kind in ("gui", "cnv"):
        cls, args = rec[4], rec[5:]
        if cls in ("cnv", "my_canvas"):
            return (0, 0)
        snd_i, rcv_i = _SEND_ARG.get(cls, (99, 99))
        if cls == "vu":
            return (0 if len(args) > 2 and _named(args[2]) else 2, 0)
        snd = len(args) > snd_i and _named(args[snd_i])
        rcv = len(args) > rcv_i and _named(args[rcv_i])
        return (0 if rcv else 1, 0 if snd else 1)
    child = getattr(box, "child", None)
    if child is not None:
        return _ports(child)
    words = box.words[4:] if box.words[:2] == ["#X", "obj"] else pdbox.atoms(box.text)
    if not words:
        return None
    cls = _ALIASES.get(words[0], words[0])
    args = words[1:]
    io = _rules(cls, args)
    if io is not None:
        return io
    if cls in IOLETS:
        return IOLETS[cls]
    if cls == "clone":
        rest = [a for a in args if not a.startswith("-")]
        if "-s" in args:
            rest = rest[1:]  # the -s starting number
        abs_top = _abstraction(rest[0], where) if rest else None
        return _ports(abs_top) if abs_top else None
    abs_top = _abstraction(cls, where)
    if abs_top is not None:
        return _ports(abs_top)
    return None


def io_rect(box):
    """The rectangle Pd's getrect gives (where iolets and wires attach), in whole pixels."""
    x1, y1, x2, y2 = (int(v) for v in box.rect)
    if box.kind == "msg":
        h = y2 - y1
        x2 -= min(h // 4, 10)
    elif box.kind == "gui":
        cls = box.text.split()[0]
        if cls in ("vsl", "vslider"):
            y1, y2 = y1 - 2, y2 + 3
        elif cls in ("hsl", "hslider"):
            x1, x2 = x1 - 3, x2 + 2
    return x1, y1, x2, y2


def iolet_x(rect, n, count):
    """The x of the middle of iolet n of `count` on a box spanning rect."""
    plus = 1 if count == 1 else count - 1
    return rect[0] + ((rect[2] - rect[0] - IOWIDTH) * n) // plus + IOMIDDLE


def wire(canvas, connect, where=None):
    """((x1, y1), (x2, y2)) of a `#X connect` (src, outlet, dst, inlet) on `canvas`, or a
    string saying why it cannot be placed."""
    src, outlet, dst, inlet = connect
    by_index = {b.index: b for b in canvas.boxes}
    s, d = by_index.get(src), by_index.get(dst)
    if s is None or d is None:
        return f"the wire {src}:{outlet} -> {dst}:{inlet} joins a box that does not exist"
    so, di = iolets(s, where), iolets(d, where)
    for b, io, k, side in ((s, so, outlet, 1), (d, di, inlet, 0)):
        if io is None:
            return f"the iolets of [{b.text[:40]}] are not known (patches/gen/pdwires.py)"
        if k >= io[side]:
            return (f"the wire {src}:{outlet} -> {dst}:{inlet} uses {'outlet' if side else 'inlet'} {k} "
                    f"of [{b.text[:40]}], which has {io[side]}")
    rs, rd = io_rect(s), io_rect(d)
    return (iolet_x(rs, outlet, so[1]), rs[3]), (iolet_x(rd, inlet, di[0]), rd[1])


def segment_hits(p, q, r, grow=GRAZE):
    """Whether the segment p-q touches rectangle r grown by `grow` pixels (Liang-Barsky)."""
    x1, y1, x2, y2 = r[0] - grow, r[1] - grow, r[2] + grow, r[3] + grow
    if (p[0] < x1 and q[0] < x1) or (p[0] > x2 and q[0] > x2) or (p[1] < y1 and q[1] < y1) \
            or (p[1] > y2 and q[1] > y2):
        return False
    dx, dy = q[0] - p[0], q[1] - p[1]
    t0, t1 = 0.0, 1.0
    for pp, qq in ((-dx, p[0] - x1), (dx, x2 - p[0]), (-dy, p[1] - y1), (dy, y2 - p[1])):
        if pp == 0:
            if qq < 0:
                return False
        else:
            t = qq / pp
            if pp < 0:
                t0 = max(t0, t)
            else:
                t1 = min(t1, t)
            if t0 > t1:
                return False
    return True


def crossings(canvas, where=None):
    """The wires of a canvas that run through a box, comment, GUI or label other than their
    own two ends (a [cnv] panel under wires is fine): a list of (connect, box), and the
    wires that cannot be placed: a list of (connect, reason)."""
    hits, bad = [], []
    solid = [b for b in canvas.boxes + canvas.labels if b.kind != "cnv"]
    for c in canvas.wires:
        seg = wire(canvas, c, where)
        if isinstance(seg, str):
            bad.append((c, seg))
            continue
        for b in solid:
            if b.index in (c[0], c[2]):
                continue
            if segment_hits(seg[0], seg[1], b.rect):
                hits.append((c, b))
    return hits, bad
