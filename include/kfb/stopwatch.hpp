// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_STOPWATCH_HPP_
#define KFB_STOPWATCH_HPP_

#include <chrono>

namespace kfb::internal {

/// \brief Wall time since construction, for the time breakdowns the solvers report.
class Stopwatch {
 public:
  Stopwatch() : start_(std::chrono::steady_clock::now()) {}
  double seconds() const {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  }

 private:
  std::chrono::steady_clock::time_point start_;
};

}  // namespace kfb::internal

#endif  // KFB_STOPWATCH_HPP_
