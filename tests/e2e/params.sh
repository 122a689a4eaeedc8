#!/usr/bin/env bash
# The settings tables (dsp/include/niw/util/params.hpp, listed by `niw params --tsv`)
# against what a user meets: every verb's --help lists each setting with its range and
# default, and a refused value exits 2 with the table's one line; in the real pd, every
# object refuses each out-of-range setting with the table's line and keeps its state,
# takes a good value, and shows it in status; every help patch's [pd reference] lists each
# setting (with its default), its status line and its creation argument.
set -uo pipefail
. "$(dirname "$0")/lib/common.sh"
trap '[ -n "${KEEP:-}" ] || rm -rf "$work"' EXIT

"$niw" params --tsv >"$work/params.tsv"
check "niw params --tsv exits 0" test $? -eq 0
"$niw" params >"$work/params.txt"
check "niw params lists [niw/floor]" grep -q '^\[niw/floor\], niw contacts' "$work/params.txt"
"$niw" params nothing >/dev/null 2>"$work/bad.err"
check "niw params names an unknown object" sh -c "test $? -eq 2 && grep -q \"no settings table for 'nothing'\" '$work/bad.err'"

NIW="$niw" TOP="$top" WORK="$work" /usr/bin/python3 - <<'EOF'
import csv, os, re, subprocess, sys
sys.path.insert(0, os.path.join(os.environ["TOP"], "tests/e2e/lib"))
from checks import check as _check, done

def check(name, ok, detail=None):
    if not _check(name, bool(ok)) and detail is not None: print("     got:", detail)

niw, top, work = os.environ["NIW"], os.environ["TOP"], os.environ["WORK"]
rows = list(csv.DictReader(open(f"{work}/params.tsv"), delimiter="\t"))
check(f"the tables have {len(rows)} settings for 5 objects", len(rows) > 30 and
      {r["object"] for r in rows} == {"floor", "contacts", "merge", "pivot", "navigate"})

def num(v):  # as the tables write numbers (params::number_text)
    return "%.0f" % v if v == int(v) and abs(v) < 1e10 else "%.10g" % v

def bounds(r):
    m = re.match(r"(?:odd, |whole, )?(-?[\d.e+-]+) to (-?[\d.e+-]+)", r["range"])
    if m: return float(m.group(1)), float(m.group(2)), False
    m = re.match(r"(?:odd, |whole, )?(>=?) (-?[\d.e+-]+)", r["range"])
    if m: return float(m.group(2)), None, m.group(1) == ">"
    return None, None, False

def refused(r):  # a value the setting's own range refuses
    lo, hi, lo_open = bounds(r)
    if r["kind"] == "odd": return lo + 1
    if hi is not None: return hi + 1
    return lo if lo_open else lo - 1

def admitted(r):  # a value it takes, not the default
    d = float(r["default"])
    if r["kind"] == "flag": return 1 - d
    if r["kind"] == "odd": return d + 2
    if r["kind"] == "integer": return d + 1
    return d * 1.5 if d else 0.5 if r["name"] != "lowpass_hz" else 10

# --- the command line: --help and the refusals
def squeeze(text):  # each option's wrapped lines as one
    out = []
    for line in text.split("\n"):
        if line.startswith(" " * 22) and out: out[-1] += " " + line.strip()
        else: out.append(line)
    return out

for verb in sorted({r["verb"] for r in rows if r["verb"]}):
    lines = squeeze(subprocess.run([niw, verb, "--help"], capture_output=True, text=True).stdout)
    extra = ["--paradigm", "bezel"] if verb == "navigate" else []
    for r in (r for r in rows if r["verb"] == verb and r["cli"]):
        line = next((l for l in lines if l.startswith(f"  {r['cli']} ") or l == f"  {r['cli']}"), None)
        if r["kind"] == "flag":
            want = "(on by default)" if r["default"] == "1" else "(off by default)"
        else:
            want = r["range"] + "; default " + ("from the t" if r["name"] == "rate_hz" else r["default"])
        check(f"niw {verb} --help: {r['cli']} with '{want}'", line is not None and r["description"] in line
              and want in line)
        if r["kind"] == "flag": continue
        v = num(refused(r))
        p = subprocess.run([niw, verb] + extra + [r["cli"], v, "/dev/null"], capture_output=True, text=True)
        err = p.stderr.strip().split("\n")
        want = f"niw {verb}: {r['cli']} {v}: {r['name']} must be {r['range']}"
        check(f"niw {verb} {r['cli']} {v}: exit 2 and the table's line", p.returncode == 2 and err == [want], err)

