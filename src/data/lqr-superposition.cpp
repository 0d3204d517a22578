// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/lqr-superposition.hpp"

#include <array>
#include <chrono>
#include <cmath>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/validation.hpp"

namespace kfb {

SampleSetTpl<double> lqrSuperposedSamples(const GstModelTpl<double>& model,
                                          OpenLoopOptionsTpl<double> options,
                                          const std::vector<StartSpec>& starts,
                                          double sample_step,
                                          double sample_until,
                                          std::vector<OpenLoopRecord>* basis) {
  return lqrSuperposedSamples(makeGstOcp(model), gstStartShorthand(model), std::move(options),
                              starts, sample_step, sample_until, basis);
}

SampleSetTpl<double> lqrSuperposedSamples(const DescriptorOcpTpl<double>& ocp,
                                          const StartShorthand& shorthand,
                                          OpenLoopOptionsTpl<double> options,
                                          const std::vector<StartSpec>& starts,
                                          double sample_step,
                                          double sample_until,
                                          std::vector<OpenLoopRecord>* basis) {
  const Eigen::Index n = ocp.stateDim();
  requireNonNegative("lqr.sample_until", sample_until);
  options.with_obstacle = false;
  const Eigen::Index stride =
      requireMultipleOf("lqr.sample_step", sample_step, "the output step", options.output_step);
  const OpenLoopSolverTpl<double> solver(ocp, options);
  const std::array<StartSpec, 4> units = {{{1, 0, 0, 0}, {0, 1, 0, 0}, {0, 0, 1, 0}, {0, 0, 0, 1}}};
  std::array<Eigen::MatrixXd, 4> x, p;
  Eigen::VectorXd t;
  for (std::size_t i = 0; i < 4; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    const auto r = solver.solve(shorthand.apply(units[i], n));
    if (!r.converged())
      throw NumericalError("LQR stage: the obstacle-free solve from unit start " +
                           std::to_string(i + 1) + " failed: " + r.message);
    x[i] = r.x;
    p[i] = r.p;
    t = r.t;
    if (basis)
      basis->push_back(
          {units[i], true, toString(r.status), r.message, r.cost, r.max_penetration,
           std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 0});
  }
  Eigen::Index count = 0;
  while (count * stride < t.size() && t(count * stride) <= sample_until + 1e-9) ++count;
  Eigen::VectorXd ts(count);
  for (Eigen::Index k = 0; k < count; ++k) ts(k) = t(k * stride);
  std::vector<SampleSetTpl<double>> parts(starts.size());
  Eigen::MatrixXd xs(count, n), ps(count, n);
  for (std::size_t j = 0; j < starts.size(); ++j) {
    const auto c = starts[j].array();
    xs.setZero();
    ps.setZero();
    for (std::size_t i = 0; i < 4; ++i)
      for (Eigen::Index k = 0; k < count; ++k) {
        xs.row(k) += c[i] * x[i].col(k * stride).transpose();
        ps.row(k) += c[i] * p[i].col(k * stride).transpose();
      }
    parts[j] = SampleSetTpl<double>::empty(n, n);
    parts[j].appendTrajectory(static_cast<long long>(j), ts, xs, ps);
  }
  return SampleSetTpl<double>::concatenate(parts, n, n);
}

}  // namespace kfb
