"""The layout of every help and application patch as Pd 0.53 draws it (patches/gen/pdbox.py):
no two boxes, comments, GUI objects or labels overlap, every window (top level, subpatch,
abstraction) is at most 1280 x 800 and holds all of its boxes with room for the scroll
bars Tk would otherwise show; no wire runs through (or grazes, within 1 pixel) a box,
comment, GUI object or label other than its own two ends, its ends placed where Pd 0.53
draws them (patches/gen/pdwires.py). A canvas ([cnv]) may lie under what it wholly contains
if it is drawn first (a panel) and under wires; canvases may overlap each other (cells,
grid lines).
Usage: patch_layout.py FILE.pd...   (prints one line per problem; exit 1 if any)
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "patches", "gen"))
import pdbox  # noqa: E402
import pdwires  # noqa: E402

MAX_W, MAX_H = 1280, 800
SCROLLBAR = 16  # boxes closer than this to the right or bottom edge bring up scroll bars


overlap, allowed = pdbox.overlap, pdbox.allowed


def describe(b):
    t = b.text.replace("\n", " ")
    if len(t) > 36:
        t = t[:33] + "..."
    x1, y1, x2, y2 = (int(round(v)) for v in b.rect)
    return f"{b.kind} [{t}] at {x1},{y1}-{x2},{y2}"


def check_canvas(c, where):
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
    # wires: from the outlet's middle to the inlet's (patches/gen/pdwires.py), through no
    # third box, comment, GUI or label (grazing counts)
    hits, bad = pdwires.crossings(c, os.path.dirname(where))
    for (connect, reason) in bad:
        problems.append(f"{title}: {reason}")
    seen = set()
    for (connect, b) in hits:
        if connect not in seen:
            seen.add(connect)
            src, outlet, dst, inlet = connect
            by = {x.index: x for x in c.boxes}
            problems.append(f"{title}: the wire {src}:{outlet} -> {dst}:{inlet} from [{by[src].text[:24]}] runs "
                            f"through {describe(b)}")
    return problems


def main(files):
    problems = []
    for f in files:
        top = pdbox.parse(f)
        if top is None:
            problems.append(f"{f}: not a Pd patch")
            continue
        for c in pdbox.canvases(top):
            problems += check_canvas(c, f)
    for p in problems:
        print("FAIL " + p)
    print(f"{len(files)} patches, {len(problems)} layout problems")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
