#!/usr/bin/env bash
# linfa-svm and smartcore against footmark's own SMO on exactly the windows scikit-learn
# gets (benchmark/peers/sklearn/run.sh): exports them with `footmark train --export`
# (same arguments, so the same bytes), builds this standalone crate in release and runs
# each implementation on one thread. Prints one JSON object per implementation.
#
# Usage: benchmark/peers/rust-svm/run.sh [FEATURES] [IMPL...]
#   FEATURES: unit_vectors (pyshoe's, default), paper or stats.
#   IMPL: any of footmark linfa smartcore (default: all three).
# Environment:
#   FOOTMARK           built footmark binary (default target/release/footmark)
#   FOOTMARK_SHARED    the shared data (default ../shared beside the workspace)
#   OUT                output folder (default /tmp/footmark-rust-svm)
#   CARGO_TARGET_DIR   where this crate is built (default: its own target/)
#   LINFA_STRIDE, SMARTCORE_STRIDE, FOOTMARK_STRIDE: train on every M-th window
#                      (default 1 = all 9000) for an implementation too slow for all
#   THREADS            rayon threads for footmark (default 1)
#   LINFA_ARGS         extra arguments for linfa, e.g. --no-shrinking (linfa-svm 0.7.2's
#                      shrinking returns a wrong model on the paper features: see
#                      docs/benchmarks/classifier.md)
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
footmark="${FOOTMARK:-$root/target/release/footmark}"
shared="${FOOTMARK_SHARED:-$root/../shared}"
features="${1:-unit_vectors}"
shift || true
impls=("$@")
[ ${#impls[@]} -eq 0 ] && impls=(footmark linfa smartcore)
out="${OUT:-/tmp/footmark-rust-svm}"
mkdir -p "$out"
export CARGO_TARGET_DIR="${CARGO_TARGET_DIR:-$here/target}"

cargo build --release --quiet --manifest-path "$here/Cargo.toml"
bin="$CARGO_TARGET_DIR/release/footmark-peer-rust-svm"

windows="$out/windows-$features.mat"
if [ ! -f "$windows" ]; then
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
  "$footmark" train --class "walk=$walk" --class "run=$run" --features "$features" \
    "${gamma_args[@]}" --folds 0 --out "$out/model-$features.json" \
    --export "$windows" --json > "$out/footmark-$features.json"
fi

for impl in "${impls[@]}"; do
  case "$impl" in
    footmark) stride="${FOOTMARK_STRIDE:-1}" ;;
    linfa) stride="${LINFA_STRIDE:-1}" ;;
    smartcore) stride="${SMARTCORE_STRIDE:-1}" ;;
    *) echo "unknown implementation $impl (footmark, linfa, smartcore)" >&2; exit 2 ;;
  esac
  echo "# $(uptime)" >&2
  extra=()
  [ "$impl" = linfa ] && [ -n "${LINFA_ARGS:-}" ] && read -r -a extra <<< "$LINFA_ARGS"
  "$bin" "$windows" --impl "$impl" --train-stride "$stride" --threads "${THREADS:-1}" "${extra[@]}"
done
