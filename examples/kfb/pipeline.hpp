// SPDX-License-Identifier: BSD-3-Clause
// The offline/online pipeline of the paper on the GST model: kfb data, kfb train, kfb reproduce.
#ifndef KFB_CLI_PIPELINE_HPP_
#define KFB_CLI_PIPELINE_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/ocp/open-loop-solver.hpp"

namespace kfb::cli {

struct PipelineOptions {
  std::string config_path;  ///< empty: the default config
  std::string out;          ///< output directory (data, reproduce) or surrogate file (train)
  std::string data_dir;     ///< train: the directory `kfb data` wrote
  bool force = false;       ///< recompute the data even if the cache matches
};

/// kfb data: LQR-stage and obstacle-grid samples into `out` (cached: a rerun with the same
/// config reuses them).
nlohmann::json runData(const PipelineOptions& options);
/// kfb train: stage 1 (linear) on the LQR data, stage 2 (linear×Gaussian, γ by CV) on the
/// residual of the obstacle data; writes the surrogate file `out`.
nlohmann::json runTrain(const PipelineOptions& options);
/// The open-loop solver options of the pipeline's solves (tolerance from the config).
OpenLoopOptionsTpl<double> openLoopOptions(const Config& config, bool with_obstacle);
/// The two-stage surrogate as kfb train makes it, from the data in `data_dir` (reused when the
/// cache matches the config, computed otherwise). \param[out] summary the data and training
/// summaries, if not null.
MultiStageSurrogateTpl<double> trainSurrogate(const Config& config,
                                              const std::string& data_dir,
                                              bool force,
                                              nlohmann::json* summary = nullptr);
/// kfb reproduce: data → train → the online tests; Table 1, Figures 2–3 and a report in `out`.
nlohmann::json runReproduce(const PipelineOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_PIPELINE_HPP_
