"""Tidies a Pd patch so nothing is drawn over anything else (geometry: pdbox.py).

settle: in each canvas, from the top down, a box (with its label) that overlaps one above
it moves down, and everything below it with it, so columns and wires keep their shape;
[cnv]s that touch (map cells and their grid) move as one. fit: each window is sized to
its boxes plus a margin. reference: in a help patch's [pd reference] the left column's
labels wrap at 25 characters and each row starts below the tallest text of the one above.
Used by the generators (tidy() on their output) and by hand:
    pdtidy.py [--room PIXELS] FILE.pd...   (rewrites the files in place; --room leaves
    that much space below the [pd reference] entries for more)
"""
import re
import sys

import pdbox

GAP = 6  # pixels between a moved box and the one above it
MARGIN = 24  # pixels between the boxes and the window's right and bottom edges
SCROLLBAR = 16  # the least of it: Tk's scroll bars (15 pixels) appear when boxes reach closer


def records(text):
    return pdbox.split_records(text)


def join(recs):
    return "".join(r + ";\n" for r in recs)


def move(recs, rec, dx, dy):
    """Shift the coordinates of record `rec` (obj/msg/text/atom/restore) by dx, dy."""
    m = re.match(r"(#X \S+ )(-?[0-9.]+) (-?[0-9.]+)", recs[rec])
    if not m:
        return
    x, y = float(m.group(2)), float(m.group(3))
    recs[rec] = f"{m.group(1)}{int(round(x + dx))} {int(round(y + dy))}" + recs[rec][m.end():]


def set_window(recs, rec, w, h):
    a = recs[rec].split(" ")
    a[4], a[5] = str(int(w)), str(int(h))
    recs[rec] = " ".join(a)


def units(c):
    """Boxes that move together: each box with its labels; touching canvases as one."""
    labels = {}
    for lab in c.labels:
        labels.setdefault(lab.index, []).append(lab)
    cnvs = [b for b in c.boxes if b.kind == "cnv"]
    parent = list(range(len(cnvs)))

    def find(i):
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    def touch(a, b):
        return a[0] <= b[2] and b[0] <= a[2] and a[1] <= b[3] and b[1] <= a[3]

    thin = [min(b.rect[2] - b.rect[0], b.rect[3] - b.rect[1]) <= 2 for b in cnvs]
    for i in range(len(cnvs)):
        for j in range(i + 1, len(cnvs)):
            # a thin rule on its own is not part of a block; cells and the grid over them are
            if touch(cnvs[i].rect, cnvs[j].rect) and not (thin[i] and thin[j]) \
                    and not (thin[i] != thin[j] and not _inside_block(cnvs, i, j)):
                parent[find(i)] = find(j)
    groups = {}
    for i, b in enumerate(cnvs):
        groups.setdefault(find(i), []).append(b)
    out = [[b] + labels.get(b.index, []) for b in c.boxes if b.kind != "cnv"]
    for g in groups.values():
        u = list(g)
        for b in g:
            u += labels.get(b.index, [])
        out.append(u)
    return out


def _inside_block(cnvs, i, j):
    """A thin canvas belongs with a wide one it touches when it lies within its span
    (a grid line over cells), not when it only crosses an edge (a page rule)."""
    t, w = (cnvs[i], cnvs[j]) if min(cnvs[i].rect[2] - cnvs[i].rect[0], cnvs[i].rect[3] - cnvs[i].rect[1]) <= 2 \
        else (cnvs[j], cnvs[i])
    tr, wr = t.rect, w.rect
    return tr[0] >= wr[0] - 2 and tr[2] <= wr[2] + 2 and tr[1] >= wr[1] - 2 and tr[3] <= wr[3] + 2


def top_of(u):
    return min(b.rect[1] for b in u)


def conflict(u, v):
    hit = [b for b in v if any(pdbox.overlap(a.rect, b.rect) and not pdbox.allowed(a, b) for a in u)]
    return max(b.rect[3] for b in hit) if hit else None


def shift(u, dy):
    for b in u:
        x1, y1, x2, y2 = b.rect
        b.rect = (x1, y1 + dy, x2, y2 + dy)
        b.dy = getattr(b, "dy", 0) + dy