# --- the real pd: refusals, state kept, good values taken
objects = ["floor", "contacts", "merge", "pivot", "navigate"]
pd_rows = {o: [r for r in rows if r["object"] == o and r["pd"]] for o in objects}
bad = {o: [(r, refused(r)) for r in pd_rows[o] if r["kind"] != "flag"] for o in objects}
def send(parts): return " ".join(f"\\; {o}-in {m}" for o, m in parts)
messages = [  # fired in this order by [t b b b b]
    "\\; params-phase before " + send([(o, "status") for o in objects]) + " \\; params-phase bad",
    send([(o, f"{r['pd']} {num(v)}") for o in objects for r, v in bad[o]] +
         [(o, f"{pd_rows[o][0]['pd']} foo") for o in objects]),
    "\\; params-phase kept " + send([(o, "status") for o in objects]),
    send([(o, f"{r['pd']} {num(admitted(r))}") for o in objects for r in pd_rows[o]]) +
    " \\; params-phase taken " + send([(o, "status") for o in objects]) + " \\; pd quit 0",
]
# creation arguments: refused ones keep the defaults, good ones are taken
made = [("pivotbad", "pivot 2 0"), ("pivotgood", "pivot 2 0.5"), ("mergebad", "merge 100")]
messages[0] = messages[0].replace("\\; params-phase bad", send([(n, "status") for n, _ in made]) + " \\; params-phase bad")
boxes = ["#X obj 10 10 loadbang", "#X obj 10 40 t b b b b"]
for k, (o, box) in enumerate([(o, o) for o in objects] + made):
    boxes += [f"#X obj {10 + 200 * k} 300 r {o}-in", f"#X obj {10 + 200 * k} 330 niw/{box}",
              f"#X obj {10 + 200 * k} 360 print {o}"]
mstart = len(boxes)
boxes += [f"#X msg 10 {100 + 30 * j} {m}" for j, m in enumerate(messages)]
boxes += ["#X obj 500 10 r params-phase", "#X obj 500 40 print phase"]
wires = [(0, 0, 1, 0)] + [(1, 3 - j, mstart + j, 0) for j in range(4)]
for k, o in enumerate(objects + [n for n, _ in made]):
    b = 2 + 3 * k
    wires += [(b, 0, b + 1, 0), (b + 1, 3 if o == "floor" else 1, b + 2, 0)]  # the status outlet
wires.append((len(boxes) - 2, 0, len(boxes) - 1, 0))
with open(f"{work}/params.pd", "w") as f:
    f.write("#N canvas 0 50 900 600 12;\n" + "".join(b + ";\n" for b in boxes) +
            "".join("#X connect %d %d %d %d;\n" % w for w in wires))
p = subprocess.run(["timeout", "60", "pd", "-nogui", "-batch", "-noprefs", "-stderr", "-path", f"{top}/build/pd",
                    "-open", f"{work}/params.pd"], capture_output=True, text=True)
con = p.stderr.split("\n")
check("pd ran the settings patch", p.returncode == 0, p.stderr[-500:])

phase, status = None, {}
errors = []
for l in con:
    m = re.match(r"phase: (\w+)", l)
    if m: phase = m.group(1); continue
    m = re.match(r"(\w+): (\w+) (\S+)$", l)
    if m and m.group(1) in objects + [n for n, _ in made]:
        try: status[(phase, m.group(1), m.group(2))] = float(m.group(3))
        except ValueError: pass
    if l.startswith("error: niw/"): errors.append((phase, l))

for o in objects:
    for r, v in bad[o]:
        want = f"error: niw/{o}: {r['pd']} {num(v)}: {r['name']} must be {r['range']}; keeping {r['default']}"
        check(f"[niw/{o}] {r['pd']} {num(v)}: the table's line", ("bad", want) in errors, [e for e in errors if f": {r['pd']} " in e[1]][:2])
    r = pd_rows[o][0]
    want = f"error: niw/{o}: {r['pd']} foo: {r['name']} must be {r['range']}; keeping {r['default']}"
    check(f"[niw/{o}] {r['pd']} foo: the table's line", ("bad", want) in errors)
    for r in pd_rows[o]:
        d = float(r["default"])
        for ph, want in (("before", d), ("kept", d), ("taken", admitted(r))):
            got = status.get((ph, o, r["pd"]))
            check(f"[niw/{o}] status {r['pd']} after '{ph}': {num(want)}", got is not None and
                  abs(got - want) <= 1e-6 * max(1, abs(want)), got)
