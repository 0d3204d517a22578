#!/usr/bin/env bash
# The test suite under AddressSanitizer + UndefinedBehaviorSanitizer (clang), plus the libFuzzer
# targets' bounded runs (label fuzz), in build-sanitize/. Any sanitizer report fails the run
# (-fno-sanitize-recover, halt_on_error). Not included: the package tests (an instrumented
# library cannot link into uninstrumented consumers), the e2e run (the full-size pipeline, about
# ten times slower instrumented; its code — kfb data, train, reproduce, the figures and the
# report — runs instrumented in cli.KfbCli.PipelineOnAFewStarts on three starts), the mpi test
# (Open MPI's own allocations would be reported as leaks; the shard and merge code it drives runs
# in the CLI tests) and the Python module (an instrumented extension needs the sanitizer runtime
# preloaded into the interpreter; the library code it calls runs instrumented in the C++ tests).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh sanitize
# -O1 -g1: a fraction of -O2's compile time for Eigen-heavy code, still fast enough to run the
# suite, and with line numbers in the reports; assertions stay on (no NDEBUG).
CC=clang CXX=clang++ cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DKFB_WITH_MPI=OFF \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -g1" \
  -DKFB_SANITIZE=ON -DKFB_BUILD_FUZZERS=ON -DKFB_BUILD_PYTHON=OFF -DKFB_FUZZ_SECONDS="${KFB_FUZZ_SECONDS:-30}" "$@"
cmake --build build-sanitize -j "$(nproc)"
export ASAN_OPTIONS=detect_leaks=1:halt_on_error=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
ctest --test-dir build-sanitize --output-on-failure --no-tests=error -j "$(nproc)" -LE "e2e|format|mpi"
