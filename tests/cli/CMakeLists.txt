# SPDX-License-Identifier: BSD-3-Clause
# End-to-end tests of the kfb binary: exit codes, messages, JSON output.
add_executable(kfb-cli-test kfb-cli_test.cpp)
target_link_libraries(kfb-cli-test PRIVATE KernelFeedback::kfb kfb_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(kfb-cli-test PRIVATE KFB_CLI_PATH="$<TARGET_FILE:kfb_cli>")
add_dependencies(kfb-cli-test kfb_cli)
gtest_discover_tests(kfb-cli-test TEST_PREFIX "cli." DISCOVERY_MODE PRE_TEST
                     PROPERTIES LABELS cli)