row = lambda o, pd: next(r for r in rows if r["object"] == o and (r["pd"] or r["name"]) == pd)
made_errors = [e for ph, e in errors if ph is None]
for name, o, arg, v in (("pivotbad", "pivot", "radius", "0"), ("mergebad", "merge", "sources", "100")):
    r = row(o, arg)
    want = f"error: niw/{o}: argument {r['arg']} ({arg}) {v}: {r['name']} must be {r['range']}; keeping the defaults"
    check(f"[niw/{o} ...{v}]: the table's line", want in made_errors, made_errors)
for name, pd, want in (("pivotbad", "dwell", 1), ("pivotbad", "radius", 0.25), ("pivotgood", "dwell", 2),
                       ("pivotgood", "radius", 0.5), ("mergebad", "sources", 2)):
    got = status.get(("before", name, pd))
    check(f"{dict(made)[name]}: status {pd} {want}", got is not None and abs(got - want) < 1e-6, got)
nbad = sum(len(bad[o]) + 1 for o in objects)
check(f"exactly {nbad} error lines while refusing, 2 at creation", len(made_errors) == 2 and
      len(errors) == nbad + 2 and all(e[0] in ("bad", None) for e in errors), [e for e in errors if e[0] != "bad"][:4])

# --- the help patches' [pd reference]
def reference(path):  # (section, label, description) of each row, subpatches included
    recs = [x.strip().replace("\n", " ") for x in open(path).read().split(";\n")]
    start = next(i for i, x in enumerate(recs) if re.match(r"#N canvas .* reference 0$", x))
    end = next(i for i in range(start, len(recs)) if recs[i].startswith("#X restore") and "pd reference" in recs[i])
    unescape = lambda t: t.replace(" \\,", ",").replace(" \\;", ";").replace("\\$", "$")
    section, out, label = None, [], None
    for x in recs[start:end]:
        m = re.search(r"cnv .* empty empty (INLETS?|OUTLETS?|ARGUMENTS?):", x)
        if m: section = m.group(1).rstrip("S") + "S"; label = None; continue
        m = re.match(r"#X text (\d+) (\d+) (.*?)(?:, f \d+)?$", x)
        if not m: label = None; continue
        t = unescape(m.group(3))
        if m.group(1) == "20": label = (m.group(2), t[:-2] if t.endswith(" -") else t)
        elif m.group(1) == "340" and label and label[0] == m.group(2): out.append((section, label[1], t)); label = None
    return out

for o in objects:
    ref = reference(f"{top}/help/{o}-help.pd")
    ins = [(re.sub(r"^\d\w\w: ", "", l), d) for s, l, d in ref if s == "INLETS"]
    for r in pd_rows[o]:
        row = next((d for l, d in ins if re.match(re.escape(r["pd"]) + r"( <[^>]*>)?$", l)), None)
        check(f"help/{o}-help.pd lists '{r['pd']}' with its default {r['default']}", row is not None and
              re.search(r"default " + re.escape(r["default"]) + r"\b", row), row)
    st = next((d for s, l, d in ref if s == "OUTLETS" and "on status:" in d), "")
    named = set(re.findall(r"[a-z]+", st.split("on status:")[1])) if st else set()
    missing = [r["pd"] for r in pd_rows[o] if r["pd"] not in named]
    check(f"help/{o}-help.pd: status lists every setting", st and not missing, missing)
    for r in (r for r in rows if r["object"] == o and r["arg"] != "0"):
        row = next((d for s, l, d in ref if s == "ARGUMENTS" and l.startswith(r["arg"] + ")")), "")
        check(f"help/{o}-help.pd: argument {r['arg']} is {r['pd'] or r['name']} (default {r['default']})",
              r["pd"] in row and "default " + r["default"] in row, row)
done()
EOF
check "the tables against help, pd and the patches" test $? -eq 0

[ "$fails" -eq 0 ] && echo "params: all passed" || echo "params: $fails failed"
exit $((fails > 0))
