// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/start-shorthand.hpp"

#include <string>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/validation.hpp"

namespace kfb {

Eigen::VectorXd StartShorthand::apply(const StartSpec& start, Eigen::Index n) const {
  static const char* const names[4] = {"start dx", "start dy", "start vx", "start vy"};
  const std::array<double, 4> values = start.array();
  Eigen::VectorXd x = Eigen::VectorXd::Zero(n);
  for (std::size_t k = 0; k < 4; ++k) {
    requireFinite(names[k], values[k]);
    const std::vector<double>& w = weights[k];
    if (!w.empty() && w.size() != entries[k].size())
      throw InvalidArgument("start shorthand: " + std::to_string(w.size()) + " weights for " +
                            std::to_string(entries[k].size()) + " entries of " + names[k]);
    for (std::size_t j = 0; j < entries[k].size(); ++j) {
      const int i = entries[k][j];
      if (i < 0 || i >= n)
        throw InvalidArgument("start shorthand: state entry " + std::to_string(i) +
                              " outside [0, " + std::to_string(n) + ")");
      x(i) = w.empty() ? values[k] : w[j] * values[k];
    }
  }
  return x;
}

Eigen::VectorXd StartShorthand::atRest(const Eigen::VectorXd& x) const {
  Eigen::VectorXd rest = x;
  for (std::size_t k = 2; k < 4; ++k)
    for (const int i : entries[k]) {
      if (i < 0 || i >= x.size())
        throw InvalidArgument("start shorthand: state entry " + std::to_string(i) +
                              " outside [0, " + std::to_string(x.size()) + ")");
      rest(i) = 0;
    }
  return rest;
}

StartShorthand gstStartShorthand(const GstModelTpl<double>& model) {
  StartShorthand s;
  const int nq = model.numReducedDofs();
  for (int k = 0; k < nq; k += 2) {
    s.entries[0].push_back(k);
    s.entries[1].push_back(k + 1);
    s.entries[2].push_back(nq + k);
    s.entries[3].push_back(nq + k + 1);
  }
  return s;
}

}  // namespace kfb
