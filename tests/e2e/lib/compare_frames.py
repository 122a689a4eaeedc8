#!/usr/bin/python3
"""Checks what Pd's [niw/fsr] decoded against the simulator's ground truth and against
`niw fsr decode` on the same bytes. Standard library only.

usage: compare_frames.py TRUTH.csv PD_CODES.txt PD_FORCES.txt CLI_CODES.csv CLI_FORCES.csv CURVE.csv CAL.csv
CURVE.csv is `niw fsr decode --calibration` of every code 0..1023 on every channel, so the
force step of one ADC code (the ADC's resolution in newtons) is known at each code.
Below its actuation force an FSR is open: every force from 0 to the lowest force of the
press (CAL.csv) gives the same code, so there the resolution is that whole interval."""
import csv
import sys

truth_path, pd_codes, pd_forces, cli_codes, cli_forces, curve_path, cal_path = sys.argv[1:8]


def rows(path, skip_header):
    with open(path) as f:
        lines = [l.strip().rstrip(";") for l in f if l.strip()]
    if skip_header:
        lines = lines[1:]
    sep = "," if skip_header else None
    return [[float(x) for x in (l.split(sep))] for l in lines]


truth = rows(truth_path, True)  # t,f0..f3,c0..c3
codes = rows(pd_codes, False)
forces = rows(pd_forces, False)
cli_c = [r[1:] for r in rows(cli_codes, True)]
cli_f = [r[1:] for r in rows(cli_forces, True)]
curve = [r[1:] for r in rows(curve_path, True)]  # row k: code k on all channels
press = rows(cal_path, True)  # channel,force,adc
actuation = [min((r[1], r[2]) for r in press if int(r[0]) == ch) for ch in range(4)]  # (N, code)
fails = []
if len(curve) != 1024:
    fails.append(f"curve has {len(curve)} rows, not 1024")
if not truth:
    fails.append("no ground truth frames")
if len(codes) != len(truth) or len(forces) != len(truth):
    fails.append(f"pd decoded {len(codes)} code frames and {len(forces)} force frames; "
                 f"the firmware sent {len(truth)}")

worst = [0.0] * 4
bad_codes = bad_forces = 0
for k in range(min(len(codes), len(forces), len(truth))):
    tc = [int(v) for v in truth[k][5:9]]
    if [int(v) for v in codes[k]] != tc:
        bad_codes += 1
        if bad_codes <= 3:
            fails.append(f"frame {k}: pd codes {codes[k]} != firmware's {tc}")
    for ch in range(4):
        c = tc[ch]
        lo = curve[max(c - 1, 0)][ch]
        hi = curve[min(c + 1, 1023)][ch]
        here = curve[c][ch]
        resolution = max(here - lo, hi - here)
        if c < actuation[ch][1]:
            resolution = max(resolution, actuation[ch][0])
        err = abs(forces[k][ch] - truth[k][1 + ch])
        if c < 1023 and err > resolution + 1e-6:
            bad_forces += 1
            if bad_forces <= 3:
                fails.append(f"frame {k} ch{ch}: pd {forces[k][ch]:.4f} N, injected "
                             f"{truth[k][1 + ch]:.4f} N, code {c}, resolution {resolution:.4f} N")
        if c < 1023:
            worst[ch] = max(worst[ch], err / resolution if resolution > 0 else 0.0)

if [[int(v) for v in r] for r in codes] != [[int(v) for v in r] for r in cli_c]:
    fails.append(f"niw fsr decode gave {len(cli_c)} code frames that differ from pd's {len(codes)}")
if len(cli_f) != len(forces) or any(
        abs(a - b) > 1e-4 * max(1.0, abs(b)) for ra, rb in zip(forces, cli_f) for a, b in zip(ra, rb)):
    fails.append("niw fsr decode gave forces that differ from pd's")

peaks = [max(r[ch] for r in forces) if forces else 0 for ch in range(4)]
print(f"frames: {len(truth)} sent, {len(codes)} decoded by pd, {len(cli_c)} by niw fsr decode")
print("peak forces (N): " + " ".join(f"{p:.1f}" for p in peaks))
print("worst error / one-code resolution per channel: " + " ".join(f"{w:.2f}" for w in worst))
if fails:
    print("\n".join("FAIL: " + f for f in fails))
    sys.exit(1)
print("ok")
