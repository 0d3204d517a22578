# SPDX-License-Identifier: BSD-3-Clause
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
kfb_add_example(reduced-feedback)

# Bring your own model: the chain writes itself as a Matrix Market directory for kfb (the e2e
# test CustomModel takes it through kfb data → train → closed-loop).
add_executable(kfb-example-custom-model custom-model/mass-spring-chain.cpp)
target_link_libraries(kfb-example-custom-model PRIVATE KernelFeedback::kfb)
set_target_properties(kfb-example-custom-model PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${PROJECT_BINARY_DIR}/bin")
if(KFB_BUILD_TESTS)
  add_test(NAME example.custom-model COMMAND kfb-example-custom-model chain-model
           WORKING_DIRECTORY "${PROJECT_BINARY_DIR}")
  set_tests_properties(example.custom-model PROPERTIES LABELS example)
endif()

# Python (python/): the paper's Figure 3 with matplotlib, and kfb side by side with scipy's
# solvers (and the VKOGA package if installed); the second fails if a pair disagrees.
if(KFB_BUILD_TESTS AND TARGET kfb_python)
  set(_kfb_python_example_dir "${PROJECT_BINARY_DIR}/examples/python")
  file(MAKE_DIRECTORY "${_kfb_python_example_dir}")
  add_test(NAME example.python-figure3
           COMMAND sh -c "rm -f fig3-python.png && \"$0\" \"$1\" && test -s fig3-python.png"
                   "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/python/figure3.py"
           WORKING_DIRECTORY "${_kfb_python_example_dir}")
  add_test(NAME example.python-versus-scipy
           COMMAND "${Python3_EXECUTABLE}" "${CMAKE_CURRENT_SOURCE_DIR}/python/versus-scipy.py"
                   --tol 1e-3
           WORKING_DIRECTORY "${_kfb_python_example_dir}")
  set_tests_properties(example.python-figure3 example.python-versus-scipy PROPERTIES
    LABELS "example;python"
    ENVIRONMENT "PYTHONPATH=${KFB_PYTHON_DIR};PYTHONDONTWRITEBYTECODE=1;MPLBACKEND=Agg")
endif()
