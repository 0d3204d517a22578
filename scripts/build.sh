#!/usr/bin/env bash
# Configures and builds KernelFeedback in build/ (Release, tuned for this machine's CPU), after
# installing missing packages. Extra arguments go to cmake (e.g. -DKFB_NATIVE_ARCH=OFF).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DKFB_NATIVE_ARCH=ON "$@"
cmake --build build -j "$(nproc)"
