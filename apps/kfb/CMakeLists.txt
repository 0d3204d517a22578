# SPDX-License-Identifier: BSD-3-Clause
# kfb, the command-line program: the GST benchmark's pipeline from a JSON config. Its commands
# live in a library of their own (kfb_cli_core) so that the CLI tests and the fuzzers link them;
# the program itself is built with KFB_BUILD_CLI.
add_library(kfb_cli_core STATIC config.cpp commands.cpp start-state.cpp trajectory-csv.cpp
                                progress-line.cpp fit-command.cpp closed-loop-command.cpp
                                pipeline.cpp figures.cpp gnuplot.cpp robustness.cpp
                                distributed-data.cpp resource-check.cpp stage.cpp training.cpp
                                plant.cpp matrix-market.cpp coverage.cpp judged-closed-loop.cpp
                                aggregation.cpp part-directory.cpp interruption.cpp
                                reduce-command.cpp replanning.cpp)
target_include_directories(kfb_cli_core PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
# PIC: the Python module (a shared object) links it too.
set_target_properties(kfb_cli_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_link_libraries(kfb_cli_core PUBLIC KernelFeedback::kfb nlohmann_json::nlohmann_json)
if(KFB_WITH_MPI)
  target_sources(kfb_cli_core PRIVATE mpi-data.cpp)
  target_link_libraries(kfb_cli_core PUBLIC MPI::MPI_CXX)
else()
  target_sources(kfb_cli_core PRIVATE mpi-data-unavailable.cpp)
endif()
# Three units of similar cost (nlohmann::json and Eigen in every one of them).
kfb_unity_group(kfb_cli_core pipeline pipeline.cpp figures.cpp gnuplot.cpp fit-command.cpp
                training.cpp aggregation.cpp replanning.cpp)
kfb_unity_group(kfb_cli_core config robustness.cpp config.cpp start-state.cpp trajectory-csv.cpp
                progress-line.cpp stage.cpp judged-closed-loop.cpp)
kfb_unity_group(kfb_cli_core commands commands.cpp closed-loop-command.cpp distributed-data.cpp
                resource-check.cpp plant.cpp matrix-market.cpp coverage.cpp
                part-directory.cpp interruption.cpp reduce-command.cpp)
kfb_precompile_headers(kfb_cli_core <nlohmann/json.hpp> <Eigen/Dense> <Eigen/Sparse> <string>
                       <vector>)

if(KFB_BUILD_CLI)
  find_package(CLI11 REQUIRED)
  add_executable(kfb_cli main.cpp)
  set_target_properties(kfb_cli PROPERTIES OUTPUT_NAME kfb
                                           RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
  target_link_libraries(kfb_cli PRIVATE kfb_cli_core CLI11::CLI11)
  if(KFB_PRECOMPILE_HEADERS)
    target_precompile_headers(kfb_cli REUSE_FROM kfb_cli_core)
    # The reused header was compiled with -fPIC (kfb_cli_core is PIC); so must main.cpp be.
    if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
      target_compile_options(kfb_cli PRIVATE -fPIC)
    endif()
  endif()
  if(KFB_INSTALL)
    install(TARGETS kfb_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  endif()
endif()
