#!/usr/bin/env bash
# Peer check of footmark's ROS bag support against Python's `rosbags` (a pure-Python
# reader and writer of ROS 1 and ROS 2 bags, independent of footmark and of the `mcap`
# crate): check.py writes a shared Vicon trial with rosbags as a ROS 2 bag in MCAP
# storage, one in SQLite storage (a bag folder) and a ROS 1 bag, runs footmark on each
# and on the CSV of the same samples (the trajectories must be the same bytes), then reads footmark's trajectory bag (`ins --out traj.mcap`) back with
# rosbags and compares every pose with footmark's CSV trajectory. Prints one JSON object.
#
# Makes a virtual environment (default /tmp/footmark-rosbags-venv, override with
# VENV=...), installs rosbags from PyPI (ROSBAGS_VERSION, default 0.11.9) and scipy.
# Usage: benchmark/peers/rosbags/run.sh [FOOTMARK]   (default: target/debug/footmark,
#        built with `cargo build -p footmark`)
# Needs: python3 with venv, PyPI, and the shared data (FOOTMARK_SHARED, default ../shared
# beside the workspace).
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
root="$(cd "$here/../../.." && pwd)"
venv="${VENV:-/tmp/footmark-rosbags-venv}"
shared="${FOOTMARK_SHARED:-$root/../shared}"
footmark="${1:-$root/target/debug/footmark}"
trial="$shared/data/pyshoe-vicon/2017-11-22-11-22-03.mat"
[ -f "$trial" ] || { echo "missing $trial (set FOOTMARK_SHARED)" >&2; exit 1; }
[ -x "$footmark" ] || { echo "missing $footmark (cargo build -p footmark)" >&2; exit 1; }

if [ ! -x "$venv/bin/python" ]; then
  python3 -m venv "$venv"
  "$venv/bin/pip" install --quiet --upgrade pip
fi
if ! "$venv/bin/python" -c "import rosbags, scipy" 2>/dev/null; then
  "$venv/bin/pip" install --quiet "rosbags==${ROSBAGS_VERSION:-0.11.9}" scipy
fi
exec "$venv/bin/python" "$here/check.py" "$trial" "$footmark"
