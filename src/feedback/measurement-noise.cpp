// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/feedback/measurement-noise.hpp"

#include <algorithm>
#include <cmath>

#include "kfb/split-mix64.hpp"
#include "kfb/validation.hpp"

namespace kfb {

Measurement heldGaussianNoise(
    int state_dim, double sigma, double hold, double horizon, std::uint64_t seed) {
  if (state_dim < 1) internal::throwOutOfRange("noise: state_dim", state_dim, "an integer >= 1");
  requireNonNegative("noise: sigma", sigma);
  requirePositive("noise: hold", hold);
  requireNonNegative("noise: horizon", horizon);
  const double intervals = std::floor(horizon / hold) + 1;
  if (intervals * state_dim > 1e9)
    throw InvalidArgument("noise: horizon / hold = " + internal::formatValue(horizon / hold) +
                          " needs more than 1e9 samples; expected a longer hold");
  Eigen::MatrixXd samples(state_dim, static_cast<Eigen::Index>(intervals));
  SplitMix64 random(seed);
  for (Eigen::Index k = 0; k < samples.cols(); ++k)
    for (int i = 0; i < state_dim; ++i) samples(i, k) = sigma * random.normal();
  return [samples = std::move(samples), hold](double t, const Eigen::Ref<const Eigen::VectorXd>& x,
                                              Eigen::Ref<Eigen::VectorXd> measured) {
    const auto last = samples.cols() - 1;
    const auto k =
        std::clamp<Eigen::Index>(static_cast<Eigen::Index>(std::floor(t / hold)), 0, last);
    measured = x + samples.col(k);
  };
}

std::vector<double> heldNoiseBreakpoints(double hold, double horizon) {
  requirePositive("noise: hold", hold);
  requireNonNegative("noise: horizon", horizon);
  if (horizon / hold > 1e8)
    throw InvalidArgument("noise: horizon / hold = " + internal::formatValue(horizon / hold) +
                          " breakpoints are too many; expected a longer hold");
  std::vector<double> times;
  for (long k = 1; k * hold < horizon; ++k) times.push_back(k * hold);
  return times;
}

}  // namespace kfb
