"""gaitmap's RtsKalman on every pyshoe-vicon trial with the stored zero-velocity flags,
scored exactly as footmark's vicon-eval scores (pyshoe's alignment and ARMSE), and timed.

Usage: accuracy.py DIR [SPLIT_A_B]
Prints one JSON object: per trial the 2D/3D ARMSE [m] and the filter's wall time [s];
means over all trials and over the halves A (sorted names, odd 1-based positions) and B
(even positions), the same split as footmark's smoother_split example; the throughput
(samples / summed filter time, after one warm-up trial that compiles gaitmap's numba code).

The flags: a BaseZuptDetector subclass (StoredZupts in bench.py) that returns each trial's
`zv_shoe_opt`. gaitmap's RtsKalman with its default noise parameters (gaitmap 2.6.0:
level_walking on, i.e. a zero-height-change pseudo-measurement between stances) and, as a
second row, with level_walking off (closest to footmark's smoother: ZUPTs only). Initial
orientation: gaitmap's default is the identity; here, as any user must, roll and pitch
from the mean specific force of the first 20 samples (gaitmap's get_gravity_rotation).

Frames: gaitmap expects the gaitmap sensor frame (gravity reads +9.81 on z at rest); the
trials read -9.8 on z (pyshoe's z-down mounting), so x and z are negated (a proper rotation
of 180 deg about y) and the gyroscope is converted to deg/s. gaitmap's world frame is z-up;
as footmark's z-up estimate, it is mapped into pyshoe's output frame by (x, -y, z) before
pyshoe's alignment (which then rotates about z and leaves z alone).
"""

import json
import os
import statistics
import sys
import time

import numpy as np
import pandas as pd
import scipy.io as sio

import gaitmap
from gaitmap.trajectory_reconstruction import RtsKalman
from gaitmap.utils.rotations import get_gravity_rotation

sys.path.insert(0, os.path.dirname(__file__))
from bench import StoredZupts  # noqa: E402


def pyshoe_align(est, gt):
    """pyshoe's align_plots, as footmark's eval::pyshoe_align (NaN truth rows skipped)."""
    fin = np.all(np.isfinite(gt), axis=1)
    i0 = int(np.argmax(fin))
    est = est - est[i0]
    gt = gt - gt[i0]
    d = np.linalg.norm(est[:, :2], axis=1)
    idx = [j for j in range(i0 + 1, len(est)) if d[j] >= 0.8]
    k = min(idx[0] - 1 if idx else 300, len(est) - 1)
    if not fin[k]:
        later = [j for j in range(k, len(est)) if fin[j]]
        k = later[0] if later else max(j for j in range(k) if fin[j])
    v1, v2 = est[k, :2], gt[k, :2]
    cross = v1[0] * v2[1] - v1[1] * v2[0]
    n = np.linalg.norm(v1) * np.linalg.norm(v2)
    cos = np.clip(np.dot(v1, v2) / n, -1, 1) if n > 0 else np.nan
    ang = 0.0 if cross == 0 or not np.isfinite(cos) else np.sign(cross) * np.arccos(cos)
    c, s = np.cos(ang), np.sin(ang)
    out = est.copy()
    out[:, 0] = c * est[:, 0] - s * est[:, 1]
    out[:, 1] = s * est[:, 0] + c * est[:, 1]
    return out, gt


def armse(est, gt, d):
    fin = np.all(np.isfinite(gt), axis=1)
    e = est[fin, :d] - gt[fin, :d]
    return float(np.mean(np.sqrt(np.mean(e**2, axis=1))))


def load(path):
    m = sio.loadmat(path)
    imu = np.asarray(m["imu"], dtype=float)
    acc = imu[:, :3] * np.array([-1.0, 1.0, -1.0])
    gyr = np.rad2deg(imu[:, 3:]) * np.array([-1.0, 1.0, -1.0])
    data = pd.DataFrame(
        np.column_stack([acc, gyr]),
        columns=["acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"],
    )
    zv = np.asarray(m["zv_shoe_opt"]).ravel().astype(bool)
    return data, zv, np.asarray(m["gt"], dtype=float)


def run(files, level_walking):
    rows = []
    for i, f in enumerate(files):
        data, zv, gt = load(f)
        # initial roll/pitch from the mean of the first 20 samples (as pyshoe), yaw 0
        init = get_gravity_rotation(data[["acc_x", "acc_y", "acc_z"]].to_numpy()[:20].mean(0))
        kf = RtsKalman(
            zupt_detector=StoredZupts(flags=zv),
            level_walking=level_walking,
            initial_orientation=init,
        )
        if i == 0:
            kf.clone().estimate(data, sampling_rate_hz=200.0)  # warm-up (numba)
        t0 = time.perf_counter()
        r = kf.clone().estimate(data, sampling_rate_hz=200.0)
        dt = time.perf_counter() - t0
        # gaitmap returns one more position than samples (the initial state)
        p = r.position_.to_numpy()[-len(data):]
        est = np.column_stack([p[:, 0], -p[:, 1], p[:, 2]])
        a, g = pyshoe_align(est, gt)
        rows.append(
            {
                "name": os.path.splitext(os.path.basename(f))[0],
                "armse_2d": armse(a, g, 2),
                "armse_3d": armse(a, g, 3),
                "samples": len(data),
                "filter_s": dt,
            }
        )
    return rows


def summary(rows):
    mean = lambda key, rs: statistics.fmean(r[key] for r in rs)
    a, b = rows[0::2], rows[1::2]
    n = sum(r["samples"] for r in rows)
    t = sum(r["filter_s"] for r in rows)
    return {
        "mean_armse_2d": mean("armse_2d", rows),
        "mean_armse_3d": mean("armse_3d", rows),
        "a_armse_2d": mean("armse_2d", a),
        "a_armse_3d": mean("armse_3d", a),
        "b_armse_2d": mean("armse_2d", b),
        "b_armse_3d": mean("armse_3d", b),
        "samples": n,
        "filter_s": t,
        "samples_per_s": n / t,
    }


def main():
    d = sys.argv[1]
    files = sorted(os.path.join(d, f) for f in os.listdir(d) if f.endswith(".mat"))
    out = {"gaitmap_version": gaitmap.__version__, "dir": d, "trials": len(files)}
    for name, lw in [("rts_kalman_default", True), ("rts_kalman_no_level_walking", False)]:
        rows = run(files, lw)
        out[name] = summary(rows)
        out[name]["per_trial"] = rows
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
