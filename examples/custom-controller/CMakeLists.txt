# SPDX-License-Identifier: BSD-3-Clause
# A downstream project: copy this folder to start your own controller.
cmake_minimum_required(VERSION 3.22)
project(kfb-custom-controller LANGUAGES CXX)
find_package(KernelFeedback 0.1 REQUIRED)
add_executable(custom-controller main.cpp)
target_link_libraries(custom-controller PRIVATE KernelFeedback::kfb)
