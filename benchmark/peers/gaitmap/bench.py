"""gaitmap's ShoeZuptDetector and RtsKalman on one real pyshoe-vicon trial, timed.

Usage: bench.py TRIAL.mat [RUNS]
Prints one JSON object: per method the median wall time of RUNS runs (after one warm-up
run that also compiles gaitmap's numba code) and the throughput in samples/s.

Methods (all on the same 6,490-sample, 200 Hz trial as footmark's criterion bench):
- shoe_sliding: ShoeZuptDetector, window 5 samples, overlap 4 (a statistic per sample,
  as footmark's sliding SHOE), paper noise values (sigma_a 0.01 m/s^2, sigma_w 0.00174
  rad/s, in gaitmap's deg/s), threshold 1e7 scaled to gaitmap's units;
- shoe_core: gaitmap.utils.static_moment_detection.find_static_samples_shoe, the numpy
  function ShoeZuptDetector.detect calls, on ready arrays (no data validation or cloning);
- rts_kalman_stored_zupts: RtsKalman (ESKF forward pass + RTS smoother + correction pass)
  fed the trial's stored zv_shoe_opt flags through a detector that only returns them, so
  the time is the filter's alone (as footmark's ekf benches, which run a forward EKF only);
- rts_kalman_with_shoe: RtsKalman with the ShoeZuptDetector above as its detector
  (detection included).
"""

import json
import statistics
import sys
import time

import numpy as np
import pandas as pd
import scipy.io as sio

import gaitmap
from gaitmap.trajectory_reconstruction import RtsKalman
from gaitmap.utils.static_moment_detection import find_static_samples_shoe
from gaitmap.zupt_detection import ShoeZuptDetector
from gaitmap.base import BaseZuptDetector


class StoredZupts(BaseZuptDetector):
    """A ZUPT 'detector' that returns given per-sample flags (for timing the filter only)."""

    def __init__(self, flags=None):
        self.flags = flags

    def detect(self, data, *, sampling_rate_hz, **_):
        self.data = data
        self.sampling_rate_hz = sampling_rate_hz
        flags = np.asarray(self.flags, dtype=bool)
        self.per_sample_zupts_ = flags
        # start/end (exclusive) of each run of True
        d = np.diff(np.concatenate([[0], flags.astype(np.int8), [0]]))
        self.zupts_ = pd.DataFrame(
            {"start": np.flatnonzero(d == 1), "end": np.flatnonzero(d == -1)}
        )
        return self


def timed(fn, runs):
    fn()  # warm-up: numba compilation, caches
    times = []
    for _ in range(runs):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return times


def main():
    path = sys.argv[1]
    runs = int(sys.argv[2]) if len(sys.argv) > 2 else 15
    m = sio.loadmat(path)
    imu = np.asarray(m["imu"], dtype=float)
    zv = np.asarray(m["zv_shoe_opt"]).ravel().astype(bool)
    n = imu.shape[0]
    rate = 200.0
    data = pd.DataFrame(
        np.column_stack([imu[:, :3], np.rad2deg(imu[:, 3:])]),
        columns=["acc_x", "acc_y", "acc_z", "gyr_x", "gyr_y", "gyr_z"],
    )
    sigma_a, sigma_w_deg = 0.01, np.rad2deg(0.00174)
    shoe = ShoeZuptDetector(
        acc_noise_variance=sigma_a**2,
        gyr_noise_variance=sigma_w_deg**2,
        window_length_s=5 / rate,
        window_overlap=None,
        window_overlap_samples=4,
        # gaitmap's statistic is the paper's divided by W; 1e7 / W, and the deg/s gyro
        # term makes it a different scale anyway: the flags' fraction is reported.
        inactive_signal_threshold=1e7 / 5,
    )
    out = {"gaitmap_version": gaitmap.__version__, "trial": path, "samples": n, "runs": runs}

    det = {}

    def run_shoe():
        det["r"] = shoe.clone().detect(data, sampling_rate_hz=rate)

    t = timed(run_shoe, runs)
    out["shoe_sliding"] = summary(t, n)
    out["shoe_sliding"]["zupt_fraction"] = float(np.mean(det["r"].per_sample_zupts_))

    acc = np.ascontiguousarray(data[["acc_x", "acc_y", "acc_z"]].to_numpy())
    gyr = np.ascontiguousarray(data[["gyr_x", "gyr_y", "gyr_z"]].to_numpy())

    def run_core():
        det["core"] = find_static_samples_shoe(
            acc,
            gyr,
            shoe.acc_noise_variance,
            shoe.gyr_noise_variance,
            5,
            shoe.inactive_signal_threshold,
            4,
        )

    t = timed(run_core, runs)
    out["shoe_core"] = summary(t, n)
    out["shoe_core"]["same_flags_as_detector"] = bool(
        np.array_equal(det["core"][0], det["r"].per_sample_zupts_)
    )

    for name, detector in [
        ("rts_kalman_stored_zupts", StoredZupts(flags=zv)),
        ("rts_kalman_with_shoe", shoe),
    ]:
        kf = RtsKalman(zupt_detector=detector)
        res = {}

        def run_kf():
            res["r"] = kf.clone().estimate(data, sampling_rate_hz=rate)

        t = timed(run_kf, runs)
        out[name] = summary(t, n)
        p = res["r"].position_.to_numpy()
        out[name]["path_end_m"] = [float(x) for x in p[-1]]
    print(json.dumps(out, indent=2))


def summary(times, n):
    med = statistics.median(times)
    return {
        "median_s": med,
        "min_s": min(times),
        "max_s": max(times),
        "samples_per_s": n / med,
    }


if __name__ == "__main__":
    main()
