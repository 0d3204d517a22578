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
#include "kfb/ocp/reduced-gst-ocp.hpp"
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
  std::vector<Eigen::VectorXd> starts;
  std::vector<double> values;
};

const std::vector<std::pair<std::string, std::array<double, 4>>> kStarts = {
    {"x0,1", {8, 4, 0, 0}}, {"x0,2", {9, 0, 0, 0}}, {"x0,3", {8, 4, 0, -10}}};

json reductionRow(const GstModelTpl<double>& model, const FullModel& full, int modes) {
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
  return {{"modes", modes},
          {"reduced_N", reduced_ocp.stateDim()},
          {"first_neglected_omega", std::isfinite(neglected) ? json(neglected) : json(nullptr)},
          {"omega", {{"reduced", reduced_omega}, {"relative_error", omega_error}}},
          {"lqr", values},
          {"seconds", {{"reduction", reduce_seconds}, {"lqr", lqr_seconds}}}};
}

}  // namespace

json runReduce(const ReduceOptions& options) {
  const Config config = loadConfigOrDefaults(options.config_path);
  if (!config.model.matrix_market.empty())
    throw InvalidArgument(
        "kfb reduce: model.matrix_market is set; the reduction needs the GST model's mesh");
  if (options.modes.empty()) throw InvalidArgument("--modes: expected at least one count");
  Workload work;
  work.lqr = true;
  work.modal_analysis = true;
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
    full.values.push_back(lqr.value(full.starts.back()));
    values.push_back({{"start", name}, {"value", full.values.back()}});
  }
  json rows = json::array();
  for (int modes : options.modes) rows.push_back(reductionRow(model, full, modes));
  return {{"method", "craig-bampton"},
          {"full",
           {{"N", model.stateDim()},
            {"internal_dofs", model.numReducedDofs() - 2},
            {"omega", elasticOmega(full.omega, full.rigid_modes, 10)},
            {"lqr", values},
            {"seconds", {{"lqr", lqr_seconds}}}}},
          {"reductions", rows}};
}

}  // namespace kfb::cli
