# SPDX-License-Identifier: BSD-3-Clause
# Sourced by the scripts that turn a family of kfb-bench-open-loop into a block of docs/:
#   open_loop_benchmark FAMILY OUT
# runs that family, median of 3 repetitions, as JSON into OUT — building the benchmark first if
# the build directory (BUILD, default build) has none.
open_loop_benchmark() {
  local build=${BUILD:-build}
  [[ -x $build/bin/kfb-bench-open-loop ]] ||
    bash scripts/build.sh --target kfb-bench-open-loop -DKFB_BUILD_BENCHMARKS=ON >&2
  "$build/bin/kfb-bench-open-loop" --benchmark_filter="^$1/" --benchmark_repetitions=3 \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$2"
}
