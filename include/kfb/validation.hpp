// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_VALIDATION_HPP_
#define KFB_VALIDATION_HPP_

#include <cmath>
#include <limits>
#include <sstream>
#include <string>

#include <Eigen/Core>

#include "kfb/errors.hpp"

/// \file
/// \brief Range checks that throw `kfb::InvalidArgument` with a message naming the parameter.

namespace kfb {
namespace internal {

template <typename T>
std::string formatValue(const T& value) {
  std::ostringstream os;
  os.precision(17);
  os << value;
  return os.str();
}

/// Throws "<name> = <value> is out of range: expected <expected>".
template <typename T>
[[noreturn]] void throwOutOfRange(const std::string& name,
                                  const T& value,
                                  const std::string& expected) {
  throw InvalidArgument(name + " = " + formatValue(value) + " is out of range: expected " +
                        expected);
}

}  // namespace internal

/// \brief Requires a finite value.
template <typename Scalar>
void requireFinite(const std::string& name, Scalar value) {
  using std::isfinite;
  if (!isfinite(value)) internal::throwOutOfRange(name, value, "a finite number");
}

/// \brief Requires a finite value > 0.
template <typename Scalar>
void requirePositive(const std::string& name, Scalar value) {
  using std::isfinite;
  if (!isfinite(value) || !(value > Scalar(0)))
    internal::throwOutOfRange(name, value, "a finite number > 0");
}

/// \brief Requires a finite value >= 0.
template <typename Scalar>
void requireNonNegative(const std::string& name, Scalar value) {
  using std::isfinite;
  if (!isfinite(value) || !(value >= Scalar(0)))
    internal::throwOutOfRange(name, value, "a finite number >= 0");
}

/// \brief Requires every entry of a vector or matrix to be finite.
template <typename Derived>
void requireAllFinite(const std::string& name, const Eigen::DenseBase<Derived>& m) {
  if (!m.allFinite()) throw InvalidArgument(name + " contains NaN or Inf entries");
}

/// Largest admitted exponent β·sup C of an exponential penalty e^{βC} (paper eq. 4): its Hessian
/// grows like β² e^{βC}, which must stay far from overflow (e^300 ≈ 2·10^130).
inline constexpr double kMaxPenaltyExponent = 300.0;

/// \brief Requires a penalty exponent β·sup C ≤ kMaxPenaltyExponent; `name` names the product
/// (e.g. "obstacle.beta * obstacle.radius^2").
template <typename Scalar>
void requirePenaltyExponent(const std::string& name, Scalar exponent) {
  if (!(exponent <= Scalar(kMaxPenaltyExponent)))
    internal::throwOutOfRange(name, exponent,
                              "at most " + internal::formatValue(kMaxPenaltyExponent) +
                                  " (the penalty e^(beta*C) would overflow)");
}

namespace internal {
/// \brief Requires a (dense) matrix symmetric up to rounding (1000 ε relative to its largest
/// entry).
template <typename Matrix>
void requireSymmetric(const std::string& name, const Matrix& m) {
  using Scalar = typename Matrix::Scalar;
  const Scalar scale = m.cwiseAbs().maxCoeff();
  if ((m - m.transpose()).cwiseAbs().maxCoeff() >
      Scalar(1e3) * std::numeric_limits<Scalar>::epsilon() * scale)
    throw InvalidArgument(name + " must be symmetric");
}
}  // namespace internal

/// \brief Requires a vector of the given length.
template <typename Derived>
void requireSize(const std::string& name, const Eigen::EigenBase<Derived>& v, Eigen::Index size) {
  if (v.size() != size)
    throw InvalidArgument(name + " has length " + std::to_string(v.size()) + ", expected " +
                          std::to_string(size));
}

/// \brief Requires `value` (> 0) to be a whole multiple of `step` (an output grid's step, named
/// `step_name` in the message); returns the multiple.
inline Eigen::Index requireMultipleOf(const std::string& name,
                                      double value,
                                      const std::string& step_name,
                                      double step) {
  requirePositive(name, value);
  const double ratio = value / step;
  if (std::abs(ratio - std::round(ratio)) > 1e-9 * ratio || std::round(ratio) < 1)
    throw InvalidArgument(name + " = " + internal::formatValue(value) +
                          " must be a positive multiple of " + step_name + " " +
                          internal::formatValue(step));
  return static_cast<Eigen::Index>(std::llround(ratio));
}

}  // namespace kfb

#endif  // KFB_VALIDATION_HPP_
