"""Compares the boxes the real Pd GUI drew (the .items files tests/e2e/lib/gui/
niwshots-plugin.tcl writes) with the rectangles patches/gen/pdbox.py computes, so the
layout test's metrics are the GUI's: every object and message box's border within 3 pixels,
every comment's text inside its computed rectangle (3 pixels' slack).
Usage: gui_compare.py OUT_DIR FILE.pd...   (one line per mismatch; exit 1 if any)
"""
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "patches", "gen"))
import pdbox  # noqa: E402

SLACK = 3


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
            fields = line.split(" | ")
            head = fields[0].split()
            bbox = [float(v) for v in head[3:7]] if len(head) >= 7 else None
            cur.append((head[2], bbox, fields[1] if len(fields) > 1 else "",
                        fields[2] if len(fields) > 2 else ""))
    return windows


def main(out, files):
    problems, compared = [], 0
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
        drawn_boxes = [(b, tags) for (t, b, tags, _) in items
                       if t == "line" and tags.endswith(("R obj", "R msg")) and b]
        drawn_comments = [(b, text) for (t, b, tags, text) in items if t == "text" and tags.endswith("text text") and b]
        boxes = [b for b in top.boxes if b.kind in ("obj", "msg")]
        comments = [b for b in top.boxes if b.kind == "text"]
        if len(drawn_boxes) != len(boxes):
            problems.append(f"{f}: the GUI drew {len(drawn_boxes)} object and message boxes, the file has {len(boxes)}")
        for b, (bbox, tags) in zip(boxes, drawn_boxes):
            compared += 1
            # Tk's bbox of a one-pixel outline reaches up to 2 pixels past its corners
            if any(abs(u - v) > SLACK for u, v in zip(b.rect, bbox)):
                problems.append(f"{f}: [{b.text[:30]}] computed {tuple(int(v) for v in b.rect)}, drawn "
                                f"{tuple(int(v) for v in bbox)}")
        if len(drawn_comments) != len(comments):
            problems.append(f"{f}: the GUI drew {len(drawn_comments)} comments, the file has {len(comments)}")
        for b, (bbox, text) in zip(comments, drawn_comments):
            compared += 1
            x1, y1, x2, y2 = b.rect
            if bbox[0] < x1 - SLACK or bbox[1] < y1 - SLACK or bbox[2] > x2 + SLACK or bbox[3] > y2 + SLACK:
                problems.append(f"{f}: comment [{b.text[:30]}] computed {tuple(int(v) for v in b.rect)}, "
                                f"its text drawn at {tuple(int(v) for v in bbox)}")
    for p in problems:
        print("FAIL " + p)
    print(f"{compared} boxes and comments compared with the GUI's, {len(problems)} mismatches")
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1], sys.argv[2:]))
