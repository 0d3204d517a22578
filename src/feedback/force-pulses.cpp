// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/feedback/force-pulses.hpp"

#include <string>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

namespace kfb {

Disturbance forcePulses(const Eigen::SparseMatrix<double, Eigen::ColMajor, int>& d,
                        const std::vector<ForcePulse>& pulses) {
  std::vector<std::pair<ForcePulse, Eigen::VectorXd>> applied;  // each pulse with D w
  for (std::size_t k = 0; k < pulses.size(); ++k) {
    const ForcePulse& p = pulses[k];
    const std::string name = "force pulse " + std::to_string(k);
    requireNonNegative(name + ": start", p.start);
    requirePositive(name + ": duration", p.duration);
    requireSize(name + ": force", p.force, d.cols());
    requireAllFinite(name + ": force", p.force);
    applied.emplace_back(p, d * p.force);
  }
  return [applied = std::move(applied)](double t, Eigen::Ref<Eigen::VectorXd> out) {
    for (const auto& [pulse, dw] : applied)
      if (t >= pulse.start && t < pulse.start + pulse.duration) out += dw;
  };
}

std::vector<double> pulseEdges(const std::vector<ForcePulse>& pulses) {
  std::vector<double> edges;
  for (const ForcePulse& p : pulses) {
    edges.push_back(p.start);
    edges.push_back(p.start + p.duration);
  }
  return edges;
}

}  // namespace kfb
