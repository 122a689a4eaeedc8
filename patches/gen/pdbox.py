"""Where Pd 0.53 draws each box of a .pd file: a parser and the GUI's box geometry.

Sizes follow Pd's own rules (g_rtext.c, g_text.c, the IEM GUIs): text wraps at the box's
`, f N` width or 60 characters, breaking at the last space; a box is its columns times the
font's character width plus 4 pixels and its lines times the line height plus 5 (a comment
2 less); a message box has a flag on the right of a quarter of its height (at most 10).
The font sizes are Pd's fixed metrics (font 12 draws 7 x 16 pixel characters), the ones
the real GUI reports; tests/e2e/gui_patches.sh compares these rectangles with the boxes
the GUI drew. The layout test (tests/e2e/patch_layout.py) and the patch generators use it.
"""
import re

# Pd's font sizes and their character width and line height in pixels
FONTS = [(8, 5, 11), (10, 6, 13), (12, 7, 16), (16, 10, 19), (24, 14, 29), (36, 22, 44)]
DEFAULT_WIDTH = 60  # characters, a box without `, f N`
IEM = {"bng", "tgl", "nbx", "hsl", "vsl", "hslider", "vslider", "hradio", "vradio", "hdl", "vdl",
       "cnv", "my_canvas", "vu", "knob"}


def set_metrics(measured):
    """Use the metrics a GUI measured instead of Pd's nominal ones (the most any GUI
    reports): its list of `tk-size width height` for Pd's sizes in order."""
    global FONTS
    v = [int(x) for x in measured]
    FONTS = [(f[0], v[3 * i + 1], v[3 * i + 2]) for i, f in enumerate(FONTS) if 3 * i + 2 < len(v)]


def font_metrics(size):
    """(character width, line height) of Pd's font nearest below `size`."""
    best = FONTS[0]
    for f in FONTS:
        if f[0] <= size:
            best = f
    return best[1], best[2]


def split_records(text):
    """The records of a .pd file: split at unescaped `;` ending a line."""
    out, cur, esc = [], [], False
    for ch in text:
        if esc:
            cur.append(ch)
            esc = False
        elif ch == "\\":
            cur.append(ch)
            esc = True
        elif ch == ";":
            out.append("".join(cur).strip())
            cur = []
        else:
            cur.append(ch)
    if "".join(cur).strip():
        out.append("".join(cur).strip())
    return out


def atoms(s):
    """Whitespace-separated atoms, keeping escapes (`\\,` `\\;` `\\$`)."""
    out, cur, esc = [], [], False
    for ch in s:
        if esc:
            cur.append("\\" + ch)
            esc = False
        elif ch == "\\":
            esc = True
        elif ch.isspace():
            if cur:
                out.append("".join(cur))
                cur = []
        else:
            cur.append(ch)
    if cur:
        out.append("".join(cur))
    return out


def split_width(s):
    """A record's text and its `, f N` width (the one unescaped comma), or 0."""
    m = re.search(r"(?<!\\), f (\d+)\s*$", s)
    if m:
        return s[:m.start()], int(m.group(1))
    return s, 0


def display_text(words):
    """The text Pd shows for a box's atoms: `\\,` and `\\;` stick to the word before,
    a `;` ends a line, `\\$` shows as `$`."""
    buf = ""
    for w in words:
        if w in ("\\,", "\\;"):
            buf = buf.rstrip(" ")
            buf += w[1] + ("\n" if w == "\\;" else " ")
            continue
        if re.fullmatch(r"-?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?", w):
            w = "%g" % float(w)  # Pd shows floats as %g: 1000000 is 1e+06, 0.50 is 0.5
        buf += w.replace("\\$", "$").replace("\\,", ",").replace("\\;", ";").replace("\\\\", "\\") + " "
    return buf.rstrip(" ")


def wrap(text, width_c):
    """Pd's line breaking: (lines, columns) of `text` in a box `width_c` characters wide
    (0: the default 60). The same loop as rtext_formattext."""
    limit = width_c or DEFAULT_WIDTH
    lines, cols, i, n = 0, 0, 0, len(text)
    while n - i > 0:
        rest = text[i:]
        maxi = min(limit, len(rest))
        nl = rest.find("\n", 0, maxi)
        eat = 1
        if nl < 0:
            if len(rest) > limit:
                sp = rest.rfind(" ", 0, maxi + 1)
                if sp < 0:
                    found, eat = maxi, 0
                else:
                    found = sp
            else:
                found, eat = len(rest), 0
        else:
            found = nl
        cols = max(cols, found)
        i += found + eat
        lines += 1
    return max(lines, 1), cols


