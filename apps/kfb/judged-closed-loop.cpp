// SPDX-License-Identifier: BSD-3-Clause
#include "judged-closed-loop.hpp"

#include <algorithm>
#include <cmath>

#include "kfb/errors.hpp"

namespace kfb::cli {

nlohmann::json judgedLoop(const Eigen::VectorXd& x0,
                          const OpenLoopRecord& optimum,
                          const ClosedLoopResult& cl,
                          const ClosedLoopVerdictRuleTpl<double>& rule) {
  const Eigen::VectorXd x_final = cl.x.col(cl.x.cols() - 1);
  const auto verdict =
      optimum.converged && optimum.cost > 0
          ? judgeClosedLoop(x0, x_final, cl.max_penetration, optimum.max_penetration, cl.cost,
                            optimum.cost, rule)
          : judgeClosedLoop(x0, x_final, cl.max_penetration, optimum.max_penetration, rule);
  return {{"final_state_ratio", verdict.final_state_ratio},
          {"penetration", std::max(0.0, cl.max_penetration)},
          {"cost", cl.cost},
          {"cost_ratio", nullIfNaN(verdict.cost_ratio)},
          {"reached", verdict.reached},
          {"penetration_ok", verdict.penetration_ok},
          {"cost_ok", verdict.cost_ok},
          {"success", verdict.success()},
          {"seconds", cl.seconds}};
}

nlohmann::json judgedClosedLoop(const DescriptorOcpTpl<double>& ocp,
                                const Eigen::VectorXd& x0,
                                const OpenLoopRecord& optimum,
                                const FeedbackLaw& law,
                                const ClosedLoopOptions& settings,
                                const ClosedLoopVerdictRuleTpl<double>& rule,
                                const Disturbance& push,
                                const Measurement& noise,
                                Eigen::MatrixXd* states) {
  try {
    const ClosedLoopSimulator simulator(ocp, settings);
    const ClosedLoopResult cl = simulator.simulate(law, x0, push, noise);
    if (states) *states = cl.x;
    return judgedLoop(x0, optimum, cl, rule);
  } catch (const NumericalError& e) {  // CVODE gave up: the loop went unstable
    return {{"success", false}, {"message", e.what()}};
  }
}

double median(std::vector<double> v) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return std::nan("");
  std::sort(v.begin(), v.end());
  const auto rank = static_cast<std::size_t>(std::ceil(q * double(v.size())));
  return v[std::min(v.size() - 1, rank > 0 ? rank - 1 : 0)];
}

nlohmann::json nullIfNaN(double v) {
  return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json();
}

}  // namespace kfb::cli