def settle(c, recs):
    us = sorted(units(c), key=lambda u: (top_of(u), min(b.rect[0] for b in u)))
    placed = []
    k = 0
    while k < len(us):
        # a row: the units that start at the same height move down together
        row_end = k
        while row_end < len(us) and abs(top_of(us[row_end]) - top_of(us[k])) < 1:
            row_end += 1
        row = us[k:row_end]
        for _ in range(200):
            bottoms = [conflict(u, p) for u in row for p in placed]
            bottoms = [b for b in bottoms if b is not None]
            if not bottoms:
                break
            dy = max(bottoms) + GAP - top_of(row[0])
            for rest in us[k:]:
                shift(rest, dy)
        # then within the row, left to right: one that overlaps a neighbour moves down
        # with everything after it
        for j in range(k, row_end):
            u = us[j]
            for _ in range(200):
                bottoms = [conflict(u, p) for p in placed]
                bottoms = [b for b in bottoms if b is not None]
                if not bottoms:
                    break
                dy = max(bottoms) + GAP - top_of(u)
                for rest in us[j:]:
                    shift(rest, dy)
            placed.append(u)
        k = row_end
    moved = set()
    for u in us:
        for b in u:
            dy = getattr(b, "dy", 0)
            if dy and b.kind != "label" and b.rec is not None and b.rec not in moved:
                move(recs, b.rec, 0, dy)
                moved.add(b.rec)


def fit(c, recs, min_w=0, min_h=0):
    things = c.boxes + c.labels + c.points
    if not things or c.rec is None:
        return
    w = max(max(b.rect[2] for b in things) + MARGIN, min_w)
    h = max(max(b.rect[3] for b in things) + MARGIN, min_h)
    # a smaller margin where the full one would take the window past 1280 x 800
    w = 1280 if w > 1280 >= w - MARGIN + SCROLLBAR else w
    h = 800 if h > 800 >= h - MARGIN + SCROLLBAR else h
    set_window(recs, c.rec, w, h)


def tidy(text, fit_windows=True, room=0, strict=False, wires=True):
    """The patch text with every canvas settled, (wires) its boxes moved off the wires
    (pduntangle.py) and (fit_windows) its windows fitted;
    room: extra pixels below the [pd reference] (for entries still to come). strict: the
    top canvas of a patch whose drawing moves boxes to absolute positions (the maps) must
    not be settled: raise naming the boxes that overlap instead."""
    recs = records(text)
    top = pdbox.parse(text, is_text=True)
    for c in pdbox.canvases(top):
        before = list(recs)
        things = c.boxes + c.labels
        pairs = [f"{a} / {b}" for i, a in enumerate(things) for b in things[i + 1:]
                 if strict and c is top and pdbox.overlap(a.rect, b.rect) and not pdbox.allowed(a, b)]
        settle(c, recs)
        if strict and c is top and recs != before:
            raise ValueError(f"[{c.path()}]: boxes overlap:\n  " + "\n  ".join(pairs[:6]))
    if wires:
        import pduntangle
        recs = records(pduntangle.untangle(join(recs)))
    if fit_windows:
        top = pdbox.parse(join(recs), is_text=True)
        for c in pdbox.canvases(top):
            fit(c, recs, min_h=(max(b.rect[3] for b in c.boxes) + MARGIN + room)
                if room and c.name == "reference" and c.boxes else 0)
    return join(recs)


def reference(text, label_width=44, desc_width=120, desc_x=340, room=0):
    """A help patch's [pd reference] reflowed: labels (comments at x < 100) wrap at
    label_width characters, descriptions (comments at x >= 200) at desc_width, the notes
    below (the other wide comments) as wide as both, section bars as wide as the text;
    rows restack from the first one down with GAP between."""
    recs = records(text)
    top = pdbox.parse(text, is_text=True)
    ref = next((c for c in pdbox.canvases(top) if c.name == "reference"), None)
    if ref is None:
        return text
    for b in ref.boxes:
        if b.kind == "text" and b.rect[0] < 100 and b.rect[2] > desc_x and len(b.text) < 60 \
                and not re.search(r"(?<!\\), f ([4-9]\d|\d{3})\s*$", recs[b.rec]):
            r = recs[b.rec]
            r = re.sub(r"(?<!\\), f \d+\s*$", "", r)
            recs[b.rec] = r + f", f {label_width}"
        elif b.kind == "text" and b.rect[0] >= 200 and b.rect[1] > 40:
            recs[b.rec] = re.sub(r"(?<!\\), f \d+\s*$", "", recs[b.rec]) + f", f {desc_width}"
            move(recs, b.rec, desc_x - b.rect[0], 0)
        elif b.kind == "text" and b.rect[0] < 100 and len(b.text) >= 60:
            recs[b.rec] = re.sub(r"(?<!\\), f \d+\s*$", "", recs[b.rec]) + f", f {desc_width + (desc_x - 20) // pdbox.font_metrics(ref.font)[0]}"
        elif b.kind == "cnv" and b.rect[2] - b.rect[0] > 300:
            fw = pdbox.font_metrics(ref.font)[0]
            recs[b.rec] = re.sub(r"(cnv \d+ )\d+", lambda m: m.group(1) + str(desc_x + desc_width * fw - 9 + 4),
                                 recs[b.rec], count=1)
    text = restack(join(recs))
    for part in range(1, 5):
        split = split_tall(text, part, room)
        if split is None:
            break
        text = restack(split)
    return text


