// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_FORCE_PULSES_HPP_
#define KFB_FEEDBACK_FORCE_PULSES_HPP_

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/feedback/closed-loop.hpp"

namespace kfb {

/// \brief A rectangular pulse: the force w (one entry per control input, e.g. the gripper's
/// (w_x, w_y)) acts during [start, start + duration).
struct ForcePulse {
  double start = 0;     ///< ≥ 0
  double duration = 0;  ///< > 0
  Eigen::VectorXd force;
};

/// \brief The disturbance d(t) = D Σ_k w_k(t) of a sum of pulses entering where the control does
/// (through D: a push on the gripper), for ClosedLoopSimulator::simulate. Overlapping pulses add.
/// \param[in] d the input matrix D (N × m) of the plant
/// \param[in] pulses the pulses (start, duration, force of size m)
/// \throws InvalidArgument naming the pulse and field (negative start, duration ≤ 0, a force of
/// the wrong length or not finite).
/// Put pulseEdges() into ClosedLoopOptions::breakpoints: an adaptive step can otherwise miss a
/// pulse entirely.
Disturbance forcePulses(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& d,
                        const std::vector<ForcePulse>& pulses);

/// \brief The start and end times of the pulses, for ClosedLoopOptions::breakpoints.
std::vector<double> pulseEdges(const std::vector<ForcePulse>& pulses);

}  // namespace kfb

#endif  // KFB_FEEDBACK_FORCE_PULSES_HPP_
