"""A Pd patch written from Python: boxes numbered in order, wires by number, subpatches
as one box of their parent. Used by the generators in this folder."""


class Canvas:
    """One Pd canvas: boxes are numbered in order; a subpatch is one box of its parent."""

    def __init__(self, header):
        self.lines, self.links, self.n, self.header = [], [], 0, header

    def add(self, line):
        self.lines.append(line)
        self.n += 1
        return self.n - 1

    def obj(self, x, y, text):
        return self.add(f"#X obj {x} {y} {text};")

    def msg(self, x, y, text):
        return self.add(f"#X msg {x} {y} {text};")

    def text(self, x, y, text, width=None):
        return self.add(f"#X text {x} {y} {text}" + (f", f {width};" if width else ";"))

    def sub(self, x, y, name, canvas):
        return self.add("\n".join([canvas.header] + canvas.lines + canvas.links) + f"\n#X restore {x} {y} pd {name};")

    def wire(self, a, outlet, b, inlet=0):
        self.links.append(f"#X connect {a} {outlet} {b} {inlet};")

    def chain(self, *boxes):
        for a, b in zip(boxes, boxes[1:]):
            self.wire(a, 0, b, 0)

    def render(self):
        return "\n".join([self.header] + self.lines + self.links) + "\n"


def pressure_map_cells(m, x, y, c):
    """The floor's 12 x 12 sensors as cells of c pixels (2 x 2 per tile, y up) at (x, y) on
    canvas m, named $0-cell-K (K = 12 i + j), with the tile edges drawn over them."""
    for i in range(12):
        for j in range(12):
            k = 12 * i + j
            m.obj(x + j * c, y + (11 - i) * c,
                  f"cnv 1 {c - 1} {c - 1} empty \\$0-cell-{k} empty 0 0 0 8 #fcfcfc #404040 0")
    for t in range(7):  # tile edges every two cells
        m.obj(x + 2 * t * c - 1, y, f"cnv 1 1 {12 * c} empty empty empty 0 0 0 8 #000000 #000000 0")
        m.obj(x, y + 2 * t * c - 1, f"cnv 1 {12 * c} 1 empty empty empty 0 0 0 8 #000000 #000000 0")


def pressure_map_driver(s, frames):
    """In subpatch s: 20 times a second the latest frame from receiver `frames` colours the
    cells $0-cell-K, white 0 N to red 250 N and more. Returns the [metro] box, whose ticks
    can drive other drawing."""
    lb = s.obj(10, 80, "loadbang")
    tick = s.obj(10, 110, "metro 50")
    rfr = s.obj(200, 80, f"r {frames}")
    fs = s.obj(200, 140, "list store")
    ase = s.obj(200, 170, "array set \\$0-map")
    s.obj(200, 230, "table \\$0-map 144")
    td = s.obj(10, 140, "t b b b")
    m144 = s.msg(10, 200, "144")
    un = s.obj(10, 230, "until")
    cnt = s.obj(10, 260, "f")
    inc = s.obj(50, 260, "+ 1")
    z = s.msg(60, 230, "0")  # below [until]: its wire to [f]'s right inlet passes clear
    tff = s.obj(10, 290, "t f f")
    # the cell's name on the left, its colour to the right: each wire keeps to its column
    mk = s.obj(10, 350, "makefilename \\$0-cell-%d")
    tr = s.obj(200, 320, "tabread \\$0-map")
    ex = s.obj(200, 350, "expr int(255*(1 - min(max($f1/250 \\, 0) \\, 1)))*257")
    mfc = s.obj(200, 375, "makefilename #ff%04x")
    mc = s.msg(200, 400, "color \\$1")
    snd = s.obj(200, 430, "send")
    s.chain(lb, tick, td)
    s.wire(rfr, 0, fs, 1)
    s.wire(td, 2, fs)
    s.wire(fs, 0, ase)
    s.wire(td, 1, z)
    s.wire(z, 0, cnt, 1)
    s.wire(td, 0, m144)
    s.chain(m144, un, cnt, inc)
    s.wire(inc, 0, cnt, 1)
    s.wire(cnt, 0, tff)
    s.wire(tff, 1, mk)
    s.wire(mk, 0, snd, 1)
    s.chain(tff, tr, ex, mfc, mc, snd)
    return tick


LABEL_W = 24  # characters: the width of the settings' console labels


