# SPDX-License-Identifier: BSD-3-Clause
# A downstream project that uses only the templated headers: the `headers` component needs Eigen
# alone (no SUNDIALS, SuiteSparse or OpenMP; the package test configures it with those disabled).
cmake_minimum_required(VERSION 3.22)
project(kfb-header-only-consumer LANGUAGES CXX)
find_package(KernelFeedback 0.1 REQUIRED COMPONENTS headers)
add_executable(header-only-consumer main.cpp)
target_link_libraries(header-only-consumer PRIVATE KernelFeedback::headers)
