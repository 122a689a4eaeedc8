#!/usr/bin/python3
"""Scores `niw locate` against a simulated walk's truth (docs/pavement-slabs.md).

usage: pavement_score.py NAME ROLE TRUTH.csv STEPS.csv [STRETCHES.csv [FOOTPRINTS.csv]]

Prints one line `key=value ...` for bench/pavement_family.sh. A detection matches a true
step starting within -0.02..+0.10 s of it (the rule of `niw locate --truth`). Inside the
area: line exact, within one line, tile exact, and the median and 90th-percentile distance
of the estimate (x, y) from the step; outside: the share on the nearest edge line, for
steps beyond or behind the boundary up to 1 m out and, apart, beside the area; recall;
false steps, and of them those inside a stretch of silence or noise. With a scattered
library (footprints.csv file,x,y): the share of steps inside the area reported at the
library point nearest to them (within 1 cm), `nearest`.
"""
import csv
import sys


def pct(n, m):
    return 100.0 * n / m if m else float('nan')


def quantile(v, q):
    if not v:
        return float('nan')
    v = sorted(v)
    return v[min(len(v) - 1, int(q * (len(v) - 1) + 0.5))]


def main():
    name, role, truth_path, steps_path = sys.argv[1:5]
    truth = list(csv.DictReader(open(truth_path)))
    found = list(csv.DictReader(open(steps_path)))
    stretches = list(csv.DictReader(open(sys.argv[5]))) if len(sys.argv) > 5 else []
    library = list(csv.DictReader(open(sys.argv[6]))) if len(sys.argv) > 6 else []
    scattered = bool(library) and 'row' not in library[0]
    used, pairs = set(), []
    for t in truth:
        for j, d in enumerate(found):
            if j not in used and float(t['t']) - 0.02 <= float(d['t']) <= float(t['t']) + 0.10:
                used.add(j)
                pairs.append((t, d))
                break
    zone = lambda t: t.get('zone') or ('inside' if t['inside'] == '1' else 'outside')
    inside = [p for p in pairs if zone(p[0]) == 'inside']
    front_back = [p for p in pairs if zone(p[0]) in ('beyond', 'behind')]
    beside = [p for p in pairs if zone(p[0]) == 'beside']
    same_line = lambda ps: sum(t['row'] == d['row'] for t, d in ps)
    err = [100.0 * ((float(t['x']) - float(d['x'])) ** 2 + (float(t['y']) - float(d['y'])) ** 2) ** 0.5 for t, d in inside]
    false = [d for j, d in enumerate(found) if j not in used]
    in_stretch = [d for d in false if any(float(s['t0']) <= float(d['t']) <= float(s['t1']) for s in stretches)]
    v = dict(
        slab=name, role=role,
        inside=len(inside),
        line=pct(same_line(inside), len(inside)),
        within=pct(sum(abs(int(t['row']) - int(d['row'])) <= 1 for t, d in inside), len(inside)),
        tile=pct(sum(t['row'] == d['row'] and t['col'] == d['col'] for t, d in inside), len(inside)),
        err50=quantile(err, 0.5), err90=quantile(err, 0.9),
        out_n=len(front_back), out_line=pct(same_line(front_back), len(front_back)),
        beside_n=len(beside), beside_line=pct(same_line(beside), len(beside)),
        recall=pct(len(pairs), len(truth)), false=len(false), false_quiet=len(in_stretch))
    if scattered:
        pts = [(float(r['x']), float(r['y'])) for r in library]
        def at_nearest(t, d):
            x, y = float(t['x']), float(t['y'])
            nx, ny = min(pts, key=lambda p: (p[0] - x) ** 2 + (p[1] - y) ** 2)
            return abs(float(d['x']) - nx) <= 0.01 and abs(float(d['y']) - ny) <= 0.01
        v['nearest'] = pct(sum(at_nearest(t, d) for t, d in inside), len(inside))
    print(' '.join(f'{k}={x:.1f}' if isinstance(x, float) else f'{k}={x}' for k, x in v.items()))


if __name__ == '__main__':
    main()
