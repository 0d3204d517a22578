# SPDX-License-Identifier: BSD-3-Clause
find_package(GTest 1.10 REQUIRED)
include(GoogleTest)

add_library(kfb_test_support INTERFACE)
target_include_directories(kfb_test_support INTERFACE support)
target_link_libraries(kfb_test_support INTERFACE GTest::gtest GTest::gtest_main)

# One executable per module keeps link times low; ctest names are unit.<Suite>.<Test>. A module's
# test files compile as one unit (KFB_UNITY_BUILD): GoogleTest and Eigen parsed, and the kernels
# they share instantiated, once per module.
function(kfb_add_unit_tests module)
  add_executable(kfb-unit-${module} ${ARGN})
  target_link_libraries(kfb-unit-${module} PRIVATE KernelFeedback::kfb kfb_test_support)
  if(KFB_UNITY_BUILD)
    set_target_properties(kfb-unit-${module} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 0)
  endif()
  gtest_discover_tests(kfb-unit-${module} TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS unit)
endfunction()

kfb_add_unit_tests(support unit/support/eigen-matchers_test.cpp)
kfb_add_unit_tests(core unit/parallel-for_test.cpp unit/io/read-file_test.cpp
                    unit/io/csv-writer_test.cpp unit/io/csv-fields_test.cpp)
kfb_add_unit_tests(fem
  unit/fem/structured-mesh_test.cpp
  unit/fem/q1-element_test.cpp
  unit/fem/assembler_test.cpp
  unit/fem/gst-model_test.cpp
  unit/fem/modal-spectrum_test.cpp
  unit/fem/craig-bampton-reduction_test.cpp)
kfb_add_unit_tests(ocp
  unit/ocp/lyapunov_test.cpp
  unit/ocp/riccati_test.cpp
  unit/ocp/lqr_test.cpp
  unit/ocp/penalized-pmp_test.cpp
  unit/ocp/open-loop-solver_test.cpp
  unit/ocp/descriptor-ocp_test.cpp
  unit/ocp/ball-obstacle_test.cpp
  unit/ocp/bound-constraints_test.cpp
  unit/ocp/exponential-penalty_test.cpp
  unit/ocp/reduced-gst-ocp_test.cpp
  unit/ocp/reduced-ball-obstacle_test.cpp)
kfb_add_unit_tests(linalg unit/linalg/klu-solver_test.cpp)
kfb_add_unit_tests(kernels
  unit/kernels/kernel_test.cpp
  unit/kernels/simd-kernel-column_test.cpp
  unit/kernels/vkoga_test.cpp
  unit/kernels/power-function_test.cpp
  unit/kernels/surrogate_test.cpp
  unit/kernels/surrogate-file_test.cpp
  unit/kernels/multi-stage-trainer_test.cpp)
kfb_add_unit_tests(data unit/data/sample-set_test.cpp unit/data/offline-data_test.cpp
                   unit/data/start-design_test.cpp)
kfb_add_unit_tests(training unit/training/closed-loop-aggregation_test.cpp
                   unit/training/replanning-closed-loop_test.cpp)
kfb_add_unit_tests(feedback unit/feedback/feedback-law_test.cpp unit/feedback/closed-loop_test.cpp
                   unit/feedback/perturbations_test.cpp unit/feedback/closed-loop-verdict_test.cpp
                   unit/feedback/projected-feedback-law_test.cpp unit/feedback/plan-tracking-law_test.cpp)

# The compiled library's portable path of the kernel column, which the AVX2 code replaces at run
# time on CPUs that have it (kfb/kernels/simd-kernel-column.hpp): the kernel and feedback suites
# again, with that code switched off — one process per test, as above (some tests draw their data
# from std::rand, whose state would otherwise depend on the tests before them).
foreach(module kernels feedback)
  gtest_discover_tests(kfb-unit-${module} TEST_PREFIX "unit.without-avx2." DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS unit ENVIRONMENT KFB_DISABLE_AVX2=1)
endforeach()

