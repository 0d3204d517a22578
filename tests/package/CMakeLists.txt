# SPDX-License-Identifier: BSD-3-Clause
# Install into a staging prefix, then configure, build and run downstream projects that know the
# library only through find_package(KernelFeedback).
if(NOT KFB_INSTALL OR KFB_SANITIZE OR KFB_BUILD_FUZZERS)
  return()  # an instrumented libkfb cannot link into the uninstrumented consumers
endif()
set(_stage "${CMAKE_CURRENT_BINARY_DIR}/stage")
add_test(NAME package.install
         COMMAND ${CMAKE_COMMAND} --install "${PROJECT_BINARY_DIR}" --prefix "${_stage}" --config $<CONFIG>)
set_tests_properties(package.install PROPERTIES FIXTURES_SETUP kfb_staged LABELS package)

# The header-only consumer must configure without the compiled library's dependencies.
set(_without_custom-controller "")
set(_without_header-only-consumer "-DCMAKE_DISABLE_FIND_PACKAGE_SUNDIALS=ON"
    "-DCMAKE_DISABLE_FIND_PACKAGE_SuiteSparse=ON" "-DCMAKE_DISABLE_FIND_PACKAGE_OpenMP=ON")
foreach(consumer custom-controller header-only-consumer)
  add_test(NAME package.${consumer}
           COMMAND ${CMAKE_CTEST_COMMAND} --build-and-test
                   "${PROJECT_SOURCE_DIR}/examples/${consumer}"
                   "${CMAKE_CURRENT_BINARY_DIR}/${consumer}"
                   --build-generator "${CMAKE_GENERATOR}"
                   --build-options "-DCMAKE_PREFIX_PATH=${_stage}"
                                   "-DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}"
                                   "-DCMAKE_BUILD_TYPE=Release" ${_without_${consumer}}
                   --test-command ${consumer})
  set_tests_properties(package.${consumer} PROPERTIES FIXTURES_REQUIRED kfb_staged LABELS package)
endforeach()
