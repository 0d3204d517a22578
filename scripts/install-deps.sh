#!/usr/bin/env bash
# Installs the Debian 12 packages KernelFeedback needs, if any are missing (run as root).
set -euo pipefail
packages=(
  cmake g++ make pkg-config
  libeigen3-dev libsundials-dev libsuitesparse-dev
  libgtest-dev libbenchmark-dev
  libcli11-dev nlohmann-json3-dev
  gnuplot-nox clang-format
  clang libclang-rt-14-dev
  libopenmpi-dev openmpi-bin python3
)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "installing: ${missing[*]}" >&2
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends "${missing[@]}"
fi
