// SPDX-License-Identifier: BSD-3-Clause
#include "commands.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>
#include <system_error>

#include "config.hpp"
#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/fem/modal-spectrum.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "plant.hpp"
#include "progress-line.hpp"
#include "resource-check.hpp"
#include "stage.hpp"
#include "start-state.hpp"
#include "trajectory-csv.hpp"

namespace kfb::cli {
namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

double secondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

Config configFrom(const Options& options) { return loadConfigOrDefaults(options.config_path); }

// Every strategy the solve tried: the local optima (converged) and why the others failed.
json attemptsJson(const std::vector<OpenLoopAttemptTpl<double>>& attempts) {
  json out = json::array();
  for (const auto& a : attempts) {
    json j = {{"strategy", a.strategy},
              {"status", toString(a.status)},
              {"factorizations", a.factorizations},
              {"seconds", a.seconds}};
    if (a.converged()) {
      j["cost"] = a.cost;
      j["max_penetration"] = a.max_penetration;
    } else {
      j["message"] = a.message;
    }
    out.push_back(j);
  }
  return out;
}

// Where an open-loop solve's time went: the Newton matrices, the meshes, the rest of the
// collocation (residuals, substitutions) and what lies outside it (setup, output grid).
json timeJson(const OpenLoopResultTpl<double>& result) {
  const CollocationTimes& t = result.times;
  return {{"factorizations", t.factorizations},
          {"mesh", t.mesh},
          {"newton_other", t.total - t.factorizations - t.mesh},
          {"outside_collocation", result.seconds - t.total}};
}

}  // namespace

LqrTpl<double> solveLqr(const DescriptorOcpTpl<double>& ocp) {
  const double flops = 15 * CareSolverTpl<double>::flopsPerSignStep(ocp.stateDim());
  if (flops > 1e11)  // beyond a few seconds: say what is coming
    std::cerr << "kfb: the dense Riccati solve for N = " << ocp.stateDim() << " takes about "
              << internal::formatValue(float(flops)) << " flops (O(N^3))\n";
  ProgressLine progress("LQR: dense Riccati solve, N = " + std::to_string(ocp.stateDim()));
  typename LqrTpl<double>::CareOptions care;
  care.progress = [&](int step, double value, bool newton) {
    char text[96];
    std::snprintf(text, sizeof text,
                  newton ? "Newton step %d, relative residual %.2e"
                         : "matrix-sign step %d, relative change %.2e",
                  step, value);
    progress.status(text);
  };
  return LqrTpl<double>(ocp, care);
}

json runConfig() { return toJson(Config{}); }

json runModel(const Options& options) {
  const auto start = Clock::now();
  const Config config = configFrom(options);
  Workload work;
  work.modal_analysis = true;
  checkResources(config, work);
  const GstModelTpl<double> model = assembleModel(config);
  json out = {{"N", model.stateDim()},
              {"n_q", model.numReducedDofs()},
              {"n_nodes", model.mesh().numNodes()},
              {"n_free_nodes", model.numFreeNodes()},
              {"n_constraints", kfb::makeGstObstacle(model).numConstraints()},
              {"total_mass", model.totalMass()},
              {"nnz", {{"E", model.E().nonZeros()}, {"A", model.A().nonZeros()}}}};
  if (model.numReducedDofs() <= ModalSpectrumTpl<double>::kMaxDenseSize) {
    const Stage stage("the modal analysis");
    const auto spectrum = ModalSpectrumTpl<double>::compute(model.stiffnessGS(), model.massGS());
    out["omega_min"] = spectrum.omega_min;
    out["omega_max"] = spectrum.omega_max;
    out["rigid_modes"] = spectrum.num_rigid_modes;
  } else {
    out["omega_min"] = nullptr;
    out["omega_max"] = nullptr;
    out["rigid_modes"] = nullptr;
    out["modal_analysis"] = "skipped: n_q exceeds the dense limit " +
                            std::to_string(ModalSpectrumTpl<double>::kMaxDenseSize);
  }
  if (!options.export_dir.empty()) {
    exportGstPlant(model, options.export_dir);
    out["exported"] = options.export_dir;
  }
  out["seconds"] = secondsSince(start);
  return out;
}

