// SPDX-License-Identifier: BSD-3-Clause
#include "training.hpp"

#include <iostream>
#include <sstream>

#include "kfb/errors.hpp"

namespace kfb::cli {

using json = nlohmann::json;

StageSpecTpl<double> linearStage(const PipelineConfig& p) {
  StageSpecTpl<double> spec;
  spec.name = "stage 1";
  spec.kernel = KernelType::kLinear;
  spec.vkoga.max_centers = p.linear_centers;
  spec.vkoga.threads = p.threads;
  return spec;
}

StageSpecTpl<double> residualStage(const PipelineConfig& p,
                                   Eigen::Index state_dim,
                                   const Eigen::MatrixXd& control_map) {
  StageSpecTpl<double> spec;
  spec.name = "stage 2";
  spec.kernel = KernelType::kLinearGaussian;
  spec.gamma_grid = p.gamma_grid;
  spec.folds = p.folds;
  spec.vkoga.max_centers = p.centers;
  spec.vkoga.threads = p.threads;
  spec.vkoga.regularization = p.regularization;
  spec.vkoga.noise_reference = p.noise_reference;
  if (p.select_on == "control") spec.vkoga.output_weights = control_map;
  if (p.velocity_scale != 1) {
    Eigen::VectorXd diagonal = Eigen::VectorXd::Ones(state_dim);  // on x = [q; q̇]
    diagonal.tail(state_dim - state_dim / 2).setConstant(p.velocity_scale);
    spec.input_map = diagonal.asDiagonal();
  }
  return spec;
}

MultiStageTrainerTpl<double>::Progress progressOn(ProgressLine& line) {
  return [&line](const std::string& activity, Eigen::Index done, Eigen::Index total) {
    line.update(activity, done, total);
  };
}

std::string stageWarning(const StageReportTpl<double>& report) {
  const VkogaResultTpl<double>& fit = report.fit;
  if (!(fit.center_error > 1e-6 * report.max_residual_before)) return {};
  std::ostringstream out;
  out.precision(3);
  out << report.spec.name << ": the fitted expansion misses its own centres by up to "
      << fit.center_error << " (the residual it fits was up to " << report.max_residual_before
      << "): nearly dependent centres made its coefficients huge (max |alpha| "
      << fit.expansion.coefficients().cwiseAbs().maxCoeff()
      << ") and their sum cancel; fewer centres, or the p rule (kfb fit --rule p), avoid that";
  return out.str();
}

void warnAboutStage(const json& stage) {
  if (stage.contains("warning"))
    std::cerr << "kfb: warning: " << stage["warning"].get<std::string>() << "\n";
}

json stageJson(const StageReportTpl<double>& report, const SampleSetTpl<double>& samples) {
  const VkogaResultTpl<double>& fit = report.fit;
  json out = {{"kernel", fit.expansion.kernel().describe()},
              {"centers", fit.expansion.numCenters()},
              {"trajectories", samples.numTrajectoriesAmong(fit.centers)},
              {"max_residual_before", report.max_residual_before},
              {"max_residual", fit.max_residual},
              {"max_power", fit.max_power},
              {"center_error", fit.center_error},
              {"stop", toString(fit.stop)},
              {"stop_message", fit.message},
              {"rejected_points", fit.rejected_points},
              {"memory_bytes", fit.memory_bytes},
              {"seconds", fit.seconds}};
  if (const auto& map = fit.expansion.inputMap(); map.size()) {
    out["input_map"] =
        fit.expansion.hasDiagonalInputMap()
            ? json{{"diagonal", std::vector<double>(map.diagonal().begin(), map.diagonal().end())}}
            : json{{"rows", map.rows()}, {"cols", map.cols()}};
  }
  if (const std::string warning = stageWarning(report); !warning.empty()) out["warning"] = warning;
  return out;
}

json crossValidationJson(const StageReportTpl<double>& report) {
  if (!report.cross_validation)
    throw InvalidArgument(report.spec.name + ": its gamma was not cross-validated");
  const auto& curve = *report.cross_validation;
  return {{"folds", report.spec.folds},
          {"gammas", curve.gammas},
          {"rms_error", curve.rms_error},
          {"max_error", curve.max_error},
          {"mean_centers", curve.mean_centers},
          {"best_gamma", curve.bestGamma()},
          {"seconds", curve.seconds}};
}

}  // namespace kfb::cli