class Box:
    """One drawn thing: kind (obj, msg, text, atom, gui, cnv, gop, label), its rectangle
    (x1, y1, x2, y2), its index among the canvas's boxes (for wires), its text."""

    def __init__(self, kind, rect, index, text, canvas):
        self.kind, self.rect, self.index, self.text, self.canvas = kind, rect, index, text, canvas
        self.rec = getattr(canvas, "last_rec", None)  # the record it comes from
        self.words = getattr(canvas, "last_words", [])  # and that record's atoms
        self.child = None  # a subpatch's canvas

    def __repr__(self):
        return f"{self.kind} {self.rect} [{self.text[:40]}]"


class Canvas:
    """A canvas of the file: the top level or a subpatch (its own window when opened)."""

    def __init__(self, header, parent):
        self.header, self.parent = header, parent
        self.boxes, self.labels, self.wires, self.children = [], [], [], []
        self.points = []  # where empty IEM labels sit: part of the extent only
        self.name, self.gop, self.coords = None, False, None
        self.font = int(header[5]) if parent is None else parent.font
        self.window = (int(header[3]), int(header[4]))
        self.count = 0  # boxes numbered for wires (every #X obj/msg/text/atom/restore)

    def path(self):
        names = []
        c = self
        while c.parent is not None:
            names.append(c.name or "?")
            c = c.parent
        return "/".join(reversed(names)) or "top"


def iem_rect(x, y, cls, a, fw, fh):
    """The rectangle of an IEM GUI object from its creation arguments."""
    num = [float(v) if re.fullmatch(r"-?[0-9.e+]+", v) else 0.0 for v in a]
    if cls in ("bng", "tgl"):
        s = num[0] if a else 15
        return (x, y, x + s, y + s)
    if cls in ("hsl", "hslider", "vsl", "vslider"):
        w, h = (num[0], num[1]) if len(a) >= 2 else ((128, 15) if cls[0] == "h" else (15, 128))
        return (x, y, x + w, y + h)
    if cls in ("hradio", "vradio", "hdl", "vdl"):
        s = num[0] if a else 15
        cnt = num[5] if len(a) > 5 else 8
        return (x, y, x + s * cnt, y + s) if cls[0] == "h" else (x, y, x + s, y + s * cnt)
    if cls == "nbx":
        digits = num[0] if a else 5
        h = num[1] if len(a) > 1 else 14
        fs = num[11] if len(a) > 11 else 10
        return (x, y, x + digits * font_metrics(fs)[0] + h / 2 + 4, y + h)
    if cls in ("cnv", "my_canvas"):
        w, h = (num[1], num[2]) if len(a) >= 3 else (100, 60)
        return (x, y, x + w, y + h)
    if cls == "vu":
        w, h = (num[0], num[1]) if len(a) >= 2 else (15, 120)
        return (x, y, x + w, y + h)
    return (x, y, x + 15, y + 15)


def iem_label(x, y, cls, a):
    """The rectangle of an IEM object's label (None without one): at (x + dx, y + dy),
    vertically centred, in its font size."""
    idx = {"cnv": 5, "my_canvas": 5, "bng": 6, "tgl": 5, "hsl": 7, "vsl": 7, "hslider": 7,
           "vslider": 7, "hradio": 6, "vradio": 6, "nbx": 7, "vu": 3}.get(cls)
    if idx is None or len(a) < idx + 5:
        return None
    label = a[idx].replace("\\$", "$")
    try:
        dx, dy, fs = float(a[idx + 1]), float(a[idx + 2]), float(a[idx + 4])
    except ValueError:
        return None
    if label in ("empty", "-", ""):
        # no text, but the GUI still places an empty label there: it counts for the
        # canvas's extent (and its scroll bars), not for overlaps
        return (x + dx, y + dy, x + dx, y + dy), ""
    cw = max(1, round(fs * 0.6))
    return (x + dx, y + dy - fs / 2, x + dx + cw * len(label), y + dy + fs / 2), label


