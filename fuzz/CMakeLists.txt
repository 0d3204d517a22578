# SPDX-License-Identifier: BSD-3-Clause
# libFuzzer targets (clang only; KFB_BUILD_FUZZERS). Each runs as a bounded ctest under the label
# `fuzz`: KFB_FUZZ_SECONDS of fuzzing from the seed corpus in fuzz/corpus/<name>, new inputs
# collected in the build tree. A crash fails the test; libFuzzer leaves the input as crash-* in
# the test's working directory — add it to the corpus and as a regression test.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "KFB_BUILD_FUZZERS needs clang (CXX=clang++)")
endif()
set(KFB_FUZZ_SECONDS 30 CACHE STRING "Seconds of fuzzing per target in the fuzz tests")
foreach(name config surrogate sample-set)
  string(REPLACE "-" "_" source "${name}")
  add_executable(kfb-fuzz-${name} ${source}_fuzzer.cpp)
  target_link_libraries(kfb-fuzz-${name} PRIVATE kfb_cli_core)
  target_compile_options(kfb-fuzz-${name} PRIVATE -fsanitize=fuzzer)
  target_link_options(kfb-fuzz-${name} PRIVATE -fsanitize=fuzzer)
  set(work "${CMAKE_CURRENT_BINARY_DIR}/corpus-${name}")
  file(MAKE_DIRECTORY "${work}")
  add_test(NAME fuzz.${name}
           COMMAND kfb-fuzz-${name} -max_total_time=${KFB_FUZZ_SECONDS} -rss_limit_mb=2048
                   -timeout=10 "${work}" "${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name}"
           WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}")
  set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 600)
endforeach()
