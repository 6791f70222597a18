#!/usr/bin/env bash
# Installs the system packages footmark needs on Debian (idempotent).
# As root it runs apt-get; otherwise it prints the exact command and stops.
set -euo pipefail
PKGS=(
  pkg-config clang libclang-dev
  libapriltag-dev libapriltag3
  libopencv-dev
  libopenblas-dev
  fonts-dejavu-core
  python3-venv
  libsqlite3-dev
)
missing=()
for p in "${PKGS[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -eq 0 ]; then
  exit 0
fi
cmd="apt-get install -y --no-install-recommends ${missing[*]}"
if [ "$(id -u)" -ne 0 ]; then
  echo "footmark needs these system packages: ${missing[*]}" >&2
  echo "Run as root:  apt-get update && $cmd" >&2
  exit 1
fi
echo "install-deps: installing ${missing[*]}" >&2
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
$cmd