def box_rect(kind, x, y, text, width_c, fw, fh):
    """The rectangle of an object, message or comment box, or an atom box."""
    if kind == "atom":
        w = width_c if width_c > 0 else max(3, len(text))
        return (x, y, x + w * fw + 2, y + fh + 4)
    lines, cols = wrap(text, width_c)
    if width_c:
        cols = width_c
    elif kind != "text":
        cols = max(cols, 3)
    w, h = cols * fw + 4, lines * fh + 5
    if kind == "text":
        h -= 2
    if kind == "msg":
        w += min(h // 4, 10)
    return (x, y, x + w, y + h)


def parse(path_or_text, is_text=False):
    """The top canvas of a .pd file, with every subpatch as a child canvas."""
    text = path_or_text if is_text else open(path_or_text, encoding="utf-8").read()
    top, cur = None, None
    pending_graph = None
    for rec_index, rec in enumerate(split_records(text)):
        if not rec:
            continue
        body, width_c = split_width(rec)
        a = atoms(body)
        if len(a) < 2:
            continue
        tag, kind = a[0], a[1]
        if tag == "#N" and kind == "canvas":
            c = Canvas(a[1:], cur)
            c.rec = rec_index
            if cur is None:
                top = c
            else:
                cur.children.append(c)
            cur = c
            continue
        if tag != "#X" or cur is None:
            continue
        for_rec = cur if kind != "restore" else cur.parent
        if for_rec is not None:
            for_rec.last_rec = rec_index
            for_rec.last_words = a
        fw, fh = font_metrics(cur.font)
        if kind == "coords" and len(a) >= 9:
            cur.coords = [float(v) for v in a[2:9]]
            cur.gop = int(float(a[8])) != 0
            continue
        if kind == "connect" and len(a) >= 6:
            cur.wires.append(tuple(int(v) for v in a[2:6]))
            continue
        if kind == "restore":
            child, cur = cur, cur.parent
            x, y = float(a[2]), float(a[3])
            child.name = " ".join(a[5:]) if len(a) > 5 else (a[4] if len(a) > 4 else "")
            label = display_text(a[4:])
            if child.gop and child.coords:
                pw, ph = child.coords[4], child.coords[5]
                cur.boxes.append(Box("gop", (x, y, x + pw, y + ph), cur.count, label, cur))
            else:
                cur.boxes.append(Box("obj", box_rect("obj", x, y, label, width_c, fw, fh),
                                     cur.count, label, cur))
            child.box = cur.boxes[-1]
            child.box.child = child
            cur.count += 1
            continue
        if kind in ("obj", "msg", "text", "floatatom", "symbolatom", "listbox"):
            if len(a) < 4:
                cur.count += 1
                continue
            x, y = float(a[2]), float(a[3])
            words = a[4:]
            idx = cur.count
            cur.count += 1
            if kind == "obj" and words and words[0] in IEM:
                r = iem_rect(x, y, words[0], words[1:], fw, fh)
                cur.boxes.append(Box("cnv" if words[0] in ("cnv", "my_canvas") else "gui", r, idx,
                                     " ".join(words[:1]), cur))
                lab = iem_label(x, y, words[0], words[1:])
                if lab and lab[1]:
                    cur.labels.append(Box("label", lab[0], idx, lab[1], cur))
                elif lab:
                    cur.points.append(Box("point", lab[0], idx, "", cur))
                continue
            if kind in ("floatatom", "symbolatom", "listbox"):
                w = int(float(words[0])) if words else 5
                w = w or (5 if kind == "floatatom" else 10)
                r = box_rect("atom", x, y, "", w, fw, fh)
                cur.boxes.append(Box("atom", r, idx, kind, cur))
                if len(words) > 4 and words[4] not in ("-", "empty"):
                    lab = words[4].replace("\\$", "$")
                    pos = int(float(words[3]))
                    lw = len(lab) * fw
                    x1, y1, x2, y2 = r
                    lr = {0: (x1 - lw - 3, y1, x1 - 1, y2), 1: (x2 + 1, y1, x2 + lw + 3, y2),
                          2: (x1, y1 - fh - 1, x1 + lw, y1 - 1), 3: (x1, y2 + 1, x1 + lw, y2 + fh + 1)}[pos % 4]
                    cur.labels.append(Box("label", lr, idx, lab, cur))
                continue
            shown = display_text(words)
            k = {"obj": "obj", "msg": "msg", "text": "text"}[kind]
            cur.boxes.append(Box(k, box_rect(k, x, y, shown, width_c, fw, fh), idx, shown, cur))
            continue
        if kind in ("array", "scalar"):
            continue
    return top


def overlap(a, b):
    """Whether rectangles a and b share some area (touching edges do not)."""
    return a[0] < b[2] and b[0] < a[2] and a[1] < b[3] and b[1] < a[3]


def contains(outer, inner):
    return outer[0] <= inner[0] and outer[1] <= inner[1] and inner[2] <= outer[2] and inner[3] <= outer[3]


def allowed(a, b):
    """Whether boxes a and b may overlap: canvases ([cnv]) with each other; a canvas under
    what it wholly contains and is drawn before (a panel); an object and its own label."""
    if a.kind == "cnv" and b.kind == "cnv":
        return True
    if a.index == b.index:
        return True
    for under, over in ((a, b), (b, a)):
        if under.kind == "cnv" and contains(under.rect, over.rect) and under.index < over.index:
            return True
    return False


def canvases(c):
    """c and every canvas inside it, depth first."""
    yield c
    for ch in c.children:
        yield from canvases(ch)
