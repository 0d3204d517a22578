#!/usr/bin/env bash
# Installs the Debian 12 packages KernelFeedback needs, if any are missing (run as root).
#   scripts/install-deps.sh [main|python|tests|sanitize|all]   (default: all)
# main:     what the library, kfb and the main job need (compilers, Eigen, SUNDIALS, SuiteSparse,
#           CLI11, nlohmann-json, gnuplot; GoogleTest so that the build tree configures as is)
# python:   + pybind11, numpy and scipy (the Python module, docs/python.md)
# tests:    + python, clang-format, Doxygen, Open MPI (the format, docs and mpi tests), Google
#           Benchmark, pytest and matplotlib (the Python module's tests and examples)
# sanitize: + clang with its sanitizer and OpenMP runtimes (only recommended by clang-14, and
#           this script installs without recommendations)
set -euo pipefail
profile=${1:-all}
main=(cmake g++ make ninja-build pkg-config
      libeigen3-dev libsundials-dev libsuitesparse-dev
      libgtest-dev libcli11-dev nlohmann-json3-dev gnuplot-nox)
python=(python3-dev pybind11-dev python3-numpy python3-scipy)
tests=(clang-format doxygen libopenmpi-dev openmpi-bin libbenchmark-dev
       python3-pytest python3-matplotlib)
sanitize=(clang libclang-rt-14-dev libomp-14-dev)
case "$profile" in
  main) packages=("${main[@]}") ;;
  python) packages=("${main[@]}" "${python[@]}") ;;
  tests) packages=("${main[@]}" "${python[@]}" "${tests[@]}") ;;
  sanitize | all) packages=("${main[@]}" "${python[@]}" "${tests[@]}" "${sanitize[@]}") ;;
  *) echo "usage: $0 [main|python|tests|sanitize|all]" >&2; exit 2 ;;
esac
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
