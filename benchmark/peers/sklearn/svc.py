"""scikit-learn SVC (RBF, one-vs-one) on windows exported by `footmark train --export`.

Prints one JSON object: scikit-learn's fit time, support vectors, per-window prediction
time (batch and one at a time), test accuracy, and the agreement with footmark's own
test predictions and numbers (from footmark's --json output, the second argument).
"""
import json
import sys
import time

import numpy as np
import scipy.io
import sklearn
from sklearn.svm import SVC


def main():
    m = scipy.io.loadmat(sys.argv[1])
    fm = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else {}
    xtr, ytr = m["train_x"], m["train_y"].ravel()
    xte, yte = m["test_x"], m["test_y"].ravel()
    fpred = m["footmark_pred"].ravel()
    c, gamma = float(m["C"].ravel()[0]), float(m["gamma"].ravel()[0])
    clf = SVC(C=c, gamma=gamma, kernel="rbf", tol=1e-3, cache_size=200)
    t0 = time.perf_counter()
    clf.fit(xtr, ytr)
    fit_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    pred = clf.predict(xte)
    batch_s = time.perf_counter() - t0
    n_single = min(200, len(xte))
    t0 = time.perf_counter()
    for i in range(n_single):
        clf.predict(xte[i : i + 1])
    single_s = (time.perf_counter() - t0) / max(n_single, 1)
    acc = float(np.mean(pred == yte))
    out = {
        "sklearn_version": sklearn.__version__,
        "train_windows": int(len(ytr)),
        "test_windows": int(len(yte)),
        "features": int(xtr.shape[1]),
        "C": c,
        "gamma": gamma,
        "sklearn": {
            "fit_s": fit_s,
            "n_support": int(clf.n_support_.sum()),
            "predict_batch_s_per_window": batch_s / max(len(xte), 1),
            "predict_single_s": single_s,
            "test_accuracy": acc,
        },
        "footmark": {
            "train_s": fm.get("train_s"),
            "n_support": fm.get("n_support"),
            "predict_s_per_window": fm.get("predict_s_per_window"),
            "test_accuracy": float(np.mean(fpred == yte)),
        },
        "prediction_agreement": float(np.mean(fpred == pred)),
        "accuracy_difference_points": 100.0 * (float(np.mean(fpred == yte)) - acc),
    }
    print(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
