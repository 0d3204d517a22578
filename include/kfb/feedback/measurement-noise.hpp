// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_MEASUREMENT_NOISE_HPP_
#define KFB_FEEDBACK_MEASUREMENT_NOISE_HPP_

#include <cstdint>
#include <vector>

#include "kfb/feedback/closed-loop.hpp"

namespace kfb {

/// \brief State-measurement noise for ClosedLoopSimulator::simulate: the controller sees
/// x + ν(t), ν ~ N(0, σ² I) drawn anew at t = 0, h, 2h, … and held in between (a sampled sensor
/// with period h). Held noise keeps the right-hand side a deterministic function of (t, x), which
/// the adaptive integrator needs; fresh noise on every call would make its error control chase
/// the noise.
///
/// For exact results put heldNoiseBreakpoints() into ClosedLoopOptions::breakpoints (the error
/// control otherwise meets a small jump of the control every h). The samples for [0, horizon] are
/// drawn up front from SplitMix64(seed), so a seed gives the same noise on every platform; times
/// beyond the horizon hold the last sample. \throws InvalidArgument naming the argument (state_dim
/// < 1, σ < 0, h ≤ 0, horizon < 0).
Measurement heldGaussianNoise(
    int state_dim, double sigma, double hold, double horizon, std::uint64_t seed);

/// \brief The sample times h, 2h, … < horizon, for ClosedLoopOptions::breakpoints.
std::vector<double> heldNoiseBreakpoints(double hold, double horizon);

}  // namespace kfb

#endif  // KFB_FEEDBACK_MEASUREMENT_NOISE_HPP_
