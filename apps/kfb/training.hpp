// SPDX-License-Identifier: BSD-3-Clause
// The paper's two training stages from a config, and the JSON of a trained stage, for every
// command that trains (fit, train, reproduce, robustness).
#ifndef KFB_CLI_TRAINING_HPP_
#define KFB_CLI_TRAINING_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/data/sample-set.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "progress-line.hpp"

namespace kfb::cli {

/// Stage 1: the linear kernel on the LQR-stage samples (pipeline.vkoga.linear_centers).
StageSpecTpl<double> linearStage(const PipelineConfig& p);
/// Stage 2: the linear×Gaussian kernel on the residual of the obstacle samples, γ by
/// cross-validation over pipeline.vkoga.gamma_grid (centers, folds); with select_on = control
/// the greedy step weighs the residual by `control_map` (M = −½R⁻¹DᵀE⁻ᵀ, m × N; empty
/// otherwise); with
/// velocity_scale ≠ 1 the stage has the input map diag(I, velocity_scale·I) on x = [q; q̇].
StageSpecTpl<double> residualStage(const PipelineConfig& p,
                                   Eigen::Index state_dim,
                                   const Eigen::MatrixXd& control_map);
/// The trainer's progress on a progress line: one label per activity.
MultiStageTrainerTpl<double>::Progress progressOn(ProgressLine& line);
/// A trained stage: kernel, centres, the trajectories they come from, residuals, stop reason,
/// and `warning` where stageWarning has one.
nlohmann::json stageJson(const StageReportTpl<double>& report, const SampleSetTpl<double>& samples);
/// Empty, or why the stage's result is not to be trusted: its expansion misses its own centres
/// (VkogaResult::center_error) by more than 1e-6 of the scale of its target (the max residual
/// before the stage) — nearly dependent centres made the coefficients huge and their sum cancel.
std::string stageWarning(const StageReportTpl<double>& report);
/// Writes "kfb: warning: …" on stderr for a stage (or aggregation) JSON that carries a warning.
void warnAboutStage(const nlohmann::json& stage);
/// The cross-validation curve of a stage whose γ was chosen on a grid.
nlohmann::json crossValidationJson(const StageReportTpl<double>& report);

}  // namespace kfb::cli

#endif  // KFB_CLI_TRAINING_HPP_
