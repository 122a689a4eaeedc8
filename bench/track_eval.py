#!/usr/bin/python3
"""Scores a feet estimate against ground truth, independently of the tracker's own scoring.

    /usr/bin/python3 bench/track_eval.py TRUTH.csv ESTIMATE.csv [--json] [--label NAME]

Both files are feet CSVs (t,left_x,left_y,left_theta,left_contact,right_x,right_y,
right_theta,right_contact; `niw sim floor --truth` and `niw track -o` write them), one row
per frame, the same frames in the same order. Figures (docs/tracking-scenarios.md):

  scored frames   frames with the walker on the floor: a true foot in contact (the floor
                  carries load); frames with nobody on it are not scored
  rms_contact     RMS distance of estimated to true foot midpoint over the (frame, foot)
                  pairs whose true foot is in contact
  rms_all         the same over both feet of every scored frame
  label swaps     counted from the walker's second footfall on (a footfall: a foot's
                  contact starting during the recording; feet already down at the first
                  frame are not footfalls). Before it the heading, and with it which foot
                  is which, may be unknowable: there the positions and contact states
                  are scored with the nearer labelling (the assignment of estimated to
                  true feet with the smaller summed distance), and no swap is counted.
                  From it on, a frame is swapped when the crossed assignment is nearer
                  than the labelled one; swap_events counts the changes into that state
  contact         frames x feet whose estimated contact flag equals the true one, in %
  off_floor       scored frames with an estimated foot midpoint outside the floor
                  ([0, 1.8288] m both ways); truth_off_floor is the same count for the
                  true feet (a foot can touch the floor with its midpoint beyond the edge)
  bound_contact,  the RMS figures of the truth itself clamped to the floor: the least
  bound_all       any estimate that keeps off_floor at 0 can reach (a foot in the air
                  beyond the edge, or touching it with its midpoint beyond, is at least
                  its distance from the edge away)
"""
import argparse
import json
import sys

import numpy as np

FLOOR_M = 6 * 0.3048
COLUMNS = ["t", "left_x", "left_y", "left_theta", "left_contact",
           "right_x", "right_y", "right_theta", "right_contact"]


def read_feet(path):
    try:
        with open(path) as f:
            header = f.readline().strip().split(",")
        if header[:9] != COLUMNS:
            raise ValueError(f"{path}: not a feet CSV (header {','.join(header[:9])})")
        data = np.loadtxt(path, delimiter=",", skiprows=1, ndmin=2)
    except OSError as e:
        raise ValueError(f"{path}: {e.strerror}") from None
    if data.shape[0] == 0 or data.shape[1] < 9:
        raise ValueError(f"{path}: no frames")
    if not np.all(np.isfinite(data[:, :9])):
        raise ValueError(f"{path}: non-finite values")
    pos = np.stack([data[:, 1:3], data[:, 5:7]], axis=1)         # frame, foot, xy
    contact = np.stack([data[:, 4], data[:, 8]], axis=1) > 0.5  # frame, foot
    return data[:, 0], pos, contact


def second_footfall(contact):
    """Index of the frame of the second footfall (contact onsets after frame 0), or None."""
    onsets = []
    for foot in range(2):
        c = contact[:, foot]
        onsets += list(np.nonzero(c[1:] & ~c[:-1])[0] + 1)
    onsets.sort()
    return onsets[1] if len(onsets) >= 2 else None


def score(truth_path, est_path):
    t, tp, tc = read_feet(truth_path)
    te, ep, ec = read_feet(est_path)
    if len(t) != len(te):
        raise ValueError(f"{est_path}: {len(te)} frames, the truth has {len(t)}")
    if np.max(np.abs(t - te)) > 1e-6 + 1e-9 * np.max(np.abs(t)):
        raise ValueError(f"{est_path}: frame times differ from the truth's")
    n = len(t)
    straight = np.linalg.norm(ep - tp, axis=2)             # frame, foot
    crossed = np.linalg.norm(ep[:, ::-1] - tp, axis=2)
    k2 = second_footfall(tc)
    labelled = np.zeros(n, bool)
    if k2 is not None:
        labelled[k2:] = True
    swapped_now = crossed.sum(1) < straight.sum(1)
    # before the second footfall: the nearer labelling
    use_crossed = ~labelled & swapped_now
    err = np.where(use_crossed[:, None], crossed, straight)
    est_contact = np.where(use_crossed[:, None], ec[:, ::-1], ec)
    scored = tc.any(1)
    sw = swapped_now & labelled & scored
    events = int(np.sum(sw[1:] & ~sw[:-1]) + (sw[0] if n else 0))
    in_contact = tc & scored[:, None]

    def rms(mask):
        return float(np.sqrt(np.mean(err[mask] ** 2))) if mask.any() else float("nan")

    def outside(p):
        return (p < 0.0) | (p > FLOOR_M)

    bound = np.linalg.norm(np.clip(tp, 0.0, FLOOR_M) - tp, axis=2)

    def rms_bound(mask):
        return float(np.sqrt(np.mean(bound[mask] ** 2))) if mask.any() else float("nan")

    off = outside(ep).any(2).any(1) & scored
    truth_off = outside(tp).any(2).any(1) & scored
    return {
        "frames": n,
        "scored": int(scored.sum()),
        "rms_contact": rms(in_contact),
        "rms_all": rms(np.repeat(scored[:, None], 2, 1)),
        "labels_from_s": float(t[k2]) if k2 is not None else None,
        "label_frames": int((labelled & scored).sum()),
        "swapped_frames": int(sw.sum()),
        "swap_events": events,
        "contact_pct": float(100.0 * np.mean((est_contact == tc)[scored])) if scored.any() else float("nan"),
        "off_floor": int(off.sum()),
        "truth_off_floor": int(truth_off.sum()),
        "bound_contact": rms_bound(in_contact),
        "bound_all": rms_bound(np.repeat(scored[:, None], 2, 1)),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("truth")
    ap.add_argument("estimate")
    ap.add_argument("--json", action="store_true", help="one JSON object on stdout")
    ap.add_argument("--label", default="", help="a name carried into the JSON output")
    a = ap.parse_args()
    try:
        r = score(a.truth, a.estimate)
    except ValueError as e:
        print(f"track_eval: {e}", file=sys.stderr)
        return 2
    if a.json:
        if a.label:
            r = {"label": a.label, **r}
        print(json.dumps(r))
        return 0
    lf = "never (no second footfall)" if r["labels_from_s"] is None else f"{r['labels_from_s']:.2f} s"
    print(f"scored frames        {r['scored']} of {r['frames']} (a true foot in contact)")
    print(f"RMS in contact       {r['rms_contact']:.4f} m")
    print(f"RMS all frames       {r['rms_all']:.4f} m")
    print(f"labels scored from   {lf} ({r['label_frames']} frames)")
    print(f"labels swapped       {r['swapped_frames']} frames, {r['swap_events']} times")
    print(f"contact state right  {r['contact_pct']:.1f}%")
    print(f"estimate off floor   {r['off_floor']} frames (truth off floor: {r['truth_off_floor']})")
    print(f"bound (truth clamped to the floor): {r['bound_contact']:.4f} m in contact, {r['bound_all']:.4f} m all frames")
    return 0


if __name__ == "__main__":
    sys.exit(main())
