#!/usr/bin/env bash
# Configures and builds KernelFeedback in build/ (Release, tuned for this machine's CPU), after
# installing the packages the build needs (scripts/install-deps.sh main; python too when asked
# for the Python module with -DKFB_BUILD_PYTHON=ON).
#   scripts/build.sh [--target T]... [cmake configure arguments, e.g. -DKFB_NATIVE_ARCH=OFF]
# (in any order)
# With --target only those targets (and what they need) are built; without, everything.
set -euo pipefail
cd "$(dirname "$0")/.."
# --target T may come anywhere among the arguments; the others go to cmake's configure step.
targets=() configure=()
while (($#)); do
  if [[ $1 == --target ]]; then
    (($# >= 2)) || { echo "build.sh: --target needs a target name" >&2; exit 2; }
    targets+=(--target "$2")
    shift 2
  else
    configure+=("$1")
    shift
  fi
done
profile=main
for arg in "${configure[@]}"; do
  [[ $arg == -DKFB_BUILD_PYTHON=ON ]] && profile=python
done
bash scripts/install-deps.sh "$profile"
# Ninja for a new build tree: it compiles the CLI and the tests while libkfb's last units still
# build (make waits for each library target), which matters on two cores. An existing tree keeps
# its generator.
generator=()
[[ -f build/CMakeCache.txt ]] || generator=(-G Ninja)
cmake -S . -B build "${generator[@]}" -DCMAKE_BUILD_TYPE=Release -DKFB_NATIVE_ARCH=ON "${configure[@]}"
cmake --build build -j "$(nproc)" "${targets[@]}"
