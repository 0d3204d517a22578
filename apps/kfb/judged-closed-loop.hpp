// SPDX-License-Identifier: BSD-3-Clause
// One closed loop judged against the open-loop optimum from the same start: the verdict rows of
// kfb robustness and kfb coverage.
#ifndef KFB_CLI_JUDGED_CLOSED_LOOP_HPP_
#define KFB_CLI_JUDGED_CLOSED_LOOP_HPP_

#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "kfb/data/open-loop-batch.hpp"
#include "kfb/feedback/closed-loop-verdict.hpp"
#include "kfb/feedback/closed-loop.hpp"

namespace kfb::cli {

/// \brief The verdict row of a simulated loop `cl` from x0 against the optimum from the same
/// start (the fields of judgedClosedLoop(), which simulates the loop itself).
nlohmann::json judgedLoop(const Eigen::VectorXd& x0,
                          const OpenLoopRecord& optimum,
                          const ClosedLoopResult& cl,
                          const ClosedLoopVerdictRuleTpl<double>& rule);

/// \brief Simulates `law` on `ocp` from x0 and judges it against the optimum `optimum` from the
/// same start: final_state_ratio, penetration (max(C, 0)), cost, cost_ratio (null without a
/// converged optimum), reached, penetration_ok, cost_ok, success, seconds. The cost is judged
/// only with a converged optimum and a finite rule.cost_factor. A loop CVODE gives up on is a
/// failure with its message. `push` and `noise` perturb the loop (empty: none); `states`, if not
/// null, receives the loop's states on its output grid (N × K; empty if it failed).
nlohmann::json judgedClosedLoop(const DescriptorOcpTpl<double>& ocp,
                                const Eigen::VectorXd& x0,
                                const OpenLoopRecord& optimum,
                                const FeedbackLaw& law,
                                const ClosedLoopOptions& settings,
                                const ClosedLoopVerdictRuleTpl<double>& rule,
                                const Disturbance& push = {},
                                const Measurement& noise = {},
                                Eigen::MatrixXd* states = nullptr);

/// The median of `v` (NaN if empty).
double median(std::vector<double> v);
/// The q-quantile of `v` (nearest rank; NaN if empty).
double quantile(std::vector<double> v, double q);
/// `v` as JSON, null if it is not finite.
nlohmann::json nullIfNaN(double v);

}  // namespace kfb::cli

#endif  // KFB_CLI_JUDGED_CLOSED_LOOP_HPP_
