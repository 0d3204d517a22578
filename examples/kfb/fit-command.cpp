// SPDX-License-Identifier: BSD-3-Clause
#include "fit-command.hpp"

#include <chrono>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/kernels/gamma-cross-validation.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/kernels/vkoga.hpp"
#include "progress-line.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;

void writeHistoryCsv(const std::string& path, const VkogaResult& fit) {
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        out.precision(17);
        out << "step,index,max_residual,max_power,selected_power\n";
        for (std::size_t k = 0; k < fit.history.size(); ++k) {
          const auto& h = fit.history[k];
          out << k + 1 << "," << h.index << "," << h.max_residual << "," << h.max_power << ","
              << h.selected_power << "\n";
        }
      },
      false);
}

}  // namespace

json runFit(const FitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.out.empty()) throw InvalidArgument("--out is required");
  const KernelType type = kernelTypeFromString(options.kernel);
  VkogaOptions vkoga;
  vkoga.rule = selectionRuleFromString(options.rule);
  vkoga.max_centers = options.max_centers;
  vkoga.residual_tol = options.tol;
  vkoga.power_tol = options.power_tol;
  vkoga.regularization = options.regularization;
  vkoga.threads = options.threads;
  vkoga.validate();
  if (type == KernelType::kLinear && !options.gamma_cv.empty())
    throw InvalidArgument("--gamma-cv: the linear kernel has no gamma");

  const SampleSet samples = loadSampleSetAuto(options.data);
  if (samples.size() == 0) throw InvalidArgument("--data '" + options.data + "' has no samples");
  MultiStageSurrogate surrogate(samples.inputDim(), samples.outputDim());
  if (!options.base.empty()) {
    surrogate = loadSurrogate(options.base);
    if (surrogate.inputDim() != samples.inputDim() || surrogate.outputDim() != samples.outputDim())
      throw InvalidArgument("--base surrogate maps R^" + std::to_string(surrogate.inputDim()) +
                            " -> R^" + std::to_string(surrogate.outputDim()) + " but --data has " +
                            std::to_string(samples.inputDim()) + " -> " +
                            std::to_string(samples.outputDim()));
  }
  const Eigen::MatrixXd target = surrogate.residual(samples.x, samples.y);

  json out;
  double gamma = type == KernelType::kLinear ? 0.0 : options.gamma;
  if (!options.gamma_cv.empty()) {
    ProgressLine progress("cross-validating gamma");
    const GammaCrossValidation cv(vkoga, options.folds);
    const auto result =
        cv.run(type, options.gamma_cv, samples.x, target, samples.trajectory,
               [&](Eigen::Index done, Eigen::Index all) { progress.update(done, all); });
    gamma = result.bestGamma();
    out["cross_validation"] = {{"folds", options.folds},
                               {"gammas", result.gammas},
                               {"rms_error", result.rms_error},
                               {"max_error", result.max_error},
                               {"mean_centers", result.mean_centers},
                               {"best_gamma", gamma},
                               {"seconds", result.seconds}};
  }
  const Kernel kernel = Kernel::make(type, gamma);

  ProgressLine progress("VKOGA " + kernel.describe());
  vkoga.progress = [&](Eigen::Index done, Eigen::Index all) { progress.update(done, all); };
  const VkogaResult fit = Vkoga(vkoga).fit(kernel, samples.x, target);
  surrogate.addStage(fit.expansion);
  saveSurrogate(surrogate, options.out);
  if (!options.history_csv.empty()) writeHistoryCsv(options.history_csv, fit);

  out["kernel"] = toString(type);
  out["gamma"] = gamma;
  out["centers"] = fit.expansion.numCenters();
  out["trajectories"] = samples.numTrajectoriesAmong(fit.centers);
  out["samples"] = samples.size();
  out["max_residual"] = fit.max_residual;
  out["max_residual_before"] = target.rowwise().norm().maxCoeff();
  out["max_power"] = fit.max_power;
  out["stop"] = toString(fit.stop);
  out["stop_message"] = fit.message;
  out["rejected_points"] = fit.rejected_points;
  out["memory_bytes"] = fit.memory_bytes;
  out["fit_seconds"] = fit.seconds;
  out["stages"] = surrogate.numStages();
  out["surrogate"] = options.out;
  out["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace kfb::cli
