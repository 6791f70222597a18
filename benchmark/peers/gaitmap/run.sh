#!/usr/bin/env bash
# gaitmap's ShoeZuptDetector and RtsKalman timed on the same real trial as footmark's
# criterion bench `ins_speed` (the side by side of docs/benchmarks/ins.md). Makes a virtual
# environment (default /tmp/footmark-gaitmap-venv, override with VENV=...), installs
# gaitmap from PyPI (GAITMAP_VERSION, default 2.6.0) and runs bench.py, which reads the
# trial's .mat file with scipy.io.loadmat and prints one JSON object (medians of RUNS runs
# after a warm-up run that compiles gaitmap's numba code).
#
# Usage: benchmark/peers/gaitmap/run.sh [RUNS]        (default 15)
#        benchmark/peers/gaitmap/run.sh accuracy      RtsKalman on all 44 trials with the
#          stored zv_shoe_opt flags: pyshoe-style ARMSE per trial, halves A/B, and speed in
#          one run (accuracy.py; footmark's side: cargo run --release -p footmark-ins
#          --example smoother_split, and footmark vicon-eval ... --smoother rts)
# Needs: python3 with venv, PyPI, and the shared data (FOOTMARK_SHARED, default ../shared
# beside the workspace). The footmark side: cargo bench -p footmark-ins --bench ins_speed
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${VENV:-/tmp/footmark-gaitmap-venv}"
shared="${FOOTMARK_SHARED:-$root/../shared}"
runs="${1:-15}"
trial="$shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat"
[ -f "$trial" ] || { echo "missing $trial (set FOOTMARK_SHARED)" >&2; exit 1; }

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
fi
if ! "$venv/bin/python" -c "import gaitmap" 2>/dev/null; then
  "$venv/bin/pip" install --quiet "gaitmap==${GAITMAP_VERSION:-2.6.0}" scipy
fi
if [ "$runs" = accuracy ]; then
  exec "$venv/bin/python" "$here/accuracy.py" "$shared/data/pyshoe-vicon"
fi
exec "$venv/bin/python" "$here/bench.py" "$trial" "$runs"
