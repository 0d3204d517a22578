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

json runReduce(const ReduceOptions& options) {
  const Config config = loadConfigOrDefaults(options.config_path);
  if (!config.model.matrix_market.empty())
    throw InvalidArgument(
        "kfb reduce: model.matrix_market is set; the reduction needs the GST model's mesh");
  Workload work;
  work.lqr = true;
  work.modal_analysis = true;
  checkResources(config, work);
  const GstModelTpl<double> model = assembleModel(config);
  const auto t0 = Clock::now();
  const auto reduction = [&] {
    const Stage stage("the Craig-Bampton reduction");
    return reduceGstModel(model, options.modes);
  }();
  const DescriptorOcpTpl<double> reduced_ocp = makeReducedGstOcp(model, reduction);
  const double reduce_seconds = since(t0);

  // Frequencies: the full model's against the reduced model's (Rayleigh-Ritz: from above).
  const auto full_spectrum = ModalSpectrumTpl<double>::compute(model.stiffnessGS(), model.massGS());
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  const auto reduced_spectrum =
      ModalSpectrumTpl<double>::compute(Sparse(reduction.reduce(model.stiffnessGS()).sparseView()),
                                        Sparse(reduction.reduce(model.massGS()).sparseView()));
  const Eigen::Index shown = std::min<Eigen::Index>(10, reduction.reducedDim() - 2);
  const auto full_omega = elasticOmega(full_spectrum.omega, full_spectrum.num_rigid_modes, shown);
  const auto reduced_omega =
      elasticOmega(reduced_spectrum.omega, reduced_spectrum.num_rigid_modes, shown);
  json omega_error = json::array();
  for (std::size_t k = 0; k < full_omega.size() && k < reduced_omega.size(); ++k)
    omega_error.push_back((reduced_omega[k] - full_omega[k]) / full_omega[k]);

  // The obstacle-free LQR values of the test starts.
  auto t = Clock::now();
  const LqrTpl<double> full_lqr = solveLqr(makeGstOcp(model));
  const double full_lqr_seconds = since(t);
  t = Clock::now();
  const LqrTpl<double> reduced_lqr(reduced_ocp);
  const double reduced_lqr_seconds = since(t);
  json lqr = json::array();
  for (const auto& [name, s] : std::vector<std::pair<std::string, std::array<double, 4>>>{
           {"x0,1", {8, 4, 0, 0}}, {"x0,2", {9, 0, 0, 0}}, {"x0,3", {8, 4, 0, -10}}}) {
    const Eigen::VectorXd x = model.startState(s[0], s[1], s[2], s[3]);
    const double v = full_lqr.value(x), vr = reduced_lqr.value(reduction.projectState(x));
    lqr.push_back(
        {{"start", name}, {"full", v}, {"reduced", vr}, {"relative_error", (vr - v) / v}});
  }
  return {{"N", model.stateDim()},
          {"method", "craig-bampton"},
          {"modes", reduction.numModes()},
          {"internal_dofs", reduction.fullDim() - 2},
          {"reduced_N", reduced_ocp.stateDim()},
          {"first_neglected_omega", std::isfinite(reduction.firstNeglectedOmega())
                                        ? json(reduction.firstNeglectedOmega())
                                        : json(nullptr)},
          {"omega",
           {{"full", full_omega}, {"reduced", reduced_omega}, {"relative_error", omega_error}}},
          {"lqr", lqr},
          {"seconds",
           {{"reduction", reduce_seconds},
            {"lqr_full", full_lqr_seconds},
            {"lqr_reduced", reduced_lqr_seconds}}}};
}

}  // namespace kfb::cli
