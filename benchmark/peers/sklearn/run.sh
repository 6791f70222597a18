#!/usr/bin/env bash
# scikit-learn's SVC on exactly the windows footmark trained on (the side-by-side of
# BENCHMARKS.md, classifier section). Makes a virtual environment (default /tmp/footmark-sklearn-venv,
# override with VENV=...), installs scikit-learn from PyPI, exports the windows with
# `footmark train --export`, and runs svc.py on them.
#
# Usage: benchmark/peers/sklearn/run.sh [FEATURES] [EXTRA footmark train ARGS...]
#   FEATURES: unit_vectors (pyshoe's, default), paper or stats.
# TRAIN_STRIDE=M trains scikit-learn on every M-th training window only (the subsets of
# benchmark/peers/rust-svm/run.sh). The load average is printed to stderr before each step.
# Needs: a built footmark (FOOTMARK=path, default target/release/footmark) and the
# shared data (FOOTMARK_SHARED, default ../shared beside the workspace).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${VENV:-/tmp/footmark-sklearn-venv}"
footmark="${FOOTMARK:-$root/target/release/footmark}"
shared="${FOOTMARK_SHARED:-$root/../shared}"
features="${1:-unit_vectors}"
shift || true
out="${OUT:-/tmp/footmark-sklearn}"
mkdir -p "$out"

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
  "$venv/bin/pip" install --quiet "scikit-learn==${SKLEARN_VERSION:-1.9.1}" scipy
fi

d="$shared/data/pyshoe-vicon"
walk="" run=""
while IFS=, read -r trial motion; do
  [ "$trial" = trial ] && continue
  case "$motion" in
    walk) walk="${walk:+$walk,}$d/$trial.mat" ;;
    run) run="${run:+$run,}$d/$trial.mat" ;;
  esac
done < "$d/labels.csv"

gamma_args=()
[ "$features" = unit_vectors ] && gamma_args=(--gamma 0.001)
echo "# before footmark train: $(uptime)" >&2
"$footmark" train --class "walk=$walk" --class "run=$run" --features "$features" \
  "${gamma_args[@]}" --folds 0 --out "$out/model-$features.json" \
  --export "$out/windows-$features.mat" --json "$@" > "$out/footmark-$features.json"
echo "# before scikit-learn: $(uptime)" >&2
"$venv/bin/python" "$here/svc.py" "$out/windows-$features.mat" "$out/footmark-$features.json" \
  --train-stride "${TRAIN_STRIDE:-1}"
echo "# after: $(uptime)" >&2
