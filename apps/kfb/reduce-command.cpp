// SPDX-License-Identifier: BSD-3-Clause
#include "reduce-command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "commands.hpp"
#include "config.hpp"
#include "kfb/errors.hpp"
#include "kfb/fem/modal-spectrum.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"
#include "pipeline.hpp"
#include "resource-check.hpp"
#include "stage.hpp"

namespace kfb::cli {

using json = nlohmann::json;
using Clock = std::chrono::steady_clock;

namespace {

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The lowest `count` elastic frequencies (the two rigid modes left out).
std::vector<double> elasticOmega(const Eigen::VectorXd& omega, int rigid, Eigen::Index count) {
  std::vector<double> out;
  for (Eigen::Index k = rigid; k < omega.size() && Eigen::Index(out.size()) < count; ++k)
    out.push_back(omega(k));
  return out;
}

}  // namespace

namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

// What the full model gives, computed once for every reduction compared with it.
struct FullModel {
  Eigen::VectorXd omega;
  int rigid_modes;
  std::vector<Eigen::VectorXd> starts, at_rest;  // at rest: the homotopy anchor of each start
  std::vector<double> values;
  std::vector<double> open_loop_costs;  // empty unless the full-order solves ran
};

const std::vector<std::pair<std::string, std::array<double, 4>>> kStarts = {
    {"x0,1", {8, 4, 0, 0}}, {"x0,2", {9, 0, 0, 0}}, {"x0,3", {8, 4, 0, -10}}};

// The open-loop solve with the obstacle from each test start (as kfb open-loop: the homotopy from
// the start at rest where the β continuation stalls), mapped into the solved model's coordinates
// by `map`. Sets *failed if a solve did not converge.
template <typename Map>
json openLoopRows(const Config& config,
                  const DescriptorOcpTpl<double>& ocp,
                  const FullModel& full,
                  Map map,
                  std::vector<double>* costs,
                  bool* failed) {
  const OpenLoopSolverTpl<double> solver(ocp, openLoopOptions(config, true));
  json rows = json::array();
  for (std::size_t k = 0; k < kStarts.size(); ++k) {
    const Stage stage("the open-loop solve from " + kStarts[k].first);
    const auto result = solver.solve(map(full.starts[k]), {map(full.at_rest[k])});
    json row = {{"start", kStarts[k].first},
                {"converged", result.converged()},
                {"cost", result.cost},
                {"max_penetration", result.max_penetration},
                {"seconds", result.seconds}};
    if (!result.converged()) {
      row["message"] = result.message;
      *failed = true;
    } else if (!full.open_loop_costs.empty()) {
      row["relative_error"] = (result.cost - full.open_loop_costs[k]) / full.open_loop_costs[k];
    }
    if (costs) costs->push_back(result.cost);
    rows.push_back(row);
  }
  return rows;
}

json reductionRow(const Config& config,
                  const GstModelTpl<double>& model,
                  const FullModel& full,
                  int modes,
                  bool open_loop,
                  bool* failed) {
  auto t = Clock::now();
  const auto reduction = [&] {
    const Stage stage("the Craig-Bampton reduction");
    return reduceGstModel(model, modes);
  }();
  const DescriptorOcpTpl<double> reduced_ocp = makeReducedGstOcp(model, reduction);
  const double reduce_seconds = since(t);
  // Frequencies: Rayleigh-Ritz, the reduced ones bound the full ones from above.
  const auto spectrum =
      ModalSpectrumTpl<double>::compute(Sparse(reduction.reduce(model.stiffnessGS()).sparseView()),
                                        Sparse(reduction.reduce(model.massGS()).sparseView()));
  const Eigen::Index shown = std::min<Eigen::Index>(10, reduction.reducedDim() - 2);
  const auto reduced_omega = elasticOmega(spectrum.omega, spectrum.num_rigid_modes, shown);
  const auto full_omega = elasticOmega(full.omega, full.rigid_modes, shown);
  json omega_error = json::array();
  for (std::size_t k = 0; k < full_omega.size() && k < reduced_omega.size(); ++k)
    omega_error.push_back((reduced_omega[k] - full_omega[k]) / full_omega[k]);
  t = Clock::now();
  const LqrTpl<double> lqr(reduced_ocp);
  const double lqr_seconds = since(t);
  json values = json::array();
  for (std::size_t k = 0; k < kStarts.size(); ++k) {
    const double vr = lqr.value(reduction.projectState(full.starts[k]));
    values.push_back({{"start", kStarts[k].first},
                      {"reduced", vr},
                      {"relative_error", (vr - full.values[k]) / full.values[k]}});
  }
  const double neglected = reduction.firstNeglectedOmega();
  json row = {{"modes", modes},
              {"reduced_N", reduced_ocp.stateDim()},
              {"first_neglected_omega", std::isfinite(neglected) ? json(neglected) : json(nullptr)},
              {"neglected_effective_mass", reduction.neglectedEffectiveMass(modes)},
              {"omega", {{"reduced", reduced_omega}, {"relative_error", omega_error}}},
              {"lqr", values},
              {"seconds", {{"reduction", reduce_seconds}, {"lqr", lqr_seconds}}}};
  if (open_loop)
    row["open_loop"] = openLoopRows(
        config, reduced_ocp, full,
        [&](const Eigen::VectorXd& x) { return reduction.projectState(x); }, nullptr, failed);
  return row;
}

}  // namespace

