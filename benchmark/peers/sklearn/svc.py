"""scikit-learn SVC (RBF, one-vs-one) on windows exported by `footmark train --export`.

Prints one JSON object: scikit-learn's fit time, support vectors, per-window prediction
time (batch and one at a time), test accuracy, and the agreement with footmark's own
test predictions and numbers (from footmark's --json output, the second argument).

Usage: svc.py WINDOWS.mat [FOOTMARK.json] [--train-stride M]
  --train-stride M: train on every M-th training window (rows 0, M, 2M, ...), the
  subsets benchmark/peers/rust-svm uses for implementations too slow for all windows;
  footmark's numbers and the agreement are then left out (they are for all windows).
"""
import json
import sys
import time

import numpy as np
import scipy.io
import sklearn
from sklearn.svm import SVC


def main():
    args = sys.argv[1:]
    stride = 1
    if "--train-stride" in args:
        k = args.index("--train-stride")
        stride = int(args[k + 1])
        if stride < 1:
            sys.exit("--train-stride must be >= 1")
        del args[k : k + 2]
    m = scipy.io.loadmat(args[0])
    fm = json.load(open(args[1])) if len(args) > 1 and stride == 1 else {}
    xtr, ytr = m["train_x"][::stride], m["train_y"].ravel()[::stride]
    xte, yte = m["test_x"], m["test_y"].ravel()
    fpred = m["footmark_pred"].ravel()
    c, gamma = float(m["C"].ravel()[0]), float(m["gamma"].ravel()[0])
    clf = SVC(C=c, gamma=gamma, kernel="rbf", tol=1e-3, cache_size=200)
    # Wall and CPU time (process_time: less sensitive to other work on a shared machine).
    t0, c0 = time.perf_counter(), time.process_time()
    clf.fit(xtr, ytr)
    fit_s, fit_cpu_s = time.perf_counter() - t0, time.process_time() - c0
    t0, c0 = time.perf_counter(), time.process_time()
    pred = clf.predict(xte)
    batch_s, batch_cpu_s = time.perf_counter() - t0, time.process_time() - c0
    n_single = min(200, len(xte))
    t0 = time.perf_counter()
    for i in range(n_single):
        clf.predict(xte[i : i + 1])
    single_s = (time.perf_counter() - t0) / max(n_single, 1)
    acc = float(np.mean(pred == yte))
    # Median of single predictions too (the mean above is what earlier reports quoted).
    singles = []
    for i in range(n_single):
        t0 = time.perf_counter()
        clf.predict(xte[i : i + 1])
        singles.append(time.perf_counter() - t0)
    single_median_s = float(np.median(singles)) if singles else float("nan")
    out = {
        "sklearn_version": sklearn.__version__,
        "train_windows": int(len(ytr)),
        "train_stride": stride,
        "test_windows": int(len(yte)),
        "features": int(xtr.shape[1]),
        "C": c,
        "gamma": gamma,
        "sklearn": {
            "fit_s": fit_s,
            "fit_cpu_s": fit_cpu_s,
            "n_support": int(clf.n_support_.sum()),
            "predict_batch_s_per_window": batch_s / max(len(xte), 1),
            "predict_batch_cpu_s_per_window": batch_cpu_s / max(len(xte), 1),
            "predict_single_s": single_s,
            "predict_single_median_s": single_median_s,
            "test_accuracy": acc,
        },
    }
    if stride == 1:
        out["footmark"] = {
            "train_s": fm.get("train_s"),
            "n_support": fm.get("n_support"),
            "predict_s_per_window": fm.get("predict_s_per_window"),
            "test_accuracy": float(np.mean(fpred == yte)),
        }
        out["prediction_agreement"] = float(np.mean(fpred == pred))
        out["accuracy_difference_points"] = 100.0 * (float(np.mean(fpred == yte)) - acc)
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
