// SPDX-License-Identifier: BSD-3-Clause
// kfb robustness: the trained surrogate's closed loop under force pulses, model mismatch and
// measurement noise, from the paper's test starts and a grid of starts with velocities, against
// the LQR law (docs/robustness.md).
#ifndef KFB_CLI_ROBUSTNESS_HPP_
#define KFB_CLI_ROBUSTNESS_HPP_

#include <string>

#include <nlohmann/json.hpp>

namespace kfb::cli {

struct RobustnessOptions {
  std::string config_path;                ///< empty: the default config
  std::string surrogate;                  ///< .kfbs file; empty: train (data cached in data_dir)
  std::string data_dir = "results/data";  ///< the data cache shared with kfb reproduce
  std::string out = "results/robustness";
  bool allow_failures = false;  ///< train even if some training solves failed
};

/// Runs the study; writes robustness.json, robustness.md and the plot into `out`; returns the
/// summary (per scenario and law: successes, cost ratios, penetration).
nlohmann::json runRobustness(const RobustnessOptions& options);

/// The summary table as Markdown.
std::string robustnessMarkdown(const nlohmann::json& summary);

}  // namespace kfb::cli

#endif  // KFB_CLI_ROBUSTNESS_HPP_