json runReduce(const ReduceOptions& options) {
  const Config config = loadConfigOrDefaults(options.config_path);
  if (!config.model.matrix_market.empty())
    throw InvalidArgument(
        "kfb reduce: model.matrix_market is set; the reduction needs the GST model's mesh");
  if (options.modes.empty()) throw InvalidArgument("--modes: expected at least one count");
  if (!options.open_loop.empty() && options.open_loop != "reduced" &&
      options.open_loop != "compare")
    throw InvalidArgument("--open-loop: expected 'reduced' or 'compare', got '" +
                          options.open_loop + "'");
  const bool compare = options.open_loop == "compare";
  Workload work;
  work.lqr = true;
  work.modal_analysis = true;
  work.open_loop = compare;
  checkResources(config, work);
  const GstModelTpl<double> model = assembleModel(config);
  FullModel full;
  const auto spectrum = ModalSpectrumTpl<double>::compute(model.stiffnessGS(), model.massGS());
  full.omega = spectrum.omega;
  full.rigid_modes = spectrum.num_rigid_modes;
  auto t = Clock::now();
  const LqrTpl<double> lqr = solveLqr(makeGstOcp(model));
  const double lqr_seconds = since(t);
  json values = json::array();
  for (const auto& [name, s] : kStarts) {
    full.starts.push_back(model.startState(s[0], s[1], s[2], s[3]));
    full.at_rest.push_back(model.startState(s[0], s[1], 0, 0));
    full.values.push_back(lqr.value(full.starts.back()));
    values.push_back({{"start", name}, {"value", full.values.back()}});
  }
  json full_json = {{"N", model.stateDim()},
                    {"internal_dofs", model.numReducedDofs() - 2},
                    {"omega", elasticOmega(full.omega, full.rigid_modes, 10)},
                    {"lqr", values},
                    {"seconds", {{"lqr", lqr_seconds}}}};
  bool failed = false;
  std::vector<double> costs;
  if (compare)
    full_json["open_loop"] = openLoopRows(
        config, makeGstOcp(model), full, [](const Eigen::VectorXd& x) { return x; }, &costs,
        &failed);
  full.open_loop_costs = failed ? std::vector<double>() : costs;
  json rows = json::array();
  for (int modes : options.modes)
    rows.push_back(reductionRow(config, model, full, modes, !options.open_loop.empty(), &failed));
  json out = {{"method", "craig-bampton"}, {"full", full_json}, {"reductions", rows}};
  if (failed) out[kFailureKey] = "an open-loop solve did not converge (see its row's message)";
  return out;
}

}  // namespace kfb::cli
