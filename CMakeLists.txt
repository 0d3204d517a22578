# SPDX-License-Identifier: BSD-3-Clause
cmake_minimum_required(VERSION 3.22)
project(KernelFeedback VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Kernel surrogates of value-function gradients for real-time optimal feedback control")

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES AND PROJECT_IS_TOP_LEVEL)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(KFB_BUILD_TESTS "Unit, integration, CLI and package tests" ${PROJECT_IS_TOP_LEVEL})
option(KFB_BUILD_CLI "The kfb command-line program (needs CLI11, nlohmann-json)" ${PROJECT_IS_TOP_LEVEL})
option(KFB_BUILD_EXAMPLES "The example programs (run as tests)" ${PROJECT_IS_TOP_LEVEL})
option(KFB_BUILD_BENCHMARKS "Google Benchmark programs (not tests)" OFF)
set(KFB_BUILD_PYTHON "AUTO" CACHE STRING
    "The Python module kernelfeedback (pybind11, numpy): ON, OFF or AUTO (if both are found)")
set_property(CACHE KFB_BUILD_PYTHON PROPERTY STRINGS AUTO ON OFF)
option(KFB_INSTALL "Install rules" ${PROJECT_IS_TOP_LEVEL})
option(KFB_CHECK_RUNTIME_MALLOC "Define EIGEN_RUNTIME_NO_MALLOC for allocation checks" OFF)
option(KFB_NATIVE_ARCH "Compile for this machine's CPU (-march=native); the build is then not portable" OFF)
option(KFB_WITH_OPENMP "Use both/all cores in VKOGA (OpenMP)" ON)
option(KFB_PRECOMPILE_HEADERS "Precompile Eigen (and the CLI's JSON and CLI11) headers" ON)
option(KFB_UNITY_BUILD "Compile related sources of libkfb and the CLI together (faster builds)" ON)
set(KFB_WITH_MPI "AUTO" CACHE STRING "MPI-distributed kfb data (mpirun): ON, OFF or AUTO (if MPI is found)")
set_property(CACHE KFB_WITH_MPI PROPERTY STRINGS AUTO ON OFF)
option(KFB_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(KFB_BUILD_FUZZERS "libFuzzer targets and their bounded ctests (label fuzz; clang)" OFF)
option(KFB_REQUIRE_FORMAT_CHECK "Fail to configure when clang-format (the format test) is missing" OFF)
option(KFB_REQUIRE_DOCS "Fail to configure when Doxygen (the docs target and test) is missing" OFF)

if(KFB_SANITIZE OR KFB_BUILD_FUZZERS)
  # This project's targets only (not exported): an instrumented build is for testing.
  set(_kfb_sanitizers -fsanitize=address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer)
  if(KFB_BUILD_FUZZERS)
    list(APPEND _kfb_sanitizers -fsanitize=fuzzer-no-link)  # coverage feedback from the library
  endif()
  add_compile_options(${_kfb_sanitizers})
  add_link_options(${_kfb_sanitizers})
endif()


include(GNUInstallDirs)
include(CMakePackageConfigHelpers)
list(PREPEND CMAKE_MODULE_PATH "${PROJECT_SOURCE_DIR}/cmake/modules")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
if(KFB_WITH_MPI STREQUAL "AUTO")
  find_package(MPI COMPONENTS CXX QUIET)
  set(KFB_WITH_MPI ${MPI_CXX_FOUND})
elseif(KFB_WITH_MPI)
  find_package(MPI REQUIRED COMPONENTS CXX)
endif()
if(KFB_WITH_MPI)
  set(KFB_WITH_MPI ON)
else()
  set(KFB_WITH_MPI OFF)
endif()
message(STATUS "KernelFeedback: MPI-distributed kfb data: ${KFB_WITH_MPI}")
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense
             sunlinsolspgmr sunnonlinsolfixedpoint)
set(KFB_SUITESPARSE_COMPONENTS KLU)
find_package(SuiteSparse REQUIRED COMPONENTS ${KFB_SUITESPARSE_COMPONENTS})

configure_file(include/kfb/config.hpp.in "${PROJECT_BINARY_DIR}/include/kfb/config.hpp" @ONLY)

