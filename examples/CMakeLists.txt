# SPDX-License-Identifier: BSD-3-Clause
# The CLI's config and argument parsing, in a library of its own so tests and fuzzers link it.
add_library(kfb_cli_core STATIC kfb/config.cpp kfb/commands.cpp kfb/start-state.cpp
                                kfb/trajectory-csv.cpp kfb/progress-line.cpp kfb/fit-command.cpp
                                kfb/closed-loop-command.cpp kfb/pipeline.cpp kfb/figures.cpp
                                kfb/gnuplot.cpp kfb/robustness.cpp kfb/distributed-data.cpp
                                kfb/resource-check.cpp kfb/stage.cpp kfb/training.cpp)
target_include_directories(kfb_cli_core PUBLIC kfb)
target_link_libraries(kfb_cli_core PUBLIC KernelFeedback::kfb nlohmann_json::nlohmann_json)
if(KFB_WITH_MPI)
  target_sources(kfb_cli_core PRIVATE kfb/mpi-data.cpp)
  target_link_libraries(kfb_cli_core PUBLIC MPI::MPI_CXX)
else()
  target_sources(kfb_cli_core PRIVATE kfb/mpi-data-unavailable.cpp)
endif()
# Three units of similar cost (nlohmann::json and Eigen in every one of them).
kfb_unity_group(kfb_cli_core pipeline kfb/pipeline.cpp kfb/figures.cpp kfb/gnuplot.cpp
                kfb/fit-command.cpp kfb/training.cpp)
kfb_unity_group(kfb_cli_core config kfb/robustness.cpp kfb/config.cpp kfb/start-state.cpp
                kfb/trajectory-csv.cpp kfb/progress-line.cpp kfb/stage.cpp)
kfb_unity_group(kfb_cli_core commands kfb/commands.cpp kfb/closed-loop-command.cpp
                kfb/distributed-data.cpp kfb/resource-check.cpp)
kfb_precompile_headers(kfb_cli_core <nlohmann/json.hpp> <Eigen/Dense> <Eigen/Sparse> <string>
                       <vector>)

add_executable(kfb_cli kfb/main.cpp)
set_target_properties(kfb_cli PROPERTIES OUTPUT_NAME kfb RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
target_link_libraries(kfb_cli PRIVATE kfb_cli_core CLI11::CLI11)
if(KFB_PRECOMPILE_HEADERS)
  target_precompile_headers(kfb_cli REUSE_FROM kfb_cli_core)
endif()
if(KFB_INSTALL)
  install(TARGETS kfb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

# Teaching examples: one task each, run as tests (example.<name>).
function(kfb_add_example name)
  add_executable(kfb-example-${name} ${name}.cpp)
  target_link_libraries(kfb-example-${name} PRIVATE KernelFeedback::kfb)
  set_target_properties(kfb-example-${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  if(KFB_BUILD_TESTS)
    add_test(NAME example.${name} COMMAND kfb-example-${name})
    set_tests_properties(example.${name} PROPERTIES LABELS example)
  endif()
endfunction()

kfb_add_example(gst-model-summary)
kfb_add_example(lqr-value-function)
kfb_add_example(fit-lqr-surrogate)
kfb_add_example(closed-loop-surrogate)
kfb_add_example(custom-bvp)
