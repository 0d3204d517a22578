// SPDX-License-Identifier: BSD-3-Clause
#include "replanning.hpp"

#include <cmath>
#include <optional>
#include <utility>

#include "commands.hpp"
#include "judged-closed-loop.hpp"
#include "kfb/errors.hpp"
#include "kfb/ocp/lqr.hpp"
#include "pipeline.hpp"

namespace kfb::cli {
namespace {

const StartShorthand& shorthandOf(const Plant& plant) {
  return plant.requireShorthand("replanning (the start homotopy from rest)");
}

// The online plans' solver: the training's, to the replanning's own tolerance.
OpenLoopOptionsTpl<double> planOptions(const Config& config) {
  OpenLoopOptionsTpl<double> o = openLoopOptions(config, true);
  o.rel_tol = config.coverage.plan_tol;
  o.validate();
  return o;
}

const KernelExpansionTpl<double>& lastStage(const SurrogateFeedbackLaw& law) {
  const auto& stages = law.foldedSurrogate().stages();
  if (stages.empty()) throw InvalidArgument("replanning: the surrogate has no stages");
  return stages.back();  // the folded stage has the surrogate's kernel and centres
}

// The controller knows `plant`; its loop runs on `loop_plant` if given (a mismatched plant), and
// with a reduction on the full-order plant, seen through the reduction's projection.
ReplanningClosedLoop replanningOn(const Config& config,
                                  const Plant& plant,
                                  const ClosedLoopOptions& settings,
                                  const DescriptorOcpTpl<double>* loop_plant) {
  if (!plant.reduction)
    return ReplanningClosedLoop(plant.ocp, settings, planOptions(config),
                                config.coverage.replanning,
                                loop_plant ? std::optional(*loop_plant) : std::nullopt);
  FullOrderPlant full = *plant.reduction->full_plant;
  if (loop_plant) full.ocp = *loop_plant;
  return ReplanningClosedLoop(plant.ocp, settings, planOptions(config), config.coverage.replanning,
                              std::move(full));
}

}  // namespace

PlantReplanning::PlantReplanning(const Config& config,
                                 const Plant& plant,
                                 const SurrogateFeedbackLaw& law,
                                 const ClosedLoopOptions& settings,
                                 const DescriptorOcpTpl<double>* loop_plant)
    : law_(law),
      shorthand_(shorthandOf(plant)),
      replanning_(replanningOn(config, plant, settings, loop_plant)),
      power_(lastStage(law)),
      gain_(solveLqr(plant.ocp).gain()) {}

ReplannedLoop PlantReplanning::simulate(const Eigen::VectorXd& x0,
                                        const Disturbance& disturbance,
                                        const Measurement& measurement) const {
  const auto anchors = [this](const Eigen::VectorXd& x) {
    return std::vector<Eigen::VectorXd>{shorthand_.atRest(x)};
  };
  return replanning_.simulate(law_, power_, gain_, x0, anchors, disturbance, measurement);
}

nlohmann::json PlantReplanning::report(const ReplannedLoop& loop) {
  return {{"replanned_at", nullIfNaN(loop.replanned_at)},
          {"replans", loop.replans},
          {"trigger_power", nullIfNaN(loop.trigger_power)},
          {"plan_status",
           loop.plan_status.empty() ? nlohmann::json() : nlohmann::json(loop.plan_status)},
          {"plan_seconds", loop.plan_seconds},
          {"warm_replans", loop.warm_replans}};
}

}  // namespace kfb::cli