def ref_rows(text):
    """The records, the [pd reference] canvas and its rows (boxes sharing a top), top down."""
    recs = records(text)
    top = pdbox.parse(text, is_text=True)
    ref = next(c for c in pdbox.canvases(top) if c.name == "reference")
    rows = {}
    for b in ref.boxes:
        rows.setdefault(round(b.rect[1]), []).append(b)
    return recs, ref, [rows[k] for k in sorted(rows)]


def restack(text):
    """Each row of the [pd reference] starts GAP below the one above (more before a bar)."""
    recs, ref, rows = ref_rows(text)
    labels = {lab.index: lab for lab in ref.labels}
    y = None
    for row in rows:
        top_y = min(b.rect[1] for b in row)
        bar = any(b.kind == "cnv" for b in row)
        start = top_y if y is None else y + (2 * GAP if bar else 0)
        for b in row:
            move(recs, b.rec, 0, start - top_y)
        bottom = max(max(b.rect[3], labels[b.index].rect[3] if b.index in labels else 0) for b in row)
        y = bottom + start - top_y + GAP
    return join(recs)


MAX_REF_H = 800 - MARGIN  # the tallest [pd reference] content


def split_tall(text, part, room):
    """When the [pd reference] is taller than a window, the last rows of its first section
    (the first inlet's messages) move into a subpatch [pd messages-PART] in their place;
    None when it fits."""
    recs, ref, rows = ref_rows(text)
    labels = {lab.index: lab for lab in ref.labels}

    def bottom(row):
        return max(max(b.rect[3], labels[b.index].rect[3] if b.index in labels else 0) for b in row)
    if bottom(rows[-1]) + room <= MAX_REF_H:
        return None
    bars = [k for k, row in enumerate(rows) if any(b.kind == "cnv" for b in row)]
    if len(bars) < 2:
        return None
    first, end = bars[0] + 1, bars[1]
    # keep the section's rows that still fit, at least one; move as many as needed (a
    # window's worth at most)
    need = bottom(rows[-1]) + room - MAX_REF_H + 40
    take, height = end, 0
    while take > first + 1 and (height < need) and height + (bottom(rows[take - 1]) - rows[take - 1][0].rect[1]) < MAX_REF_H - 60:
        take -= 1
        height = bottom(rows[end - 1]) - min(b.rect[1] for b in rows[take])
    moved = [b for row in rows[take:end] for b in row]
    if not moved:
        return None
    y0 = min(b.rect[1] for b in moved)
    name = f"messages-{part}"
    fw, fh = pdbox.font_metrics(ref.font)
    w = int(max(b.rect[2] for b in moved)) + MARGIN
    inner = [f"#N canvas {260 + 20 * part} {80 + 20 * part} {w} {int(height + 70)} {name} 0",
             f"#X text 20 14 more messages to the first inlet (from [pd reference]):"]
    for b in sorted(moved, key=lambda b: b.rec):
        r = recs[b.rec]
        m = re.match(r"(#X \S+ )(-?[0-9.]+) (-?[0-9.]+)", r)
        inner.append(f"{m.group(1)}{m.group(2)} {int(float(m.group(3)) - y0 + 44)}" + r[m.end():])
    inner.append(f"#X restore 20 {int(y0)} pd {name}")
    label = f"#X text {20 + (len(name) + 3) * fw + 14} {int(y0)} <= {len(moved) // 2} more messages"
    gone = {b.rec for b in moved}
    first_rec = min(gone)
    out = []
    for k, r in enumerate(recs):
        if k == first_rec:
            out += inner + [label]
        if k not in gone:
            out.append(r)
    return join(out)


def main(args):
    room = 0
    if args[:1] == ["--room"]:
        room, args = int(args[1]), args[2:]
    for f in args:
        text = open(f, encoding="utf-8").read()
        out = tidy(reference(text, room=room), room=room)
        if out != text:
            open(f, "w", encoding="utf-8").write(out)
            print("tidied", f)


if __name__ == "__main__":
    main(sys.argv[1:])
