// SPDX-License-Identifier: BSD-3-Clause
#include "resource-check.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iostream>

#include "kfb/bvp/collocation-solver.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/fem/craig-bampton-reduction.hpp"
#include "kfb/fem/modal-spectrum.hpp"
#include "kfb/kernels/vkoga.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb/validation.hpp"
#include "stage.hpp"

namespace kfb::cli {
namespace {

// The library's check, with the config keys that set the size in front of its message.
void requireMemoryFor(const std::string& keys, const std::string& what, double bytes) {
  try {
    requireMemory(what, bytes);
  } catch (const MemoryLimitError& e) {
    throw MemoryLimitError("config " + keys + ": " + e.what() + "; lower it, or raise --max-memory",
                           e.requiredBytes(), e.limitBytes());
  }
}

std::string meshKeys(const Config& config, long n) {
  return "mesh.nx = " + std::to_string(config.gst.mesh.nx) +
         ", mesh.ny = " + std::to_string(config.gst.mesh.ny) + " (N = " + std::to_string(n) + ")";
}

// The training data's size: every grid start kept (an upper bound) and the moving starts, times
// their samples.
double obstacleSamples(const Config& config) {
  const PipelineConfig& p = config.pipeline;
  const double per_trajectory =
      std::floor(std::min(p.sample_until, config.gst.horizon) / p.sample_step) + 1;
  return (double(p.grid_dx.values("pipeline.grid.dx").size()) *
              double(p.grid_dy.values("pipeline.grid.dy").size()) +
          double(p.moving_starts)) *
         per_trajectory;
}

}  // namespace

void checkResources(const Config& config, const Workload& work) {
  // An imported system's size is known only from its files: the library's own estimates, checked
  // before each large allocation, refuse what does not fit.
  if (!config.model.matrix_market.empty()) return;
  using Model = GstModelTpl<double>;
  const long n = Model::stateDim(config.gst);
  const std::string mesh = meshKeys(config, n);
  requireMemoryFor(mesh, "the assembly of the model", Model::assemblyMemoryEstimate(config.gst));
  const long n_q = n / 2;
  // With a reduction, the offline steps (LQR, open loops, training) are of the reduced size;
  // the closed loops stay on the full-order plant.
  const ReductionConfig& reduction = config.reduction;
  // A tolerance picks r from the spectrum, known only after the eigenproblem: its cap here.
  const long modes = reduction.modes ? *reduction.modes
                                     : std::min<long>(ReductionConfig::kMaxModesFromTol, n_q - 2);
  const long n_offline = reduction.enabled ? 2L * (modes + 2) : n;
  const std::string modes_keys =
      reduction.modes ? ", reduction.modes = " + std::to_string(modes)
                      : ", reduction.tol = " + nlohmann::json(reduction.tolerance()).dump() +
                            " (at most " + std::to_string(modes) + " modes)";
  if (reduction.enabled)
    requireMemoryFor(mesh + modes_keys,
                     "the Craig-Bampton reduction (dense fixed-interface eigenproblem)",
                     CraigBamptonReductionTpl<double>::memoryEstimate(n_q));
  if (work.modal_analysis && n_q <= ModalSpectrumTpl<double>::kMaxDenseSize)
    requireMemoryFor(mesh, "the modal analysis", ModalSpectrumTpl<double>::memoryEstimate(n_q));
  if (work.lqr)
    requireMemoryFor(mesh, "the LQR (dense Riccati solve)",
                     LqrTpl<double>::memoryEstimate(n_offline));
  if (work.open_loop) {
    OpenLoopOptionsTpl<double> ol;
    CollocationOptionsTpl<double> collocation;
    collocation.formula =
        work.order == 6 ? CollocationFormula::kOrder6 : CollocationFormula::kOrder4;
    const std::string at_once =
        work.parallel_solves > 1 ? " (" + std::to_string(work.parallel_solves) + " at once)" : "";
    requireMemoryFor(
        mesh, "the open-loop solves' collocation on the initial mesh" + at_once,
        work.parallel_solves * collocation.memoryEstimate(2 * n_offline, ol.initial_nodes));
    requireMemoryFor("horizon = " + internal::formatValue(config.gst.horizon),
                     "the open-loop results on the output grid (step " +
                         internal::formatValue(ol.output_step) +
                         ", N = " + std::to_string(n_offline) + ")" + at_once,
                     work.parallel_solves * ol.outputMemoryEstimate(n_offline, config.gst.horizon));
  }
  if (work.closed_loop)
    requireMemoryFor(mesh + ", horizon = " + internal::formatValue(config.gst.horizon),
                     "the closed-loop simulation",
                     ClosedLoopOptions().memoryEstimate(n, config.gst.horizon));
  if (work.training) {
    const PipelineConfig& p = config.pipeline;
    const double samples = obstacleSamples(config);
    requireMemoryFor(
        "pipeline.vkoga.centers = " + std::to_string(p.centers) +
            " with pipeline.grid and sample_step (up to " + internal::formatValue(samples) +
            " samples of N = " + std::to_string(n_offline) + ")",
        "the stage-2 VKOGA fit",
        VkogaTpl<double>::memoryEstimate(static_cast<Eigen::Index>(samples), p.centers, n_offline) +
            2 * 8.0 * samples * double(n_offline));
  }
}

double parseMemorySize(const std::string& text) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  double value = std::strtod(begin, &end);
  std::string suffix(end);
  const std::string units = "kMGT";
  double scale = 1;
  if (suffix.size() == 1 && units.find(suffix[0]) != std::string::npos)
    scale = std::pow(1e3, double(units.find(suffix[0]) + 1));
  else if (!suffix.empty())
    end = const_cast<char*>(begin);  // not a number with a known suffix
  if (end == begin || errno == ERANGE || !(value > 0) || !std::isfinite(value * scale))
    throw InvalidArgument("--max-memory = \"" + text +
                          "\" is invalid: expected a positive number of bytes, optionally with a "
                          "k, M, G or T suffix (e.g. 8G)");
  return value * scale;
}

GstModelTpl<double> assembleModel(const Config& config) {
  if (!config.model.matrix_market.empty())
    throw InvalidArgument(
        "config model.matrix_market = '" + config.model.matrix_market +
        "': this command needs the GST model itself (its start grid, mesh or "
        "mechanics); lqr, open-loop, closed-loop, data, train and reproduce run on "
        "imported systems");
  const double bytes = GstModelTpl<double>::assemblyMemoryEstimate(config.gst);
  // Below ~100 MB the assembly takes well under a second: no note needed.
  if (bytes > 1e8)
    std::cerr << "kfb: assembling the GST model on a " << config.gst.mesh.nx << " x "
              << config.gst.mesh.ny << " mesh (N = " << GstModelTpl<double>::stateDim(config.gst)
              << " states, about " << formatBytes(bytes) << ")\n";
  const Stage stage("assembling the model");
  return GstModelTpl<double>(config.gst);
}

}  // namespace kfb::cli
