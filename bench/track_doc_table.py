#!/usr/bin/python3
"""The scenario table of docs/tracking.md from bench/track_scenarios.sh --json runs:

    /usr/bin/python3 bench/track_doc_table.py CAUSAL.jsonl SMOOTHED.jsonl [SEED_FILTER.jsonl]

One row per scenario x walker model x rate, worst first (by the causal RMS over all
frames of the worst variation seed): causal RMS with contact / over all scored frames
(worst seed; in brackets the mean over the seeds), the smoothed estimate's (worst seed),
frames with swapped labels from the second footfall (summed over the seeds), the contact
state (worst seed), frames with an estimate off the floor while it carries load (summed),
the seed's filter where given, how many seeds meet every causal target, and the bound the
floor rule sets (the truth clamped to the floor, worst seed: no estimate that stays on the
loaded floor can do better).
"""
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from track_scenarios_table import load  # noqa: E402  (runs by scenario, walker, rate)


def ok(r):
    return (r["rms_contact"] <= 0.05 and r["rms_all"] <= 0.15 and r["swapped_frames"] == 0
            and r["contact_pct"] >= 95 and r["off_floor"] == 0)


def main():
    causal, smooth = load(sys.argv[1]), load(sys.argv[2])
    seed = load(sys.argv[3]) if len(sys.argv) > 3 else {}
    rows = []
    for key, rs in causal.items():
        worst = max(rs, key=lambda r: r["rms_all"])
        sm = smooth.get(key, [])
        smw = max(sm, key=lambda r: r["rms_all"]) if sm else None
        sd = seed.get(key, [])
        rows.append((worst["rms_all"], key, rs, worst, smw, sd))
    rows.sort(key=lambda x: -x[0])
    print("| scenario | walker | Hz | causal RMS contact / all (m), worst seed [mean] | smoothed contact / all (m), worst seed "
          "| swapped frames from 2nd footfall | contact state, worst (%) | estimate off the loaded floor | seed filter contact / all (m) "
          "| seeds meeting the causal targets | bound: truth clamped to the floor, contact / all (m) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for _, (s, w, rate), rs, worst, smw, sd in rows:
        mc = sum(r["rms_contact"] for r in rs) / len(rs)
        ma = sum(r["rms_all"] for r in rs) / len(rs)
        swaps = sum(r["swapped_frames"] for r in rs)
        cont = min(r["contact_pct"] for r in rs)
        off = sum(r["off_floor"] for r in rs)
        smt = f'{smw["rms_contact"]:.3f} / {smw["rms_all"]:.3f}' if smw else "n/a"
        bc = max(r.get("bound_contact", float("nan")) for r in rs)
        ba = max(r.get("bound_all", float("nan")) for r in rs)
        sdt = " ".join(f'{r["rms_contact"]:.2f} / {r["rms_all"]:.2f}' for r in sd) if sd else "n/a"
        print(f"| {s} | {w} | {rate} | {worst['rms_contact']:.3f} / {worst['rms_all']:.3f} [{mc:.3f} / {ma:.3f}] | {smt} | "
              f"{swaps} | {cont:.1f} | {off} | {sdt} | {sum(map(ok, rs))} of {len(rs)} | {bc:.3f} / {ba:.3f} |")
    allr = [r for rs in causal.values() for r in rs]
    sml = [r for rs in smooth.values() for r in rs]
    print()
    print(f"Causal: {sum(map(ok, allr))} of {len(allr)} runs meet every causal target; "
          f"smoothed: {sum(1 for r in sml if r['rms_contact'] <= 0.03 and r['rms_all'] <= 0.08)} of {len(sml)} runs "
          f"within 3 cm with contact and 8 cm over all frames.")


if __name__ == "__main__":
    main()
