// SPDX-License-Identifier: BSD-3-Clause
#include "fit-command.hpp"

#include <chrono>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/io/csv-writer.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "progress-line.hpp"
#include "training.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;

void writeHistoryCsv(const std::string& path, const VkogaResult& fit) {
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        CsvWriter csv(out);
        csv.field("step").field("index").field("max_residual").field("max_power");
        csv.field("selected_power").endRow();
        for (std::size_t k = 0; k < fit.history.size(); ++k) {
          const auto& h = fit.history[k];
          csv.field(k + 1).field(h.index).field(h.max_residual).field(h.max_power);
          csv.field(h.selected_power).endRow();
        }
        csv.flush();
      },
      false);
}

}  // namespace

json runFit(const FitOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (options.out.empty()) throw InvalidArgument("--out is required");
  StageSpecTpl<double> spec;
  spec.name = "kfb fit";
  spec.kernel = kernelTypeFromString(options.kernel);
  spec.vkoga.rule = selectionRuleFromString(options.rule);
  spec.vkoga.max_centers = options.max_centers;
  spec.vkoga.residual_tol = options.tol;
  spec.vkoga.power_tol = options.power_tol;
  spec.vkoga.regularization = options.regularization;
  spec.vkoga.threads = options.threads;
  spec.vkoga.validate();
  if (spec.kernel == KernelType::kLinear && !options.gamma_cv.empty())
    throw InvalidArgument("--gamma-cv: the linear kernel has no gamma");
  spec.gamma_grid = options.gamma_cv;
  spec.gamma = spec.kernel == KernelType::kLinear || !spec.gamma_grid.empty() ? 0.0 : options.gamma;
  spec.folds = options.folds;

  const SampleSet samples = loadSampleSetAuto(options.data);
  if (samples.size() == 0) throw InvalidArgument("--data '" + options.data + "' has no samples");
  MultiStageSurrogate base(samples.inputDim(), samples.outputDim());
  if (!options.base.empty()) {
    base = loadSurrogate(options.base);
    if (base.inputDim() != samples.inputDim() || base.outputDim() != samples.outputDim())
      throw InvalidArgument("--base surrogate maps R^" + std::to_string(base.inputDim()) +
                            " -> R^" + std::to_string(base.outputDim()) + " but --data has " +
                            std::to_string(samples.inputDim()) + " -> " +
                            std::to_string(samples.outputDim()));
  }
  MultiStageTrainer trainer(std::move(base));
  ProgressLine progress("kfb fit");
  const StageReport stage =
      trainer.addStage(spec, samples.x, samples.y, samples.trajectory, progressOn(progress));
  const MultiStageSurrogate& surrogate = trainer.surrogate();
  saveSurrogate(surrogate, options.out);
  const VkogaResult& fit = stage.fit;
  if (!options.history_csv.empty()) writeHistoryCsv(options.history_csv, fit);

  json out = stageJson(stage, samples);
  warnAboutStage(out);
  if (stage.cross_validation) out["cross_validation"] = crossValidationJson(stage);
  out["kernel"] = toString(spec.kernel);
  out["gamma"] = fit.expansion.kernel().gamma();
  out["samples"] = samples.size();
  out["fit_seconds"] = fit.seconds;
  out["stages"] = surrogate.numStages();
  out["surrogate"] = options.out;
  out["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace kfb::cli