OpenLoopOptionsTpl<double> openLoopSettings(
    double tol, int order, bool with_obstacle, int max_nodes, bool all_strategies) {
  if (order != 4 && order != 6)
    throw InvalidArgument("order must be 4 or 6, got " + std::to_string(order));
  OpenLoopOptionsTpl<double> settings;
  settings.rel_tol = tol;
  settings.with_obstacle = with_obstacle;
  settings.formula = order == 6 ? CollocationFormula::kOrder6 : CollocationFormula::kOrder4;
  if (max_nodes > 0) {
    settings.max_nodes = max_nodes;
    settings.initial_nodes = std::min(settings.initial_nodes, max_nodes);
  }
  settings.try_all_strategies = all_strategies;
  settings.validate();
  return settings;
}

// Where the β continuation stalls, the homotopy from the same configuration at rest, then from
// the user's anchors.
std::vector<Eigen::VectorXd> homotopyAnchors(const Plant& plant,
                                             const Eigen::VectorXd& x0,
                                             std::vector<Eigen::VectorXd> extra) {
  std::vector<Eigen::VectorXd> anchors;
  if (plant.shorthand) anchors.push_back(plant.shorthand->atRest(x0));
  for (auto& a : extra) anchors.push_back(std::move(a));
  return anchors;
}

json runLqr(const Options& options) {
  const auto start = Clock::now();
  const Config config = configFrom(options);
  Workload work;
  work.lqr = true;
  checkResources(config, work);
  const Plant plant = loadPlant(config);
  const Eigen::VectorXd x0 = parseStartState(options.x0, plant);
  const LqrTpl<double> lqr = solveLqr(plant.ocp);
  const auto& sol = lqr.solution();
  return {{"N", plant.ocp.stateDim()},
          {"model", plant.source},
          {"reduction", plant.reductionJson()},
          {"value", lqr.value(x0)},
          {"riccati_residual", sol.relative_residual},
          {"closed_loop_spectral_abscissa", sol.spectral_abscissa},
          {"sign_iterations", sol.sign_iterations},
          {"newton_iterations", sol.newton_iterations},
          {"seconds", secondsSince(start)}};
}

json runOpenLoop(const Options& options) {
  const Config config = configFrom(options);
  Workload work;
  work.open_loop = true;
  work.order = options.order;
  checkResources(config, work);
  const Plant plant = loadPlant(config);
  const Eigen::VectorXd x0 = parseStartState(options.x0, plant);
  OpenLoopOptionsTpl<double> settings = openLoopSettings(
      options.tol, options.order, !options.no_obstacle, options.max_nodes, options.all_strategies);
  settings.threads = options.threads;
  const OpenLoopSolverTpl<double> solver(plant.ocp, settings);
  const Stage stage("the open-loop solve");
  std::vector<Eigen::VectorXd> extra;
  for (const std::string& text : options.anchors)
    extra.push_back(parseStartState(text, plant, "--anchor"));
  const auto result = solver.solve(x0, homotopyAnchors(plant, x0, std::move(extra)));
  if (!options.out_csv.empty() && (result.converged() || options.write_failed))
    writeTrajectoryCsv(options.out_csv, result.t, result.x, result.p, result.u);
  json local_optima = attemptsJson(result.attempts);
  if (!options.out_csv.empty() && options.all_strategies) {
    for (std::size_t k = 0; k < result.attempts.size(); ++k) {
      const auto& a = result.attempts[k];
      if (!a.converged()) continue;
      const std::string path = options.out_csv + ".optimum-" + std::to_string(k + 1) + ".csv";
      writeTrajectoryCsv(path, result.t, a.x, a.p, a.u);
      local_optima[k]["csv"] = path;
    }
  }
  json out = {{"converged", result.converged()},
              {"status", toString(result.status)},
              {"cost", result.cost},
              {"max_penetration", result.max_penetration},
              {"mesh_nodes", result.bvp.numNodes()},
              {"max_error_estimate", result.bvp.max_error_estimate},
              {"newton_iterations", result.newton_iterations},
              {"factorizations", result.factorizations},
              {"continuation_betas", result.betas},
              {"rejected_steps", result.rejected_steps},
              {"tol", options.tol},
              {"order", options.order},
              {"strategy", result.strategy},
              {"local_optima", local_optima},
              {"reduction", plant.reductionJson()},
              {"seconds", result.seconds},
              {"time", timeJson(result)}};
  if (!result.converged()) {
    out["message"] = result.message;
    out[kFailureKey] = "the open-loop solve did not converge (" +
                       std::string(toString(result.status)) + "): " + result.message;
    if (!options.out_csv.empty())
      out["csv"] = options.write_failed
                       ? "written although the solve failed (--write-failed)"
                       : "not written: the solve failed (--write-failed writes it)";
  }
  return out;
}

}  // namespace kfb::cli
