# SPDX-License-Identifier: BSD-3-Clause
# Google Benchmark programs. Not tests: build with -DKFB_BUILD_BENCHMARKS=ON and run by hand, e.g.
#   build/bin/kfb-bench-open-loop --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
find_package(benchmark REQUIRED)
add_executable(kfb-bench-open-loop open-loop_benchmark.cpp)
target_link_libraries(kfb-bench-open-loop PRIVATE KernelFeedback::kfb benchmark::benchmark)
set_target_properties(kfb-bench-open-loop PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_executable(kfb-bench-vkoga vkoga_benchmark.cpp)
target_link_libraries(kfb-bench-vkoga PRIVATE KernelFeedback::kfb benchmark::benchmark)
set_target_properties(kfb-bench-vkoga PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_executable(kfb-bench-feedback feedback_benchmark.cpp)
target_link_libraries(kfb-bench-feedback PRIVATE KernelFeedback::kfb benchmark::benchmark)
set_target_properties(kfb-bench-feedback PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
# The coverage issue's metric study (a measurement program, run by scripts/coverage-metric-study.sh).
if(TARGET nlohmann_json::nlohmann_json)
  add_executable(kfb-study-metric studies/metric-study.cpp)
  target_link_libraries(kfb-study-metric PRIVATE KernelFeedback::kfb nlohmann_json::nlohmann_json)
  set_target_properties(kfb-study-metric PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
endif()
# The pivot guard's study on the linear kernel past its rank (docs/math/vkoga.md).
add_executable(kfb-study-vkoga-rank studies/vkoga-rank-study.cpp)
target_link_libraries(kfb-study-vkoga-rank PRIVATE KernelFeedback::kfb)
set_target_properties(kfb-study-vkoga-rank PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_executable(kfb-bench-sample-set-io sample-set-io_benchmark.cpp)
target_link_libraries(kfb-bench-sample-set-io PRIVATE KernelFeedback::kfb benchmark::benchmark)
set_target_properties(kfb-bench-sample-set-io PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
add_executable(kfb-bench-abd almost-block-diagonal_benchmark.cpp)
target_link_libraries(kfb-bench-abd PRIVATE KernelFeedback::kfb benchmark::benchmark)
set_target_properties(kfb-bench-abd PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
