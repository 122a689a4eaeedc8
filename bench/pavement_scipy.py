#!/usr/bin/python3
"""The same work as bench/pavement.cpp's BM_LocaliseStep in NumPy/SciPy, for the ratio
bench/pavement_vs_scipy.sh prints: one step's 8-channel window (4096 samples) against a
footprint library of 35 corners (`niw sim pavement --library`), band-limited (40-400 Hz,
raised-cosine edges) normalised cross-correlation, peak of |NCC| within +-5 ms, the mean
over takes, the tiles' median-of-corner-means.

Three ways: `numpy-fft` does what the C++ does (rfft of the window, the band's cross-
spectra against precomputed footprint spectra, one batched irfft at the reduced length),
`scipy-fft` the same with scipy.fft, and `scipy-correlate` calls
scipy.signal.correlate(method='fft') on the band-passed signals for each of the 280
channel-footprint pairs, the way one writes it first. Prints one line per way:
NAME MS_PER_STEP (...).

usage: pavement_scipy.py LIBRARY_DIR [--repeat N]
"""
import csv
import os
import sys
import time
import warnings

import numpy as np
import scipy.fft
import scipy.io.wavfile
import scipy.signal

warnings.filterwarnings("ignore", category=scipy.io.wavfile.WavFileWarning)

WINDOW, PRE, LO, HI, TAPER, MAX_LAG_S, OVERSAMPLE = 4096, 256, 40.0, 400.0, 0.1, 0.005, 2


def good_size(n):
    while True:
        r = n
        for p in (2, 3, 5):
            while r % p == 0:
                r //= p
        if r == 1:
            return n
        n += 1


def onset(x):
    """First sample whose summed energy exceeds 20 x the first 0.1 s's (a plain trigger)."""
    e = (x.astype(np.float64) ** 2).sum(axis=1)
    floor = e[: max(1, len(e) // 10)].mean() + 1e-30
    hits = np.nonzero(e > 20 * floor)[0]
    return int(hits[0]) if len(hits) else 0


def cut(x, at):
    w = np.zeros((x.shape[1], WINDOW))
    a = at - PRE
    seg = x[max(a, 0): a + WINDOW].T
    w[:, max(0, -a): max(0, -a) + seg.shape[1]] = seg
    return w


def main():
    lib = sys.argv[1]
    repeat = int(sys.argv[sys.argv.index("--repeat") + 1]) if "--repeat" in sys.argv else 200
    rows = list(csv.DictReader(open(os.path.join(lib, "footprints.csv"))))
    prints, rate = [], None
    for r in rows:
        rate, x = scipy.io.wavfile.read(os.path.join(lib, r["file"]))
        prints.append((int(r["row"]), int(r["col"]), cut(x, onset(x))))
    R = max(p[0] for p in prints) + 1
    C = max(p[1] for p in prints) + 1
    ch = prints[0][2].shape[0]
    # A step: the middle corner's tap, shifted and noisier (any window will do for timing).
    rng = np.random.default_rng(1)
    step = np.roll(prints[len(prints) // 2][2], 7, axis=1) + 1e-5 * rng.standard_normal((ch, WINDOW))

    lag = int(round(MAX_LAG_S * rate))
    P = good_size(WINDOW + lag)
    f = np.arange(P // 2 + 1) * rate / P
    w = ((f >= LO) & (f <= HI)).astype(float)
    t = TAPER * (HI - LO)
    up, down = (f >= LO) & (f < LO + t), (f > HI - t) & (f <= HI)
    w[up] = 0.5 * (1 - np.cos(np.pi * (f[up] - LO) / t))
    w[down] = 0.5 * (1 - np.cos(np.pi * (HI - f[down]) / t))
    k0, k1 = int(np.floor(LO * P / rate)), min(P // 2, int(np.ceil(HI * P / rate)))
    M = min(P, good_size(2 * OVERSAMPLE * (k1 + 1)))
    L = lag * M // P
    W = w[k0: k1 + 1]
    F = np.conj(np.stack([np.fft.rfft(p[2], P, axis=1)[:, k0: k1 + 1] for p in prints])) * W  # prints x ch x nb
    twice = np.where((np.arange(k0, k1 + 1) == 0) | (np.arange(k0, k1 + 1) == P // 2), 1.0, 2.0)
    EF = (twice * np.abs(F) ** 2).sum(axis=2) / P
    corner = np.array([p[0] * C + p[1] for p in prints])
    takes = np.bincount(corner, minlength=R * C)
    tiles = [(r * C + c, r * C + c + 1, (r + 1) * C + c, (r + 1) * C + c + 1) for r in range(R - 1) for c in range(C - 1)]
    tiles = np.array(tiles)

    def scores_from_peaks(peaks):  # peaks: prints x ch
        S = np.zeros((R * C, ch))
        np.add.at(S, corner, peaks)
        S /= takes[:, None]
        return np.median(S[tiles].mean(axis=1), axis=1)  # median over sensors of corner means

    def batched(fft):
        def run(x):
            X = fft.rfft(x, P, axis=1)[:, k0: k1 + 1] * W
            EX = (twice * np.abs(X) ** 2).sum(axis=1) / P
            Y = np.zeros((len(prints), ch, M // 2 + 1), complex)
            Y[:, :, k0: k1 + 1] = X[None] * F
            r = fft.irfft(Y, M, axis=2)
            r = np.concatenate([r[:, :, -L:], r[:, :, : L + 1]], axis=2)
            peaks = np.abs(r).max(axis=2) * (M / P) / np.sqrt(EX[None] * EF)
            return scores_from_peaks(peaks)
        return run

    # scipy.signal.correlate on the band-passed signals (the band by the same weights).
    band = lambda y: np.fft.irfft(np.fft.rfft(y, P, axis=-1) * w, P, axis=-1)[..., :WINDOW]
    FB = np.stack([band(p[2]) for p in prints])

    def scipy_correlate(x):
        XB = band(x)
        peaks = np.zeros((len(prints), ch))
        for i in range(len(prints)):
            for c in range(ch):
                r = scipy.signal.correlate(XB[c], FB[i, c], mode="full", method="fft")
                mid = WINDOW - 1
                seg = r[mid - lag: mid + lag + 1]
                peaks[i, c] = np.abs(seg).max() / np.sqrt((XB[c] ** 2).sum() * (FB[i, c] ** 2).sum())
        return scores_from_peaks(peaks)

    ways = (("numpy-fft", batched(np.fft), repeat), ("scipy-fft", batched(scipy.fft), repeat),
            ("scipy-correlate", scipy_correlate, max(3, repeat // 20)))
    for name, fn, n in ways:
        fn(step)
        t0 = time.perf_counter()
        for _ in range(n):
            s = fn(step)
        dt = (time.perf_counter() - t0) / n
        print(f"{name} {dt * 1e3:.3f} (best tile {int(np.argmax(s))}, {len(prints)} footprints, {ch} channels, window {WINDOW})")


if __name__ == "__main__":
    main()
