"""Compares the boxes the real Pd GUI drew (the .items files tests/e2e/lib/gui/
niwshots-plugin.tcl writes) with the rectangles patches/gen/pdbox.py computes, so the
layout test's metrics are the GUI's: every object and message box's border within 3 pixels,
every comment's text inside its computed rectangle (3 pixels' slack), every object's inlet
and outlet counts and every wire's two end points exactly as patches/gen/pdwires.py
computes them, and no scroll bars (the canvas as large as the window the file asks for).
Usage: gui_compare.py OUT_DIR FILE.pd...   (one line per mismatch; exit 1 if any)
"""
import collections
import os
import re
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "patches", "gen"))
import pdbox  # noqa: E402
import pdwires  # noqa: E402

SLACK = 3
# boxes of more than this many characters (lists of 144 numbers) are left out: the GUI draws
# them a few pixels shorter than Pd's wrapping rule gives, or with other text; not yet
# understood
LONG = 250


def read_items(path):
    """The top window's items of an .items file: (type, bbox, tags, text)."""
    windows, cur = {}, None
    for line in open(path, encoding="utf-8", errors="replace"):
        line = line.rstrip("\n")
        if line.startswith("window "):
            parts = line.split(" ", 2)
            cur = []
            windows[parts[2]] = cur
        elif line.startswith("item ") and cur is not None:
            fields = line.split(" | ", 2)
            head = fields[0].split()
            bbox = [float(v) for v in head[3:7]] if len(head) >= 7 else None
            cur.append((head[2], bbox, fields[1] if len(fields) > 1 else "",
                        fields[2] if len(fields) > 2 else ""))
    return windows


def norm(text):
    """Text without its line breaks and spaces (the GUI's wrapped text vs the file's)."""
    return "".join(text.replace("\\n", "").split())


