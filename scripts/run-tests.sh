#!/usr/bin/env bash
# Builds KernelFeedback and runs the test suite (labels unit, cli, example, package, format).
# Benchmarks are not tests: they live in a separate target (KFB_BUILD_BENCHMARKS).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
ctest --test-dir build --output-on-failure -j "$(nproc)"