def ports_settings(name, listen_default, listen_what, connections):
    """The `settings` subpatch of a server patch NAME.pd: the UDP port it listens on
    (abstraction argument 1 or listen_default, None: none; receiver NAME-listen) -> $0-listen, the
    [netsend] targets in `connections` as (argument, default port, receiver, send name,
    label) -> connect/disconnect to the send name, and NAME-rate -> $0-rate. Every change
    prints one line on [print NAME]."""
    s = Canvas("#N canvas 80 80 960 600 settings 0;")
    s.text(10, 10, "ports: the abstraction's arguments (0 or none = the default) \\, then the "
           f"{name}-* receivers. Each change prints one line.", 100)
    # a column per port, wires straight down; [t a a b] disconnects first, then prints
    lb = s.obj(10, 50, "loadbang")
    listens = listen_default is not None
    n = int(listens) + len(connections)
    tb = s.obj(10, 80, "t" + " b" * max(n, 1))
    s.wire(lb, 0, tb)
    pr = s.obj(130, 330, f"print {name}")
    if listens:
        a1 = s.obj(10, 120, "f \\$1")
        e1 = s.obj(10, 150, f"expr if($f1 == 0 \\, {listen_default} \\, $f1)")
        rl = s.obj(120, 180, f"r {name}-listen")
        t1 = s.obj(10, 210, "t f f")
        ml = s.msg(10, 240, "listen \\$1")
        sl = s.obj(10, 270, "s \\$0-listen")
        pl = s.msg(130, 240, f"listening on port \\$1 for {listen_what}, f {LABEL_W - 4}")
        s.wire(tb, 0, a1)
        s.chain(a1, e1, t1, ml, sl)
        s.wire(rl, 0, t1)
        s.wire(t1, 1, pl)
        s.wire(pl, 0, pr)
    for k, (argn, default_port, receiver, send, label) in enumerate(connections):
        # the abstraction argument or the default port on localhost, and a receiver
        # HOST PORT that reconnects
        x = 300 + 330 * k
        a = s.obj(x, 120, f"f \\${argn}")
        e = s.obj(x, 150, f"expr if($f1 == 0 \\, {default_port} \\, $f1)")
        m = s.msg(x, 180, "localhost \\$1")
        r = s.obj(x + 120, 180, f"r {receiver}")
        lst = s.obj(x, 240, "list")
        t = s.obj(x, 270, "t a a b")
        disc = s.msg(x + 60, 300, "disconnect")
        sd = s.obj(x + 60, 330, f"s {send}")
        p = s.msg(x + 180, 300, f"{label} to \\$1:\\$2, f {LABEL_W - 8}")
        pp = s.obj(x + 180, 310 + text_height(f"{label} to \\$1:\\$2", LABEL_W - 8), f"print {name}")
        c = s.msg(x, 360, "connect \\$1 \\$2")
        out = s.obj(x, 390, f"s {send}")
        s.wire(tb, int(listens) + k, a)
        s.chain(a, e, m, lst, t)
        s.wire(r, 0, lst)
        s.wire(t, 2, disc)
        s.wire(disc, 0, sd)
        s.wire(t, 1, p)
        s.wire(p, 0, pp)
        s.wire(t, 0, c)
        s.wire(c, 0, out)
    rr = s.obj(10, 380, f"r {name}-rate")
    mr = s.msg(10, 410, "rate \\$1")
    sr = s.obj(10, 440, "s \\$0-rate")
    s.chain(rr, mr, sr)
    s.pr = pr  # the [print NAME] box, for more lines
    return s