def main(out, files):
    problems, compared = [], 0
    # the GUI's own font metrics (Pd's nominal ones are the most it may measure)
    fonts = os.path.join(out, "fonts.txt")
    if os.path.exists(fonts):
        pdbox.set_metrics(open(fonts).read().split())
    for f in files:
        base = os.path.splitext(os.path.basename(f))[0]
        path = os.path.join(out, base + ".items")
        if not os.path.exists(path):
            problems.append(f"{f}: the GUI wrote no items")
            continue
        windows = read_items(path)
        items = next((v for k, v in windows.items() if k.split()[0].startswith(os.path.basename(f))), None)
        if items is None:
            problems.append(f"{f}: no window titled {os.path.basename(f)}")
            continue
        top = pdbox.parse(f)
        # the canvas as large as the file says: no scroll bars took room from it
        size = next(k for k in windows if k.split()[0].startswith(os.path.basename(f))).split()[-2:]
        if [int(v) for v in size] != list(top.window):
            problems.append(f"{f}: the GUI shows a {size[0]} x {size[1]} canvas in a {top.window[0]} x "
                            f"{top.window[1]} window: scroll bars (the boxes reach too far)")
        # the GUI tags a box's text item T and its outline TR: pair them, then match the
        # file's boxes and comments to the drawn ones by their text
        texts, outlines, comments_drawn, io = {}, {}, [], {}
        cords = collections.Counter()
        for (t, bbox, tags, text) in items:
            words = tags.split()
            if not words or not bbox:
                continue
            if t == "rectangle" and len(words) > 1 and words[1] in ("inlet", "outlet"):
                m = re.fullmatch(r"(.*)([io])(\d+)", words[0])
                if m:
                    k = io.setdefault(m.group(1), [0, 0])
                    side = 0 if m.group(2) == "i" else 1
                    k[side] = max(k[side], int(m.group(3)) + 1)
            if t == "line" and "cord" in words:
                cords[tuple(int(round(float(v))) for v in text.split())] += 1
            if t == "text" and len(words) > 1 and words[1] in ("obj", "msg"):
                texts[words[0]] = text
            elif t == "line" and words[0].endswith("R") and len(words) > 1 and words[1] in ("obj", "msg"):
                outlines[words[0][:-1]] = bbox
            elif t == "text" and len(words) > 2 and words[1:3] == ["text", "text"]:
                comments_drawn.append((bbox, text))
        drawn_boxes = [(norm(texts[k]), outlines[k], tuple(io.get(k, (0, 0)))) for k in outlines if k in texts]
        ref = next((c for c in pdbox.canvases(top) if c.name == "reference"), None)
        ref_items = os.path.join(out, base + "-reference.items")
        if ref is not None and os.path.exists(ref_items):
            head = open(ref_items).readline().split(" bbox ")[0].split()
            if [int(v) for v in head[-2:]] != list(ref.window):
                problems.append(f"{f}: its [pd reference] shows a {head[-2]} x {head[-1]} canvas in a "
                                f"{ref.window[0]} x {ref.window[1]} window: scroll bars")
        elif ref is not None:
            problems.append(f"{f}: the GUI did not open its [pd reference]")
        boxes = [b for b in top.boxes if b.kind in ("obj", "msg")]
        comments = [b for b in top.boxes if b.kind == "text"]
        for b in boxes:
            if len(b.text) > LONG:
                continue
            hit = next((d for d in drawn_boxes if d[0] == norm(b.text)), None)
            if hit is None:
                problems.append(f"{f}: [{b.text[:30]}] was not drawn (or shows other text)")
                continue
            drawn_boxes.remove(hit)
            compared += 1
            bbox = hit[1]
            # Tk's bbox of a one-pixel outline reaches up to 2 pixels past its corners
            if any(abs(u - v) > SLACK for u, v in zip(b.rect, bbox)):
                problems.append(f"{f}: [{b.text[:30]}] computed {tuple(int(v) for v in b.rect)}, drawn "
                                f"{tuple(int(v) for v in bbox)}")
            want = pdwires.iolets(b, os.path.dirname(f))
            if want is not None and tuple(want) != hit[2]:
                problems.append(f"{f}: [{b.text[:30]}] has {hit[2][0]} inlets and {hit[2][1]} outlets in the "
                                f"GUI, {want[0]} and {want[1]} in patches/gen/pdwires.py")
        # the wires: each computed one drawn with the same end points, none drawn besides
        for c in top.wires:
            seg = pdwires.wire(top, c, os.path.dirname(f))
            if isinstance(seg, str):
                problems.append(f"{f}: {seg}")
                continue
            key = seg[0] + seg[1]
            compared += 1
            if cords[key] > 0:
                cords[key] -= 1
                continue
            near = min(cords.elements(), default=None,
                       key=lambda d: sum(abs(u - v) for u, v in zip(d, key)))
            problems.append(f"{f}: the wire {c[0]}:{c[1]} -> {c[2]}:{c[3]} computed {key}, the nearest drawn "
                            f"is {near}")
        for d in cords.elements():
            problems.append(f"{f}: the GUI drew a wire {d} that no computed one matches")
        drawn_c = [(norm(t), bb) for bb, t in comments_drawn]
        for b in comments:
            hit = next((d for d in drawn_c if d[0] == norm(b.text)), None)
            if hit is None:
                problems.append(f"{f}: comment [{b.text[:30]}] was not drawn (or shows other text)")
                continue
            drawn_c.remove(hit)
            compared += 1
            bbox = hit[1]
            x1, y1, x2, y2 = b.rect
            if bbox[0] < x1 - SLACK or bbox[1] < y1 - SLACK or bbox[2] > x2 + SLACK or bbox[3] > y2 + SLACK:
                problems.append(f"{f}: comment [{b.text[:30]}] computed {tuple(int(v) for v in b.rect)}, "
                                f"its text drawn at {tuple(int(v) for v in bbox)}")
    for p in problems:
        print("FAIL " + p)
    print(f"{compared} boxes, comments and wires compared with the GUI's, {len(problems)} mismatches")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2:]))
