# SPDX-License-Identifier: BSD-3-Clause
# The pipeline end to end through the kfb binary (label e2e; about a minute on two cores).
add_executable(kfb-e2e-test reproduce_test.cpp)
target_link_libraries(kfb-e2e-test PRIVATE kfb_test_support nlohmann_json::nlohmann_json)
target_compile_features(kfb-e2e-test PRIVATE cxx_std_17)
target_compile_definitions(kfb-e2e-test PRIVATE KFB_CLI_PATH="$<TARGET_FILE:kfb_cli>")
add_dependencies(kfb-e2e-test kfb_cli)
gtest_discover_tests(kfb-e2e-test TEST_PREFIX "e2e." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS e2e TIMEOUT 600)

# A system that is not the GST (examples/custom-model) through kfb data → train → closed-loop.
if(TARGET kfb-example-custom-model)
  add_executable(kfb-e2e-custom-model custom-model_test.cpp)
  target_link_libraries(kfb-e2e-custom-model PRIVATE kfb_test_support nlohmann_json::nlohmann_json)
  target_compile_features(kfb-e2e-custom-model PRIVATE cxx_std_17)
  target_compile_definitions(kfb-e2e-custom-model PRIVATE KFB_CLI_PATH="$<TARGET_FILE:kfb_cli>"
                             KFB_EXAMPLE_CUSTOM_MODEL="$<TARGET_FILE:kfb-example-custom-model>")
  add_dependencies(kfb-e2e-custom-model kfb_cli kfb-example-custom-model)
  gtest_discover_tests(kfb-e2e-custom-model TEST_PREFIX "e2e." DISCOVERY_MODE PRE_TEST
                       PROPERTIES LABELS e2e TIMEOUT 300)
endif()
