#!/usr/bin/python3
"""Fits the plate walker's curves (dsp/src/sim/plate_walker.cpp) to the real force-plate walk.

    /usr/bin/python3 bench/fit_plate_walker.py [DIR]

DIR holds Eb015pi_forceplates.csv (default /work/shared/data/real/force-plate-walk; the
BTKData sample, licence in dsp/src/sim/COPYRIGHT-BTKData.txt). The right foot stands on
plate 2, then on plate 1, along +y. Prints the constants as C++ arrays:
  kAccept[11]   the weight-acceptance curve: the foot's share of the single-support load
                at u = 0, 0.1, ..., 1 of the double support that follows heel strike
                (mean of both stances, made monotone)
  kCopAlong[11] the centre of pressure's progress along the foot over stance (0 at heel
                strike, 1 at toe-off; mean of both, monotone), and kCopTravel its travel in
                metres
  kCopMedial[11] its progress across the foot (0 .. 1 of kCopShift, towards the medial side)
  the cadence, the stance fraction and the bounce (half the peak-to-valley swing of the
  load in single support, in body weights)
"""
import sys

import numpy as np

DIR = sys.argv[1] if len(sys.argv) > 1 else "/work/shared/data/real/force-plate-walk"
d = np.genfromtxt(f"{DIR}/Eb015pi_forceplates.csv", delimiter=",", names=True)
t = d["t_s"]
U = np.linspace(0, 1, 11)
stances = []
for k in (2, 1):
    fz = -d[f"fp{k}_Fz"]
    fz = fz - np.median(fz[:100])  # the plates are not zeroed
    on = np.nonzero(fz > 30)[0]
    s0, s1 = t[on[0]], t[on[-1]]
    stances.append((k, s0, s1, (t[on] - s0) / (s1 - s0), fz[on], d[f"fp{k}_COPx_lab_mm"][on], d[f"fp{k}_COPy_lab_mm"][on]))

stride = stances[1][1] - stances[0][1]  # right heel strike to right heel strike
stance = np.mean([s1 - s0 for _, s0, s1, *_ in stances])
fraction = stance / stride
cadence = 2 * 60 / stride
double = (stance - stride / 2) / stance  # each double support, fraction of stance
mid = [np.mean(f[(s > 0.42) & (s < 0.58)]) for _, _, _, s, f, _, _ in stances]
weight = float(np.mean(mid))
accept, along, medial, travel, shift, bounce = [], [], [], [], [], []
for (_, _, _, s, f, x, y), w in zip(stances, mid):
    accept.append(np.clip(np.interp(U * double, s, f) / w, 0, 1))
    g = f > 150  # the centre of pressure is noise under light load
    ya, xa = np.interp(U, s[g], y[g]), np.interp(U, s[g], x[g])
    travel.append(ya[-1] - ya[0])
    along.append((ya - ya[0]) / (ya[-1] - ya[0]))
    shift.append(xa[0] - xa[-1])  # right foot, walking +y: lateral is +x
    medial.append((xa[0] - xa) / (xa[0] - xa[-1]))
    single = f[(s > double) & (s < 1 - double)]
    bounce.append((single.max() - single.min()) / 2 / w)


def monotone(v):
    v = np.maximum.accumulate(np.clip(np.mean(v, axis=0), 0, 1))
    v[0], v[-1] = 0.0, 1.0
    return v


def arr(name, v):
    print(f"constexpr double {name}[11] = {{" + ", ".join(f"{x:.3f}" for x in v) + "};")


print(f"// stride {stride:.3f} s, stance {stance:.3f} s, body weight ~{weight:.0f} N")
print(f"// cadence {cadence:.1f} steps/min, stance fraction {fraction:.3f}, double support {double:.3f} of stance")
print(f"// bounce {np.mean(bounce):.3f} body weights; centre of pressure travel {np.mean(travel) / 1000:.3f} m, "
      f"medial shift {np.mean(shift) / 1000:.3f} m")
arr("kAccept", monotone(accept))
arr("kCopAlong", monotone(along))
arr("kCopMedial", monotone(medial))
