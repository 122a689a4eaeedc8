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
