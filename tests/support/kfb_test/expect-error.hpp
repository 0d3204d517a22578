// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TEST_EXPECT_ERROR_HPP_
#define KFB_TEST_EXPECT_ERROR_HPP_

#include <exception>
#include <initializer_list>
#include <string>
#include <typeinfo>

#include <gtest/gtest.h>

namespace kfb_test {

/// Success iff `f()` throws exactly an `Error` (or a subclass) whose what() contains every one of
/// `parts`; otherwise a failure saying what happened instead (no throw, another type, which part
/// is missing from which message).
template <typename Error, typename F>
::testing::AssertionResult throwsWith(F&& f, std::initializer_list<const char*> parts) {
  try {
    f();
  } catch (const Error& e) {
    const std::string message = e.what();
    for (const char* part : parts)
      if (message.find(part) == std::string::npos)
        return ::testing::AssertionFailure()
               << "the message \"" << message << "\" does not contain \"" << part << "\"";
    return ::testing::AssertionSuccess() << "threw \"" << message << "\"";
  } catch (const std::exception& e) {
    return ::testing::AssertionFailure() << "threw " << typeid(e).name() << " (\"" << e.what()
                                         << "\") instead of " << typeid(Error).name();
  }
  return ::testing::AssertionFailure() << "did not throw";
}

}  // namespace kfb_test

#endif  // KFB_TEST_EXPECT_ERROR_HPP_
