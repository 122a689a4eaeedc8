"""The layout of every help and application patch as Pd 0.53 draws it (patches/gen/pdbox.py):
no two boxes, comments, GUI objects or labels overlap, every window (top level, subpatch,
abstraction) is at most 1280 x 800 and holds all of its boxes with room for the scroll
bars Tk would otherwise show; a wire that runs through a
box it does not connect is reported (WARN). A canvas ([cnv]) may lie under what it wholly contains if it is
drawn first (a panel); canvases may overlap each other (cells, grid lines).
Usage: patch_layout.py FILE.pd...   (prints one line per problem; exit 1 if any)
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "patches", "gen"))
import pdbox  # noqa: E402

MAX_W, MAX_H = 1280, 800
SCROLLBAR = 16  # boxes closer than this to the right or bottom edge bring up scroll bars


overlap, allowed = pdbox.overlap, pdbox.allowed


def describe(b):
    t = b.text.replace("\n", " ")
    if len(t) > 36:
        t = t[:33] + "..."
    x1, y1, x2, y2 = (int(round(v)) for v in b.rect)
    return f"{b.kind} [{t}] at {x1},{y1}-{x2},{y2}"


def segment_hits(p, q, r, inset=2):
    """Whether the segment p-q passes through rectangle r shrunk by `inset` (Liang-Barsky)."""
    x1, y1, x2, y2 = r[0] + inset, r[1] + inset, r[2] - inset, r[3] - inset
    if x1 >= x2 or y1 >= y2:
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
    return t1 - t0 > 1e-9


def check_canvas(c, where, warnings):
    problems = []
    w, h = c.window
    title = f"{where} [{c.path()}]"
    if w > MAX_W or h > MAX_H:
        problems.append(f"{title}: window {w} x {h} is larger than {MAX_W} x {MAX_H}")
    things = c.boxes + c.labels
    # the extent: boxes, labels and where empty labels sit (the GUI's scroll region)
    extent = things + c.points
    if extent:
        x2 = max(b.rect[2] for b in extent)
        y2 = max(b.rect[3] for b in extent)
        x1 = min(b.rect[0] for b in extent)
        y1 = min(b.rect[1] for b in extent)
        if x1 < 0 or y1 < 0 or x2 > w - SCROLLBAR or y2 > h - SCROLLBAR:
            far = max(extent, key=lambda b: max(b.rect[2] - w, b.rect[3] - h, -b.rect[0], -b.rect[1]))
            problems.append(f"{title}: the boxes reach {int(x1)},{int(y1)}-{int(x2)},{int(y2)}, outside the "
                            f"{w} x {h} window less its scroll bars (e.g. {describe(far)})")
    for i, a in enumerate(things):
        for b in things[i + 1:]:
            if overlap(a.rect, b.rect) and not allowed(a, b):
                problems.append(f"{title}: {describe(a)} overlaps {describe(b)}")
    # wires: from the source's bottom edge to the sink's top edge, through no third box
    by_index = {b.index: b for b in c.boxes}
    solid = [b for b in c.boxes + c.labels if b.kind != "cnv"]
    for (src, outlet, dst, inlet) in c.wires:
        s, d = by_index.get(src), by_index.get(dst)
        if s is None or d is None:
            continue
        p = (s.rect[0] + 4, s.rect[3])
        q = (d.rect[0] + 4, d.rect[1])
        # the exact iolet positions need the objects' iolet counts; the left edges bound them
        # from the left, the right edges from the right: a box hit by both lines is crossed
        p2 = (s.rect[2] - 4, s.rect[3])
        q2 = (d.rect[2] - 4, d.rect[1])
        for b in solid:
            if b.index in (src, dst):
                continue
            if segment_hits(p, q, b.rect) and segment_hits(p2, q2, b.rect) \
                    and segment_hits(p, q2, b.rect) and segment_hits(p2, q, b.rect):
                warnings.append(f"{title}: the wire {src}:{outlet} -> {dst}:{inlet} runs through {describe(b)}")
                break
    return problems


def main(files):
    problems, warnings = [], []
    for f in files:
        top = pdbox.parse(f)
        if top is None:
            problems.append(f"{f}: not a Pd patch")
            continue
        for c in pdbox.canvases(top):
            problems += check_canvas(c, f, warnings)
    for p in problems:
        print("FAIL " + p)
    # wires through boxes are reported, not yet failed: the help patches' columns of
    # messages into one object still need restacking
    for w in warnings:
        print("WARN " + w)
    print(f"{len(files)} patches, {len(problems)} layout problems, {len(warnings)} wires through boxes")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