def stream_status(name, objects, second, second_fields, on_stop=None):
    """The `status` subpatch of a server patch NAME.pd: one console line on [print NAME]
    from the counters of [niw/floor] (receiver $0-floor-status) and of a second object
    (receiver `second`, its status fields `second_fields`), on NAME-status, when a stream
    starts, every 10 s while it runs, and when it stops (no frame on $0-frame-number for
    1 s). Both objects get `status` from $0-status-request. on_stop: a message box sent
    when a stream stops."""
    s = Canvas("#N canvas 80 80 1040 790 status 0;")
    s.text(10, 10, f"one console line from the counters of {objects}: on "
           f"{name}-status \\, when a stream starts \\, every 10 s while it runs \\, and when "
           "it stops (no frame for 1 s)", 120)
    rs = s.obj(10, 60, f"r {name}-status")
    st = s.obj(10, 90, "t b b")
    ms = s.msg(60, 120, "status")
    sst = s.obj(60, 150, "s \\$0-status-request")
    rf = s.obj(200, 180, "r \\$0-floor-status")
    rc = s.obj(700, 260, f"r {second}")
    floor_fields = ["frames", "lost", "late", "badlength", "nonfinite", "malformed", "unknown", "incomplete"]
    route_f = s.obj(200, 210, "route " + " ".join(floor_fields))
    route_c = s.obj(700, 290, "route " + " ".join(second_fields))
    ff = s.obj(10, 250, "f")
    fields = floor_fields + second_fields
    # [pack] below both routes: the second one's wires pass under the first
    pk = s.obj(10, 350, "pack" + " f" * len(fields))
    line = s.msg(10, 380, " ".join(f"{f} \\${k + 1}" for k, f in enumerate(fields)))
    pr = s.obj(10, 740, f"print {name}")
    s.wire(rs, 0, st)
    s.wire(st, 1, ms)
    s.wire(ms, 0, sst)
    s.wire(st, 0, ff)
    s.wire(rf, 0, route_f)
    s.wire(rc, 0, route_c)
    s.wire(route_f, 0, ff, 1)
    for k in range(1, len(floor_fields)):
        s.wire(route_f, k, pk, k)
    for k in range(len(second_fields)):
        s.wire(route_c, k, pk, len(floor_fields) + k)
    s.chain(ff, pk, line, pr)
    # stream start / stop / every 10 s: $0-idle is 1 from a stop to the next frame; the
    # first frame after it prints "stream started", no frame for 1 s "stream stopped"
    rn = s.obj(500, 450, "r \\$0-frame-number")
    tn = s.obj(500, 480, "t b b")
    ri = s.obj(670, 480, "r \\$0-idle")
    sp = s.obj(590, 510, "spigot 1")
    dl = s.obj(500, 540, "delay 1000")
    tstart = s.obj(590, 570, "t b b")
    m0 = s.msg(550, 600, "0")
    si0 = s.obj(550, 630, "s \\$0-idle")
    mstart = s.msg(660, 630, "stream started")
    pstart = s.obj(660, 660, f"print {name}")
    tstop = s.obj(500, 690, "t b b b")
    m1 = s.msg(500, 730, "1")
    si1 = s.obj(500, 760, "s \\$0-idle")
    status_now = s.obj(580, 730, f"s {name}-status")
    mstop = s.msg(760, 730, "stream stopped")
    pstop = s.obj(760, 760, f"print {name}")
    lb2 = s.obj(800, 330, "loadbang")
    met = s.obj(800, 360, "metro 10000")
    running = s.obj(800, 390, "spigot 0")
    sst2 = s.obj(800, 420, f"s {name}-status")
    ri2 = s.obj(920, 330, "r \\$0-idle")
    nidle = s.obj(920, 360, "== 0")
    s.wire(rn, 0, tn)
    s.wire(tn, 0, dl)
    s.wire(tn, 1, sp)
    s.wire(ri, 0, sp, 1)
    s.wire(sp, 0, tstart)
    s.wire(tstart, 0, m0)
    s.wire(m0, 0, si0)
    s.wire(tstart, 1, mstart)
    s.wire(mstart, 0, pstart)
    s.wire(dl, 0, tstop)
    s.wire(tstop, 0, m1)
    s.wire(m1, 0, si1)
    s.wire(tstop, 1, status_now)
    s.wire(tstop, 2, mstop)
    s.wire(mstop, 0, pstop)
    if on_stop:
        s.wire(tstop, 2, s.msg(900, 730, on_stop))
    s.chain(lb2, met, running, sst2)
    s.chain(ri2, nidle)
    s.wire(nidle, 0, running, 1)
    return s


def message_table(m, x, y, rows, name_w=34, desc_x=None, desc_w=46, font=12):
    """A two-column table of comments on canvas m from (x, y): each row's name (wrapped at
    name_w characters) and, at desc_x, its description (desc_w); each row starts below the
    taller of the two. Returns the y below the table."""
    import pdbox
    fw, fh = pdbox.font_metrics(font)
    desc_x = desc_x if desc_x is not None else x + name_w * fw + 12
    for name, what in rows:
        m.text(x, y, name, name_w)
        m.text(desc_x, y, what, desc_w)
        h = max(pdbox.box_rect("text", 0, 0, pdbox.display_text(pdbox.atoms(t)), w, fw, fh)[3]
                for t, w in ((name, name_w), (what, desc_w)))
        y += h + 3
    return y


