# SPDX-License-Identifier: BSD-3-Clause
# The Python module `kernelfeedback` (docs/python.md): pybind11 bindings of the library and of the
# kfb pipeline, built into ${PROJECT_BINARY_DIR}/python (PYTHONPATH=build/python imports it) and
# installed into the interpreter's site-packages below CMAKE_INSTALL_PREFIX.

# The interpreter must import numpy. The first python3 on PATH may be a user's own (pyenv, conda)
# without it, so unless Python3_EXECUTABLE is given, each python3 on PATH is tried in turn.
if(NOT Python3_EXECUTABLE)
  string(REPLACE ":" ";" _kfb_path "$ENV{PATH}")
  foreach(_kfb_dir IN LISTS _kfb_path)
    if(EXISTS "${_kfb_dir}/python3")
      execute_process(COMMAND "${_kfb_dir}/python3" -c "import numpy" RESULT_VARIABLE _kfb_rc
                      OUTPUT_QUIET ERROR_QUIET)
      if(_kfb_rc EQUAL 0)
        set(Python3_EXECUTABLE "${_kfb_dir}/python3" CACHE FILEPATH "The Python of kernelfeedback")
        break()
      endif()
    endif()
  endforeach()
endif()
if(KFB_BUILD_PYTHON STREQUAL "ON")
  set(_kfb_python_required REQUIRED)
endif()
find_package(Python3 3.8 ${_kfb_python_required} COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  set(PYBIND11_FINDPYTHON ON)
  find_package(pybind11 2.6 CONFIG ${_kfb_python_required})
endif()
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(STATUS "KernelFeedback: Python module: OFF (needs python3-numpy and pybind11-dev)")
  return()
endif()
message(STATUS "KernelFeedback: Python module: ON (${Python3_EXECUTABLE}, pybind11 ${pybind11_VERSION})")

set(KFB_PYTHON_DIR "${PROJECT_BINARY_DIR}/python" CACHE INTERNAL "")
pybind11_add_module(kfb_python MODULE
  src/module.cpp
  src/conversions.cpp
  src/model.cpp
  src/lqr.cpp
  src/open-loop.cpp
  src/kernels.cpp
  src/feedback.cpp
  src/pipeline.cpp)
set_target_properties(kfb_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY "${KFB_PYTHON_DIR}/kernelfeedback")
target_include_directories(kfb_python PRIVATE src)
target_link_libraries(kfb_python PRIVATE kfb_cli_core)
if(CMAKE_CXX_COMPILER_ID MATCHES "GNU|Clang")
  target_compile_options(kfb_python PRIVATE -Wall -Wextra)
endif()
if(KFB_UNITY_BUILD)
  set_target_properties(kfb_python PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 4)
endif()

# The pure-Python part, copied beside the extension so that the build tree imports as installed.
set(_kfb_python_files __init__.py _core.pyi py.typed estimator.py)
foreach(_file IN LISTS _kfb_python_files)
  configure_file(kernelfeedback/${_file} "${KFB_PYTHON_DIR}/kernelfeedback/${_file}" COPYONLY)
endforeach()

if(KFB_INSTALL)
  # The interpreter's own site directory (on Debian /usr/local/lib/python3.X/dist-packages), as
  # a path below CMAKE_INSTALL_PREFIX so that `cmake --install build --prefix P` puts the module
  # below P; for a prefix the interpreter does not search, lib/python3.X/site-packages.
  execute_process(COMMAND "${Python3_EXECUTABLE}" -c "import sysconfig; print(sysconfig.get_path('platlib'))"
                  OUTPUT_VARIABLE _kfb_site OUTPUT_STRIP_TRAILING_WHITESPACE)
  cmake_path(IS_PREFIX CMAKE_INSTALL_PREFIX "${_kfb_site}" NORMALIZE _kfb_below_prefix)
  if(_kfb_below_prefix)
    cmake_path(RELATIVE_PATH _kfb_site BASE_DIRECTORY "${CMAKE_INSTALL_PREFIX}")
  else()
    set(_kfb_site "${CMAKE_INSTALL_LIBDIR}/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
  endif()
  set(KFB_PYTHON_INSTALL_DIR "${_kfb_site}" CACHE STRING
      "Where `cmake --install` puts kernelfeedback (relative: below CMAKE_INSTALL_PREFIX)")
  install(TARGETS kfb_python LIBRARY DESTINATION "${KFB_PYTHON_INSTALL_DIR}/kernelfeedback"
          COMPONENT python)
  list(TRANSFORM _kfb_python_files PREPEND kernelfeedback/)
  install(FILES ${_kfb_python_files} DESTINATION "${KFB_PYTHON_INSTALL_DIR}/kernelfeedback"
          COMPONENT python)
endif()

if(KFB_BUILD_TESTS AND TARGET kfb_cli)
  # One ctest per test file (python.<file>), run by pytest with the module of this build tree;
  # the tests compare with the kfb program (KFB_CLI).
  file(GLOB _kfb_python_tests CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py")
  foreach(_test IN LISTS _kfb_python_tests)
    get_filename_component(_name "${_test}" NAME_WE)
    string(REGEX REPLACE "^test_" "" _name "${_name}")
    add_test(NAME python.${_name}
             COMMAND "${Python3_EXECUTABLE}" -m pytest -q -p no:cacheprovider "${_test}"
             WORKING_DIRECTORY "${CMAKE_CURRENT_SOURCE_DIR}/tests")
    set_tests_properties(python.${_name} PROPERTIES LABELS python
      ENVIRONMENT "PYTHONPATH=${KFB_PYTHON_DIR};KFB_CLI=$<TARGET_FILE:kfb_cli>;OMP_NUM_THREADS=1;PYTHONDONTWRITEBYTECODE=1;KFB_BUILD_DIR=${PROJECT_BINARY_DIR};KFB_PYTHON_INSTALL_DIR=${KFB_PYTHON_INSTALL_DIR};CMAKE_COMMAND=${CMAKE_COMMAND}")
  endforeach()
endif()
