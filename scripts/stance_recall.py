#!/usr/bin/env python3
"""Independent check of footmark's stance recall (issue #28; footmark_ins::tune::stance_recall).

Reads the pyshoe-vicon .mat files itself (scipy), differentiates the motion capture's
positions itself (numpy) and counts, per trial, the truth stances and the stances the
stored flags (default zv_shoe_opt) miss or split, and the flagged runs that stand nowhere,
with the definition documented in ins/src/tune/recall.rs:

  holds: runs of bit-identical positions lasting >= 0.05 s are unknown (NaN), as dropouts;
  speed: 3D, central difference between the first and last samples within +-0.02 s
         (between the two neighbours when that is the sample itself), never across a
         NaN row; still: speed < 0.1 m/s; still runs joined across movements shorter
         than 0.15 s; stances of at least 0.08 s (first to last sample);
  missed: flagged samples x median period < 0.02 s; split: two or more flag runs inside;
  false: a flag run with no sample in a stance and none of unknown speed.

Usage: [STANCE_SPEED=0.1] scripts/stance_recall.py DIR [FIELD]  (needs numpy and scipy; prints one line per
trial: name stances missed split false, then the totals). The pyshoe-vicon trials have
no time gaps (a gap would cut the differences in footmark, not here).
"""
import glob
import os
import sys

import numpy as np
import scipy.io as sio

# STANCE_SPEED (m/s) replaces the speed threshold, for comparing definitions
THR = float(os.environ.get("STANCE_SPEED", "0.1"))
HW, MIN_STANCE, MIN_SWING, MIN_OVERLAP, HOLD = 0.02, 0.08, 0.15, 0.02, 0.05


def drop_holds(t, p):
    """Positions held bit for bit for HOLD seconds or more become NaN (a capture hold)."""
    p = p.copy()
    n, a = len(t), 0
    while a < n:
        b = a
        while b + 1 < n and np.all(np.isfinite(p[a])) and np.array_equal(p[b + 1], p[a]):
            b += 1
        if b > a and t[b] - t[a] >= HOLD:
            p[a : b + 1] = np.nan
        a = b + 1
    return p


def speed(t, p):
    n = len(t)
    valid = np.all(np.isfinite(p), axis=1)
    sp = np.full(n, np.nan)
    for k in range(n):
        if not valid[k]:
            continue
        lo = k
        while lo > 0 and valid[lo - 1] and t[k] - t[lo - 1] <= HW:
            lo -= 1
        hi = k
        while hi < n - 1 and valid[hi + 1] and t[hi + 1] - t[k] <= HW:
            hi += 1
        if lo == hi:
            a = k - 1 if k > 0 and valid[k - 1] else k
            b = k + 1 if k < n - 1 and valid[k + 1] else k
        else:
            a, b = lo, hi
        if t[b] > t[a]:
            sp[k] = np.linalg.norm(p[b] - p[a]) / (t[b] - t[a])
    return sp


def runs(x):
    """Maximal runs of True as inclusive (first, last) pairs."""
    x = np.concatenate([[False], np.asarray(x, bool), [False]]).astype(int)
    d = np.diff(x)
    return list(zip(np.flatnonzero(d == 1), np.flatnonzero(d == -1) - 1))


def recall(t, sp, zv):
    joined = []
    for a, b in runs(sp < THR):  # NaN < THR is False
        if joined and t[a] - t[joined[-1][1]] < MIN_SWING:
            joined[-1][1] = b
        else:
            joined.append([a, b])
    stances = [(a, b) for a, b in joined if t[b] - t[a] >= MIN_STANCE]
    dt = np.diff(t)
    period = np.sort(dt[dt > 0])[len(dt[dt > 0]) // 2]
    missed = split = 0
    in_stance = np.zeros(len(t), bool)
    for a, b in stances:
        in_stance[a : b + 1] = True
        inside = zv[a : b + 1]
        if inside.sum() == 0 or inside.sum() * period < MIN_OVERLAP * (1 - 1e-9):
            missed += 1
        elif len(runs(inside)) >= 2:
            split += 1
    false = sum(
        1
        for a, b in runs(zv)
        if not in_stance[a : b + 1].any() and not np.isnan(sp[a : b + 1]).any()
    )
    return len(stances), missed, split, false


def main():
    d = sys.argv[1]
    field = sys.argv[2] if len(sys.argv) > 2 else "zv_shoe_opt"
    total = np.zeros(4, int)
    for f in sorted(glob.glob(os.path.join(d, "*.mat"))):
        m = sio.loadmat(f)
        t, p = m["ts"].ravel().astype(float), m["gt"].astype(float)
        zv = m[field].ravel().astype(bool)
        c = recall(t, speed(t, drop_holds(t, p)), zv)
        total += c
        print(os.path.basename(f)[:-4], *c)
    print("total", *total)


if __name__ == "__main__":
    main()