# Allocation-free feedback evaluation: header-only build with Eigen's runtime malloc check.
add_executable(kfb-unit-feedback-malloc unit/feedback/allocation-free_test.cpp)
target_link_libraries(kfb-unit-feedback-malloc PRIVATE KernelFeedback::headers kfb_test_support)
target_compile_definitions(kfb-unit-feedback-malloc PRIVATE EIGEN_RUNTIME_NO_MALLOC)
gtest_discover_tests(kfb-unit-feedback-malloc TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS unit)

# Header-only use of the templates (no explicit instantiation, another scalar type).
add_executable(kfb-unit-header-only unit/header-only_test.cpp)
target_link_libraries(kfb-unit-header-only PRIVATE KernelFeedback::headers kfb_test_support)
gtest_discover_tests(kfb-unit-header-only TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS unit)

if(TARGET kfb_cli)
  add_executable(kfb-unit-cli unit/cli/config_test.cpp unit/cli/start-state_test.cpp
                              unit/cli/aggregation-warning_test.cpp unit/cli/report_test.cpp)
  target_link_libraries(kfb-unit-cli PRIVATE kfb_cli_core kfb_test_support)
  gtest_discover_tests(kfb-unit-cli TEST_PREFIX "unit." DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS unit)
  add_subdirectory(cli)
  add_subdirectory(e2e)
endif()

add_subdirectory(package)

# The sources must be formatted with the repository's .clang-format.
find_program(KFB_CLANG_FORMAT NAMES clang-format clang-format-14)
if(KFB_REQUIRE_FORMAT_CHECK AND NOT KFB_CLANG_FORMAT)
  message(FATAL_ERROR "KFB_REQUIRE_FORMAT_CHECK: clang-format not found (apt-get install clang-format)")
endif()
if(KFB_CLANG_FORMAT)
  file(GLOB_RECURSE _kfb_format_sources CONFIGURE_DEPENDS
       "${PROJECT_SOURCE_DIR}/include/*.hpp" "${PROJECT_SOURCE_DIR}/include/*.hxx"
       "${PROJECT_SOURCE_DIR}/src/*.cpp" "${PROJECT_SOURCE_DIR}/tests/*.cpp"
       "${PROJECT_SOURCE_DIR}/tests/*.hpp" "${PROJECT_SOURCE_DIR}/examples/*.cpp"
       "${PROJECT_SOURCE_DIR}/examples/*.hpp" "${PROJECT_SOURCE_DIR}/apps/*.cpp"
       "${PROJECT_SOURCE_DIR}/apps/*.hpp" "${PROJECT_SOURCE_DIR}/python/*.cpp"
       "${PROJECT_SOURCE_DIR}/python/*.hpp"
       "${PROJECT_SOURCE_DIR}/benchmarks/*.cpp" "${PROJECT_SOURCE_DIR}/fuzz/*.cpp")
  add_test(NAME format.clang-format
           COMMAND ${KFB_CLANG_FORMAT} --dry-run -Werror ${_kfb_format_sources})
  set_tests_properties(format.clang-format PROPERTIES LABELS format)
endif()

kfb_add_unit_tests(bvp unit/bvp/collocation-solver_test.cpp unit/bvp/bvp-solution_test.cpp)
kfb_add_unit_tests(bad-input unit/bad-input_test.cpp unit/memory-limit_test.cpp)

# kfb data distributed: mpirun -np 2 and 3, shards + merge, a killed rank and the resumed rerun
# all give the single-process data set (label mpi; only in builds with MPI).
if(KFB_WITH_MPI AND TARGET kfb_cli AND MPIEXEC_EXECUTABLE)
  add_test(NAME mpi.distributed-data
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/mpi/distributed-data-test.sh
                   $<TARGET_FILE:kfb_cli> ${MPIEXEC_EXECUTABLE} ${CMAKE_CURRENT_BINARY_DIR}/mpi-work)
  set_tests_properties(mpi.distributed-data PROPERTIES LABELS mpi TIMEOUT 600)
endif()
