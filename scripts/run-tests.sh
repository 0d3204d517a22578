#!/usr/bin/env bash
# Builds KernelFeedback and runs the test suite (labels unit, cli, example, package, format,
# docs, mpi, e2e, python). Nothing may go missing silently: MPI, clang-format and Doxygen are required
# here (their tests exist only then), and a ctest run that finds no tests fails. Benchmarks are not tests: they
# live in a separate target (KFB_BUILD_BENCHMARKS).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh tests
bash scripts/build.sh -DKFB_WITH_MPI=ON -DKFB_REQUIRE_FORMAT_CHECK=ON -DKFB_REQUIRE_DOCS=ON \
  -DKFB_BUILD_PYTHON=ON
ctest --test-dir build --output-on-failure --no-tests=error -j "$(nproc)"