# --- KernelFeedback::headers: the templated library, Eigen only --------------------------------
add_library(kfb_headers INTERFACE)
add_library(KernelFeedback::headers ALIAS kfb_headers)
set_target_properties(kfb_headers PROPERTIES EXPORT_NAME headers)
target_include_directories(kfb_headers INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(kfb_headers INTERFACE cxx_std_17)
# Threads: the collocation's two elimination sweeps run on a std::thread (CollocationOptions::threads).
find_package(Threads REQUIRED)
target_link_libraries(kfb_headers INTERFACE Eigen3::Eigen Threads::Threads)
if(KFB_CHECK_RUNTIME_MALLOC)
  target_compile_definitions(kfb_headers INTERFACE EIGEN_RUNTIME_NO_MALLOC)
endif()
if(KFB_NATIVE_ARCH)
  # Exported on purpose: Eigen's inline code (GEMM blocking, packet sizes, alignment) differs
  # between instruction sets, and libkfb and its consumers must compile it identically — a
  # consumer built without the flag would share symbols with different layouts (heap
  # corruption). So a native build is for this machine and its consumers on it.
  target_compile_options(kfb_headers INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

# --- KernelFeedback::kfb: explicit instantiations for double + SUNDIALS/SuiteSparse glue -------
add_library(kfb
  src/fem/structured-mesh.cpp
  src/fem/q1-element.cpp
  src/fem/assembler.cpp
  src/fem/gripper-coupling.cpp
  src/fem/gst-parameters.cpp
  src/fem/gst-model.cpp
  src/fem/modal-spectrum.cpp
  src/fem/craig-bampton-reduction.cpp
  src/bvp/almost-block-diagonal.cpp
  src/bvp/boundary-conditions.cpp
  src/bvp/bvp-solution.cpp
  src/ocp/lyapunov.cpp
  src/ocp/penalized-pmp.cpp
  src/ocp/open-loop-solver.cpp
  src/ocp/riccati.cpp
  src/ocp/lqr.cpp
  src/ocp/descriptor-ocp.cpp
  src/ocp/descriptor-lu.cpp
  src/ocp/reduced-gst-ocp.cpp
  src/ocp/state-constraints.cpp
  src/ocp/ball-obstacle.cpp
  src/ocp/reduced-ball-obstacle.cpp
  src/ocp/bound-constraints.cpp
  src/ocp/exponential-penalty.cpp
  src/linalg/klu-solver.cpp
  src/kernels/kernel.cpp
  src/kernels/simd-kernel-column.cpp
  src/kernels/kernel-expansion.cpp
  src/kernels/power-function.cpp
  src/kernels/vkoga.cpp
  src/kernels/multi-stage-surrogate.cpp
  src/kernels/multi-stage-trainer.cpp
  src/kernels/gamma-cross-validation.cpp
  src/kernels/surrogate-file.cpp
  src/data/sample-set.cpp
  src/feedback/feedback-law.cpp
  src/feedback/lqr-feedback-law.cpp
  src/feedback/surrogate-feedback-law.cpp
  src/feedback/box-limited-feedback-law.cpp
  src/feedback/projected-feedback-law.cpp
  src/feedback/plan-tracking-law.cpp
  src/feedback/closed-loop.cpp
  src/feedback/force-pulses.cpp
  src/feedback/measurement-noise.cpp
  src/data/sample-set-file.cpp
  src/data/start-design.cpp
  src/data/start-grid.cpp
  src/data/start-shorthand.cpp
  src/data/open-loop-batch.cpp
  src/data/lqr-superposition.cpp
  src/training/closed-loop-aggregation.cpp
  src/training/full-order-plant.cpp
  src/training/relative-power-along-loop.cpp
  src/training/replanning-closed-loop.cpp
  src/io/atomic-file.cpp
  src/io/read-file.cpp
  src/io/binary-format.cpp
  src/io/csv-fields.cpp
  src/io/csv-writer.cpp
  src/memory-advice.cpp
  src/parallel-for.cpp
  src/version.cpp)
add_library(KernelFeedback::kfb ALIAS kfb)
set_target_properties(kfb PROPERTIES EXPORT_NAME kfb
  VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR}
  POSITION_INDEPENDENT_CODE ON)
target_link_libraries(kfb
  PUBLIC kfb_headers
  PRIVATE SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense
          SUNDIALS::sunlinsolspgmr SUNDIALS::sunnonlinsolfixedpoint
          SuiteSparse::KLU)
if(KFB_WITH_OPENMP)
  find_package(OpenMP REQUIRED COMPONENTS CXX)
  target_link_libraries(kfb PRIVATE OpenMP::OpenMP_CXX)
  # OpenMP is for VKOGA's own parallel loops. Eigen would otherwise also split every GEMM over
  # the threads — a loss for the BVP solver's small blocks, and oversubscription when solves run
  # in parallel (measured: an open-loop test 3.8 s → 26 s).
  target_compile_definitions(kfb PRIVATE EIGEN_DONT_PARALLELIZE)
endif()
target_compile_definitions(kfb PUBLIC KFB_EXPLICIT_INSTANTIATION)
include(cmake/KfbBuildSpeed.cmake)
# Sources that instantiate the same Eigen kernels (dense LU, GEMM, Schur forms) compile together,
# in groups of similar cost, so that two cores finish them at about the same time.
kfb_unity_group(kfb dense src/ocp/riccati.cpp src/ocp/lyapunov.cpp src/ocp/lqr.cpp
                src/ocp/descriptor-lu.cpp
                src/fem/modal-spectrum.cpp src/fem/craig-bampton-reduction.cpp
                src/ocp/reduced-gst-ocp.cpp)
kfb_unity_group(kfb collocation src/ocp/open-loop-solver.cpp src/ocp/penalized-pmp.cpp
                src/ocp/descriptor-ocp.cpp
                src/bvp/almost-block-diagonal.cpp src/bvp/boundary-conditions.cpp
                src/bvp/bvp-solution.cpp src/data/open-loop-batch.cpp src/data/lqr-superposition.cpp
                src/training/closed-loop-aggregation.cpp src/training/relative-power-along-loop.cpp)
kfb_unity_group(kfb kernels src/feedback/surrogate-feedback-law.cpp src/kernels/vkoga.cpp
                src/kernels/kernel.cpp src/kernels/kernel-expansion.cpp src/kernels/power-function.cpp
                src/kernels/multi-stage-surrogate.cpp src/kernels/multi-stage-trainer.cpp
                src/kernels/gamma-cross-validation.cpp
                src/kernels/surrogate-file.cpp)
kfb_unity_group(kfb model src/fem/structured-mesh.cpp src/fem/q1-element.cpp src/fem/assembler.cpp
                src/fem/gripper-coupling.cpp src/fem/gst-parameters.cpp src/fem/gst-model.cpp
                src/ocp/state-constraints.cpp src/ocp/ball-obstacle.cpp
                src/ocp/reduced-ball-obstacle.cpp src/ocp/bound-constraints.cpp
                src/ocp/exponential-penalty.cpp)
kfb_unity_group(kfb feedback src/feedback/feedback-law.cpp src/feedback/lqr-feedback-law.cpp
                src/feedback/box-limited-feedback-law.cpp src/feedback/projected-feedback-law.cpp
                src/feedback/closed-loop.cpp
                src/feedback/force-pulses.cpp src/feedback/measurement-noise.cpp
                src/data/sample-set.cpp src/data/sample-set-file.cpp
                src/data/start-design.cpp src/data/start-grid.cpp src/data/start-shorthand.cpp
                src/io/atomic-file.cpp src/io/read-file.cpp
                src/io/binary-format.cpp src/io/csv-fields.cpp src/io/csv-writer.cpp
                src/linalg/klu-solver.cpp src/memory-advice.cpp src/parallel-for.cpp
                src/version.cpp)
kfb_precompile_headers(kfb <Eigen/Dense> <Eigen/Sparse> <string> <vector>)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kfb PRIVATE -Wall -Wextra -Wpedantic)
  if(KFB_NATIVE_ARCH AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12 reports its own AVX-512 intrinsics (avx512fintrin.h) as maybe-uninitialized.
    target_compile_options(kfb PRIVATE -Wno-maybe-uninitialized)
  endif()
endif()

if(KFB_BUILD_TESTS)
  enable_testing()  # before examples/, whose programs run as tests too
endif()
if(KFB_BUILD_CLI OR KFB_BUILD_FUZZERS)  # the fuzzers drive the CLI's config and file readers
  # Found here, not in apps/kfb, so that the CLI's tests see the same imported target.
  find_package(nlohmann_json 3.10 REQUIRED)
  add_subdirectory(apps/kfb)
endif()
if(NOT KFB_BUILD_PYTHON STREQUAL "OFF" AND (KFB_BUILD_CLI OR KFB_BUILD_FUZZERS))
  add_subdirectory(python)  # on kfb_cli_core: the config, the plant and the pipeline steps
elseif(KFB_BUILD_PYTHON STREQUAL "ON")
  message(FATAL_ERROR "KFB_BUILD_PYTHON needs the CLI's library (KFB_BUILD_CLI=ON)")
endif()
if(KFB_BUILD_EXAMPLES)
  add_subdirectory(examples)
endif()
if(KFB_BUILD_TESTS)
  add_subdirectory(tests)
endif()
if(KFB_BUILD_BENCHMARKS)
  add_subdirectory(benchmarks)
endif()
if(KFB_BUILD_FUZZERS)
  add_subdirectory(fuzz)
endif()

# --- API reference -----------------------------------------------------------------------------
find_package(Doxygen QUIET)
if(KFB_REQUIRE_DOCS AND NOT DOXYGEN_FOUND)
  message(FATAL_ERROR "KFB_REQUIRE_DOCS: doxygen not found (apt-get install doxygen)")
endif()
if(DOXYGEN_FOUND)
  configure_file(docs/Doxyfile.in "${PROJECT_BINARY_DIR}/Doxyfile" @ONLY)
  add_custom_target(docs COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/Doxyfile"
                    WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
                    COMMENT "API reference: ${PROJECT_BINARY_DIR}/docs/html/index.html" VERBATIM)
  if(KFB_BUILD_TESTS)  # warnings are errors, so CI's test run keeps the reference clean
    add_test(NAME docs.doxygen COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/Doxyfile"
             WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}")
    set_tests_properties(docs.doxygen PROPERTIES LABELS docs)
  endif()
endif()

# --- Install and package export ----------------------------------------------------------------
if(KFB_INSTALL)
  set(KFB_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/KernelFeedback")
  # Two export sets, one per package component: `headers` needs Eigen only, `kfb` (the compiled
  # library) also SUNDIALS, SuiteSparse and OpenMP.
  install(TARGETS kfb_headers EXPORT KernelFeedbackHeadersTargets)
  install(TARGETS kfb EXPORT KernelFeedbackTargets
          ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
          LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
          RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(DIRECTORY include/kfb DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}
          FILES_MATCHING PATTERN "*.hpp" PATTERN "*.hxx")
  install(FILES "${PROJECT_BINARY_DIR}/include/kfb/config.hpp"
          DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/kfb)
  install(EXPORT KernelFeedbackHeadersTargets NAMESPACE KernelFeedback::
          DESTINATION ${KFB_CMAKE_DIR})
  install(EXPORT KernelFeedbackTargets NAMESPACE KernelFeedback:: DESTINATION ${KFB_CMAKE_DIR})
  configure_package_config_file(cmake/KernelFeedbackConfig.cmake.in
    "${PROJECT_BINARY_DIR}/KernelFeedbackConfig.cmake" INSTALL_DESTINATION ${KFB_CMAKE_DIR})
  # 0.x: a minor bump may break the API, so only the same minor version is compatible.
  write_basic_package_version_file("${PROJECT_BINARY_DIR}/KernelFeedbackConfigVersion.cmake"
    COMPATIBILITY SameMinorVersion)
  install(FILES "${PROJECT_BINARY_DIR}/KernelFeedbackConfig.cmake"
                "${PROJECT_BINARY_DIR}/KernelFeedbackConfigVersion.cmake"
                cmake/modules/FindSuiteSparse.cmake
          DESTINATION ${KFB_CMAKE_DIR})
  install(DIRECTORY examples/custom-controller examples/header-only-consumer
          DESTINATION ${CMAKE_INSTALL_DOCDIR}/examples)
endif()
