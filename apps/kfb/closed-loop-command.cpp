// SPDX-License-Identifier: BSD-3-Clause
#include "closed-loop-command.hpp"

#include <cmath>
#include <memory>

#include "commands.hpp"
#include "config.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/feedback/trajectory-error.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "plant.hpp"
#include "replanning.hpp"
#include "resource-check.hpp"
#include "stage.hpp"
#include "start-state.hpp"
#include "trajectory-csv.hpp"

namespace kfb::cli {
namespace {

// Which solver took BDF's Newton systems ("auto" resolved for the plant's N).
std::string newtonSolverName(const ClosedLoopOptions& settings, long n) {
  if (settings.method == ClosedLoopOptions::Method::kAdams) return "none (adams)";
  return settings.newtonSolverFor(n) == ClosedLoopOptions::NewtonSolver::kDense ? "dense"
                                                                                : "krylov";
}

}  // namespace

ClosedLoopOptions::Method closedLoopMethod(const std::string& name, const std::string& option) {
  if (name == "bdf") return ClosedLoopOptions::Method::kBdf;
  if (name == "adams") return ClosedLoopOptions::Method::kAdams;
  throw InvalidArgument(option + " = \"" + name + "\" is unknown: expected bdf or adams");
}

ClosedLoopOptions::NewtonSolver newtonSolver(const std::string& name, const std::string& option) {
  if (name == "auto") return ClosedLoopOptions::NewtonSolver::kAuto;
  if (name == "dense") return ClosedLoopOptions::NewtonSolver::kDense;
  if (name == "krylov") return ClosedLoopOptions::NewtonSolver::kKrylov;
  throw InvalidArgument(option + " = \"" + name + "\" is unknown: expected auto, dense or krylov");
}

nlohmann::json runClosedLoop(const ClosedLoopCommandOptions& options) {
  if (options.surrogate.empty() == options.law.empty())
    throw InvalidArgument("give exactly one of --surrogate FILE and --law lqr");
  if (!options.law.empty() && options.law != "lqr")
    throw InvalidArgument("--law = \"" + options.law + "\" is unknown: expected lqr");
  const Config config = loadConfigOrDefaults(options.config_path);
  Workload work;
  work.closed_loop = true;
  work.lqr = options.law == "lqr";
  checkResources(config, work);
  const Plant plant = loadPlant(config);
  const Eigen::VectorXd x0 = parseStartState(options.x0, plant);

  std::unique_ptr<FeedbackLaw> law;
  if (options.law == "lqr")
    law = std::make_unique<LqrFeedbackLaw>(solveLqr(plant.ocp));
  else
    law = std::make_unique<SurrogateFeedbackLaw>(loadSurrogateOf(plant, options.surrogate),
                                                 plant.ocp);
  // With a reduction the law acts on the full-order plant through the projection.
  const ClosedLoopLaw law_on_plant(plant, *law);

  ClosedLoopOptions settings;
  settings.rel_tol = options.rel_tol;
  settings.abs_tol = options.abs_tol;
  settings.with_obstacle = !options.no_obstacle;
  settings.method = closedLoopMethod(options.method, "--method");
  settings.newton_solver = newtonSolver(options.newton_solver, "--newton-solver");
  const ClosedLoopSimulator simulator(plant.closedLoopOcp(), settings);
  const Stage stage("the closed-loop simulation");
  nlohmann::json replanning;
  ClosedLoopResult result;
  if (options.replan) {
    const ReplannedLoop loop =
        PlantReplanning(config, plant, static_cast<const SurrogateFeedbackLaw&>(*law), settings)
            .simulate(plant.lift(x0));
    replanning = PlantReplanning::report(loop);
    result = loop.loop;
  } else {
    result = simulator.simulate(*law_on_plant, plant.lift(x0));
  }

  nlohmann::json out = {{"law", options.law.empty() ? "surrogate" : "lqr"},
                        {"cost", result.cost},
                        {"max_penetration", result.max_penetration},
                        {"final_state_norm", result.x.col(result.x.cols() - 1).norm()},
                        {"steps", result.steps},
                        {"rhs_evaluations", result.rhs_evaluations},
                        {"jacobian_evaluations", result.jacobian_evaluations},
                        {"nonlinear_iterations", result.nonlinear_iterations},
                        {"linear_iterations", result.linear_iterations},
                        {"newton_solver", newtonSolverName(settings, simulator.stateDim())},
                        {"seconds", result.seconds},
                        {"total_seconds", result.total_seconds},
                        {"reduction", plant.reductionJson()}};
  if (options.replan) out["replanning"] = replanning;
  if (!options.surrogate.empty()) {
    out["surrogate"] = options.surrogate;
    // How far from the last stage's data the loop passed the obstacle (docs/coverage.md); the
    // folded law has the surrogate's kernels and centres.
    const auto& stages = static_cast<const SurrogateFeedbackLaw&>(*law).foldedSurrogate().stages();
    if (!stages.empty()) {
      const double power = maxRelativePowerNearObstacle(PowerFunctionTpl<double>(stages.back()),
                                                        plant.ocp, plant.project(result.x));
      out["max_relative_power"] = std::isnan(power) ? nlohmann::json() : nlohmann::json(power);
    }
  }
  if (!options.reference.empty()) {
    const TrajectoryCsv reference = readTrajectoryCsv(options.reference);
    if (reference.t.size() != result.t.size() ||
        (reference.t - result.t).cwiseAbs().maxCoeff() > 1e-9 * (1 + result.t.maxCoeff()))
      throw InvalidArgument("--reference '" + options.reference +
                            "' is not on the grid 0:" + std::to_string(settings.output_step) +
                            ":T of the simulation (" + std::to_string(reference.t.size()) + " vs " +
                            std::to_string(result.t.size()) + " points)");
    // A reduced open loop (kfb open-loop --out-csv with the same reduction) is lifted.
    const bool reduced = plant.reduction && reference.x.rows() == plant.ocp.stateDim();
    if (reference.x.rows() != result.x.rows() && !reduced)
      throw InvalidArgument(
          "--reference '" + options.reference + "' has states of dimension " +
          std::to_string(reference.x.rows()) + ", the model " + std::to_string(result.x.rows()) +
          (plant.reduction ? " (reduced: " + std::to_string(plant.ocp.stateDim()) + ")"
                           : std::string()));
    out["l2_error"] = l2Error(reduced ? plant.lift(reference.x) : reference.x, result.x);
  }
  if (!options.out_csv.empty())
    writeTrajectoryCsv(options.out_csv, result.t, result.x, Eigen::MatrixXd(0, result.t.size()),
                       result.u);
  return out;
}

}  // namespace kfb::cli