def frame_demo(path, what, send, rate_hz=25):
    """The `demo` subpatch: while receiver $0-demo is non-zero, the recorded frames in
    `path` (a text file beside the patch, one frame of values a line) go to `send` at
    rate_hz, looping. Reading happens when the patch opens, playing costs one [text get]
    a frame."""
    s = Canvas("#N canvas 120 120 620 400 demo 0;")
    s.text(10, 10, f"{what} Played while the toggle on the main canvas is on \\, "
           f"{rate_hz} frames a second \\, round and round.", 80)
    lb = s.obj(10, 70, "loadbang")
    tl = s.obj(10, 100, "t b b")
    rd = s.msg(10, 130, f"read -c {path}")
    td = s.obj(10, 160, "text define \\$0-rec")
    sz = s.obj(260, 130, "text size \\$0-rec")
    rdemo = s.obj(10, 210, "r \\$0-demo")
    met = s.obj(10, 240, f"metro {1000 // rate_hz}")
    cnt = s.obj(10, 270, "f")
    inc = s.obj(60, 270, "+ 1")
    md = s.obj(60, 300, "mod 1")
    get = s.obj(10, 330, "text get \\$0-rec")
    out = s.obj(10, 360, f"s {send}")
    s.chain(lb, tl)
    s.wire(tl, 1, rd)
    s.wire(rd, 0, td)
    s.wire(tl, 0, sz)
    s.wire(sz, 0, md, 1)
    s.chain(rdemo, met, cnt, get, out)
    s.wire(cnt, 0, inc)
    s.chain(inc, md)
    s.wire(md, 0, cnt, 1)
    return s


def demo_toggle(m, x, y, what, receive, width=50):
    """The demo's toggle (sends $0-demo; `receive` 1/0 switches it from outside, e.g.
    pd -send "floor-server-demo 1") and what it plays, on canvas m at (x, y); returns the
    y below them."""
    m.obj(x, y, f"tgl 19 0 \\$0-demo {receive} empty 17 7 0 10 #fcfcfc #000000 #000000 0 1")
    return text_block(m, x + 26, y, what, width) + 12


def text_height(text, width, font=12):
    """The height in pixels of a comment of `text` (as written in the .pd file) wrapped at
    `width` characters."""
    import pdbox
    fw, fh = pdbox.font_metrics(font)
    return pdbox.box_rect("text", 0, 0, pdbox.display_text(pdbox.atoms(text)), width, fw, fh)[3]


def text_block(m, x, y, text, width, font=12):
    """A comment on m at (x, y); returns the y just below it."""
    m.text(x, y, text, width)
    return y + text_height(text, width, font)


def event_demo(path, what, send):
    """The `demo` subpatch for recorded events: each line of `path` (beside the patch) is
    "MS MESSAGE...": MS milliseconds after the line before, MESSAGE goes to `send`; a line
    "MS end" starts again from the top. Plays while receiver $0-demo is non-zero."""
    s = Canvas("#N canvas 120 120 640 560 demo 0;")
    s.text(10, 10, f"{what} Played while the toggle on the main canvas is on \\, round and round.", 80)
    lb = s.obj(10, 70, "loadbang")
    rd = s.msg(10, 100, f"read -c {path}")
    td = s.obj(10, 130, "text define \\$0-rec")
    rdemo = s.obj(250, 70, "r \\$0-demo")
    sel = s.obj(250, 100, "sel 0")
    stop = s.msg(250, 130, "stop")
    on = s.obj(330, 130, "t b b b")
    first = s.msg(460, 160, "0")  # the first line: on, and after "end"
    son = s.obj(330, 205, "s \\$0-demo-next")
    rnext = s.obj(10, 170, "r \\$0-demo-next")
    rrew = s.obj(460, 130, "r \\$0-demo-rewind")
    idx = s.obj(10, 200, "f")
    tf = s.obj(10, 230, "t f f")
    inc = s.obj(80, 230, "+ 1")
    get = s.obj(10, 270, "text get \\$0-rec")
    spl = s.obj(10, 300, "list split 1")
    dl = s.obj(150, 330, "delay")
    tb = s.obj(150, 360, "t b b")
    snext = s.obj(150, 400, "s \\$0-demo-next")
    store = s.obj(10, 400, "list store")
    trim = s.obj(10, 430, "list trim")
    rend = s.obj(10, 460, "route end")
    again = s.msg(10, 490, "0")
    srew = s.obj(10, 520, "s \\$0-demo-rewind")
    out = s.obj(120, 490, f"s {send}")
    s.chain(lb, rd, td)
    s.chain(rdemo, sel, stop, dl)
    s.wire(sel, 1, on)
    s.wire(on, 2, stop)
    s.wire(on, 1, first)
    s.wire(first, 0, idx, 1)
    s.wire(on, 0, son)
    s.wire(rnext, 0, idx)
    s.wire(rrew, 0, first)
    s.chain(idx, tf, get, spl, dl, tb)
    s.wire(tf, 1, inc)
    s.wire(inc, 0, idx, 1)
    s.wire(spl, 1, store, 1)
    s.wire(tb, 1, store)
    s.wire(tb, 0, snext)
    s.chain(store, trim, rend, again, srew)
    s.wire(rend, 1, out)
    return s
