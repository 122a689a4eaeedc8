#!/usr/bin/python3
"""Side-by-side table of scenario-suite runs (bench/track_scenarios.sh --json FILE).

    /usr/bin/python3 bench/track_scenarios_table.py NAME=RUNS.jsonl [NAME=RUNS.jsonl ...]

One row per scenario x walker model x rate; per tracker (each NAME) the mean over the
variation seeds of RMS with contact / over all scored frames (metres), the worst run's RMS
over all frames, the runs with a label swap from the second footfall on, the mean
contact-state accuracy and the runs with an estimate off the loaded floor. Rows sorted by
the first tracker's worst run, worst first.
"""
import json
import sys
from collections import defaultdict


def load(path):
    runs = defaultdict(list)
    for line in open(path):
        r = json.loads(line)
        s, w, rate, _ = r["label"].split(".")
        runs[(s, w, int(rate))].append(r)
    return runs


def main():
    if len(sys.argv) < 2 or any("=" not in a for a in sys.argv[1:]):
        print(__doc__.strip().split("\n\n")[1], file=sys.stderr)
        return 2
    names, sets = [], []
    for a in sys.argv[1:]:
        n, p = a.split("=", 1)
        names.append(n)
        sets.append(load(p))
    keys = sorted(sets[0], key=lambda k: -max(r["rms_all"] for r in sets[0][k]))
    head = "| scenario | walker | Hz |"
    rule = "|---|---|---|"
    for n in names:
        head += f" {n}: contact / all (m) | worst all (m) | runs swapped | contact right | runs off floor |"
        rule += "---|---|---|---|---|"
    print(head)
    print(rule)
    for k in keys:
        row = f"| {k[0]} | {k[1]} | {k[2]} |"
        for runs in sets:
            rs = runs.get(k, [])
            if not rs:
                row += " - | - | - | - | - |"
                continue
            mean = lambda f: sum(r[f] for r in rs) / len(rs)
            swapped = sum(r["swapped_frames"] > 0 for r in rs)
            scored = sum(r["labels_from_s"] is not None for r in rs)
            off = sum(r["off_floor"] > 0 for r in rs)
            worst = max(r["rms_all"] for r in rs)
            sw = f"{swapped} of {scored}" if scored else "n/a"
            row += (f" {mean('rms_contact'):.3f} / {mean('rms_all'):.3f} | {worst:.3f} | {sw} | "
                    f"{mean('contact_pct'):.1f}% | {off} of {len(rs)} |")
        print(row)
    return 0


if __name__ == "__main__":
    sys.exit(main())
