#!/usr/bin/env bash
# What [niw/fbeq~ -channels 36 32 bark LOWDELAY] costs inside pd, against the bank alone
# (bench/eq.cpp BM_WarpedFbeBank36): pd -batch runs SECONDS of audio at 48 kHz in
# 64-sample blocks with [noise~] into all 36 inlets, once with the object and once without
# it (the same patch otherwise); the object's share is the difference in CPU time (user +
# system, from the kernel's accounting of the child) per second of audio. The same for 36
# single-channel [niw/fbeq~ 32 bark LOWDELAY] (what floor-haptics.pd ran before). Prints
# one line per case: cpu_fraction as bench/eq prints it.
# Run from the top after `make externals`:   bench/fbeq_pd_cost.sh [SECONDS]
set -eu
top=$(cd "$(dirname "$0")/.." && pwd)
seconds=${1:-60}
NIW_TOP=$top PYTHONPATH=$top/tests/e2e/lib:$top/patches/gen /usr/bin/python3 - "$top" "$seconds" <<'PY'
import os, resource, subprocess, sys, tempfile
from pdpatch import Canvas
top, seconds = sys.argv[1], float(sys.argv[2])

def patch(path, body):
    m = Canvas("#N canvas 0 50 800 600 10;")
    lb = m.obj(10, 10, "loadbang")
    m.wire(lb, 0, m.msg(10, 40, "\\; pd dsp 1"))
    d = m.obj(200, 10, f"delay {1000 * seconds}")
    m.wire(lb, 0, d)
    m.wire(d, 0, m.msg(200, 40, "\\; pd quit"))
    nz = m.obj(10, 80, "noise~")
    body(m, nz)
    open(path, "w").write(m.render())

def cpu(path):
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(["pd", "-nogui", "-batch", "-nosound", "-noprefs", "-r", "48000", "-path",
                    os.path.join(top, "build", "pd"), "-open", path], check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)

def multi(lowdelay):
    def body(m, nz):
        o = m.obj(10, 120, f"niw/fbeq~ -channels 36 32 bark {lowdelay}")
        for c in range(36):
            m.wire(nz, 0, o, c)
    return body

def singles(lowdelay):
    def body(m, nz):
        for c in range(36):
            m.wire(nz, 0, m.obj(10 + 20 * c, 120 + 10 * c, f"niw/fbeq~ 32 bark {lowdelay}"))
    return body

with tempfile.TemporaryDirectory() as t:
    base_path = os.path.join(t, "base.pd")
    patch(base_path, lambda m, nz: None)
    base = min(cpu(base_path) for _ in range(2))
    for name, body in [("one [niw/fbeq~ -channels 36 32 bark 0]", multi(0)),
                       ("one [niw/fbeq~ -channels 36 32 bark 1]", multi(1)),
                       ("36 [niw/fbeq~ 32 bark 0]", singles(0)),
                       ("36 [niw/fbeq~ 32 bark 1]", singles(1))]:
        p = os.path.join(t, "case.pd")
        patch(p, body)
        c = min(cpu(p) for _ in range(2))
        print(f"{name}: cpu_fraction={(c - base) / seconds:.4f} (pd without it: {base / seconds:.4f})")
PY
