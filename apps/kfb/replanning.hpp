// SPDX-License-Identifier: BSD-3-Clause
// The surrogate law that replans where its data end, on a plant with the config's
// coverage.replanning settings: what kfb coverage, kfb closed-loop --replan and Python's
// replanning_closed_loop run (docs/coverage.md, "Acting on P: replanning").
#ifndef KFB_CLI_REPLANNING_HPP_
#define KFB_CLI_REPLANNING_HPP_

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/training/replanning-closed-loop.hpp"
#include "plant.hpp"

namespace kfb::cli {

class PlantReplanning {
 public:
  /// \param[in] law the surrogate's law (referenced: it must outlive this)
  /// \param[in] settings the loop's simulation options
  /// \param[in] loop_plant the plant the loop runs on if not `plant`, the model the controller
  ///   knows (a mismatched one: kfb robustness); with a reduction a full-order one (default:
  ///   the reduction's full-order plant), seen through the reduction's projection
  /// \throws InvalidArgument for a plant without start shorthand or a surrogate without stages
  PlantReplanning(const Config& config,
                  const Plant& plant,
                  const SurrogateFeedbackLaw& law,
                  const ClosedLoopOptions& settings = ClosedLoopOptions(),
                  const DescriptorOcpTpl<double>* loop_plant = nullptr);

  /// \brief The loop from x0, a state of the plant the loop runs on (full-order with a
  /// reduction: Plant::lift), thread-safe, perturbed by `disturbance` and `measurement` if
  /// given. \throws NumericalError when CVODE fails
  ReplannedLoop simulate(const Eigen::VectorXd& x0,
                         const Disturbance& disturbance = {},
                         const Measurement& measurement = {}) const;

  /// replanned_at, replans, trigger_power (null if NaN), plan_status (the last solve's; null:
  /// none), plan_seconds (of all solves).
  static nlohmann::json report(const ReplannedLoop& loop);

 private:
  const SurrogateFeedbackLaw& law_;
  const StartShorthand& shorthand_;
  ReplanningClosedLoop replanning_;
  PowerFunctionTpl<double> power_;
  Eigen::MatrixXd gain_;
};

}  // namespace kfb::cli

#endif  // KFB_CLI_REPLANNING_HPP_
