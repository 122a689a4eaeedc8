"""Moves boxes so that no wire runs through a box or comment (geometry: pdbox.py, wires:
pdwires.py), keeping the rest of the layout.

A greedy search per canvas: for every wire through a box it tries moving the box it
crosses, the wire's source or its sink (with their labels) left, right, up or down just
far enough to clear it, lining the sink up under the source (a straight wire down), and
pushing the crossed box's row to the right or everything below it down; it takes the move
that lowers the cost most and repeats. The cost counts overlaps (never allowed), wires
through boxes, boxes outside a 1280 x 800 window, and a little for each pixel a box moved
from where its author put it and for each slanted wire, so columns stay columns. [cnv]
panels and map cells never move. Used by pdtidy.tidy(); deterministic.
"""
import pdbox
import pdwires

STEP = 5  # pixels: the moves' grain
REACH = 600  # pixels: the farthest a box moves in one step
LIMIT_W, LIMIT_H = 1280 - 40, 800 - 40  # room for the window's margin (pdtidy.MARGIN)
OVERLAP, CROSS, OUTSIDE = 1e6, 100.0, 1e4  # OUTSIDE: per pixel
MOVED, SLANT = 0.02, 0.01


class _State:
    def __init__(self, c, where, units):
        self.c, self.where = c, where
        self.units = units
        self.unit_of = {}
        for i, u in enumerate(units):
            for b in u:
                self.unit_of[id(b)] = i
        self.movable = [not any(b.kind == "cnv" for b in u) for u in units]
        self.things = c.boxes + c.labels
        self.solid = [b for b in self.things if b.kind != "cnv"]
        self.orig = {id(b): b.rect for b in self.things}
        by_index = {b.index: b for b in c.boxes}
        self.wires = []
        for w in c.wires:
            s, d = by_index.get(w[0]), by_index.get(w[2])
            if s is None or d is None:
                continue
            si, di = pdwires.iolets(s, where), pdwires.iolets(d, where)
            if si is None or di is None or w[1] >= si[1] or w[3] >= di[0]:
                continue
            self.wires.append((w, s, d, si[1], di[0]))
        self.attached = {}
        for k, wire in enumerate(self.wires):
            for b in (wire[1], wire[2]):
                self.attached.setdefault(self.unit_of[id(b)], set()).add(k)
        # a wire's ends move with its boxes: keep them as offsets from the boxes' corners
        self.ends = []
        for wire in self.wires:
            p, q = self.segment(wire)
            s, d = wire[1], wire[2]
            self.ends.append((s, p[0] - s.rect[0], p[1] - s.rect[1], d, q[0] - d.rect[0], q[1] - d.rect[1]))

    def segment(self, wire):
        w, s, d, nout, nin = wire
        rs, rd = pdwires.io_rect(s), pdwires.io_rect(d)
        return ((pdwires.iolet_x(rs, w[1], nout), rs[3]), (pdwires.iolet_x(rd, w[3], nin), rd[1]))

    def shift(self, units, dx, dy):
        for i in units:
            for b in self.units[i]:
                x1, y1, x2, y2 = b.rect
                b.rect = (x1 + dx, y1 + dy, x2 + dx, y2 + dy)

    def seg(self, k):
        s, ax, ay, d, bx, by = self.ends[k]
        return (s.rect[0] + ax, s.rect[1] + ay), (d.rect[0] + bx, d.rect[1] + by)

    def crossings(self):
        out = []
        for k, wire in enumerate(self.wires):
            p, q = self.seg(k)
            for b in self.solid:
                if b.index in (wire[0][0], wire[0][2]):
                    continue
                if pdwires.segment_hits(p, q, b.rect):
                    out.append((k, b))
        return out

    def cost(self, units):
        """The cost of everything that involves the boxes of `units`."""
        S = set(units)
        inside = [b for i in S for b in self.units[i]]
        total = 0.0
        for a in inside:
            ua = self.unit_of[id(a)]
            for b in self.things:
                ub = self.unit_of.get(id(b))
                if ub == ua or (ub in S and id(b) <= id(a)):
                    continue
                if pdbox.overlap(a.rect, b.rect) and not pdbox.allowed(a, b):
                    total += OVERLAP
            x1, y1, x2, y2 = a.rect
            # by how far: a box already outside may move in, never further out
            total += OUTSIDE * (max(0, -x1) + max(0, -y1) + max(0, x2 - LIMIT_W) + max(0, y2 - LIMIT_H))
            o = self.orig[id(a)]
            if a.kind != "label":
                total += MOVED * (abs(x1 - o[0]) + abs(y1 - o[1]))
        solid_in = [b for b in inside if b.kind != "cnv"]
        mine = set()
        for i in S:
            mine |= self.attached.get(i, set())
        if solid_in:
            g = pdwires.GRAZE
            bx1 = min(b.rect[0] for b in solid_in) - g
            by1 = min(b.rect[1] for b in solid_in) - g
            bx2 = max(b.rect[2] for b in solid_in) + g
            by2 = max(b.rect[3] for b in solid_in) + g
        for k, wire in enumerate(self.wires):
            w = wire[0]
            attached = k in mine
            p, q = self.seg(k)
            if attached:
                obstacles = self.solid
                total += SLANT * abs(p[0] - q[0])
            else:
                if not solid_in or max(p[0], q[0]) < bx1 or min(p[0], q[0]) > bx2 \
                        or max(p[1], q[1]) < by1 or min(p[1], q[1]) > by2:
                    continue
                obstacles = solid_in
            for b in obstacles:
                if b.index in (w[0], w[2]):
                    continue
                if pdwires.segment_hits(p, q, b.rect):
                    total += CROSS
        return total

    def delta(self, units, dx, dy):
        before = self.cost(units)
        self.shift(units, dx, dy)
        after = self.cost(units)
        self.shift(units, -dx, -dy)
        return after - before

    def clearing(self, units, k_wire, b, dx1, dy1):
        """The smallest multiple of (dx1, dy1) that takes the wire clear of box b when
        `units` move, or None."""
        for k in range(1, REACH // STEP + 1):
            self.shift(units, dx1 * k, dy1 * k)
            p, q = self.seg(k_wire)
            hit = pdwires.segment_hits(p, q, b.rect)
            self.shift(units, -dx1 * k, -dy1 * k)
            if not hit:
                return dx1 * k, dy1 * k
        return None


def _candidates(st, k, b):
    w, s, d = st.wires[k][0], st.wires[k][1], st.wires[k][2]
    ub, us, ud = st.unit_of[id(b)], st.unit_of[id(s)], st.unit_of[id(d)]
    out = []
    for u in (ub, us, ud):
        if not st.movable[u]:
            continue
        for dx1, dy1 in ((STEP, 0), (-STEP, 0), (0, STEP), (0, -STEP)):
            m = st.clearing((u,), k, b, dx1, dy1)
            if m:
                out.append(((u,), m[0], m[1]))
    p, q = st.seg(k)
    if p[0] != q[0]:
        if st.movable[ud]:
            out.append(((ud,), p[0] - q[0], 0))
        if st.movable[us]:
            out.append(((us,), q[0] - p[0], 0))
    if st.movable[ub]:
        x1, y1, x2, y2 = b.rect
        row = tuple(i for i, u in enumerate(st.units) if st.movable[i] and any(
            t.rect[1] < y2 and y1 < t.rect[3] and t.rect[0] >= x1 - 1 for t in u))
        m = st.clearing(row, k, b, STEP, 0)
        if m and ud not in row and us not in row:
            out.append((row, m[0], 0))
        below = tuple(i for i, u in enumerate(st.units) if st.movable[i] and min(t.rect[1] for t in u) >= y1 - 1)
        if us not in below:
            m = st.clearing(below, k, b, 0, STEP)
            if m:
                out.append((below, 0, m[1]))
    return out


def untangle_canvas(c, recs, where=None, rounds=400):
    """Moves the boxes of canvas c (rewriting their records in recs); returns the number
    of wires still through a box."""
    import pdtidy
    st = _State(c, where, pdtidy.units(c))
    for _ in range(rounds):
        hits = st.crossings()
        if not hits:
            break
        best = None
        seen = set()
        for k, b in hits:
            for units, dx, dy in _candidates(st, k, b):
                key = (units, dx, dy)
                if key in seen:
                    continue
                seen.add(key)
                dl = st.delta(units, dx, dy)
                if best is None or dl < best[0]:
                    best = (dl, units, dx, dy)
        if best is None or best[0] >= -1e-9:
            break
        st.shift(best[1], best[2], best[3])
    moved = set()
    for u in st.units:
        for b in u:
            if b.kind == "label" or b.rec is None or b.rec in moved:
                continue
            o = st.orig[id(b)]
            dx, dy = b.rect[0] - o[0], b.rect[1] - o[1]
            if dx or dy:
                pdtidy.move(recs, b.rec, dx, dy)
                moved.add(b.rec)
    return len({id(h[0]) for h in st.crossings()})


def untangle(text, where=None, skip=("reference",)):
    """The patch text with each canvas's boxes moved off its wires (canvases named in
    `skip` left alone)."""
    import pdtidy
    recs = pdtidy.records(text)
    top = pdbox.parse(text, is_text=True)
    for c in pdbox.canvases(top):
        if c.name in skip or not c.wires:
            continue
        untangle_canvas(c, recs, where)
    return pdtidy.join(recs)
