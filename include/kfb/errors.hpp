// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_ERRORS_HPP_
#define KFB_ERRORS_HPP_

#include <stdexcept>
#include <string>

namespace kfb {

/// \brief Bad input handed in by the user: a parameter out of range, a dimension mismatch, a
/// non-finite value. The message names the parameter and the expected range.
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// \brief A numerical method failed (a singular matrix, an iteration that did not converge).
/// The message carries the diagnostics (iterations, residuals) needed to understand why.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief A file could not be read or written, or its content is malformed.
class FileError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// \brief Work stopped on request (a signal, through OpenLoopCheckpoint::stopRequested) before
/// it finished. What was finished is saved; the message says how much.
class Interrupted : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace kfb

#endif  // KFB_ERRORS_HPP_
