// SPDX-License-Identifier: BSD-3-Clause
// kfb coverage: does a feedback law hold where a plant goes? A fixed, seeded set of moving starts
// from a box, each closed loop judged against the open-loop optimum from the same start
// (docs/coverage.md).
#ifndef KFB_CLI_COVERAGE_HPP_
#define KFB_CLI_COVERAGE_HPP_

#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "plant.hpp"

namespace kfb::cli {

struct CoverageOptions {
  std::string config_path;                ///< empty: the default config
  std::string surrogate;                  ///< .kfbs file; empty: train (data cached in data_dir)
  std::string data_dir = "results/data";  ///< the data cache shared with kfb reproduce
  std::string out = "results/coverage";
  bool allow_failures = false;  ///< train even if some training solves failed
};

/// \brief The config's coverage starts: uniform draws from coverage.box (coverage.seed) that
/// satisfy the plant's start constraints strictly, the first coverage.starts of them, in draw
/// order. \param[out] draws how many were drawn. \throws InvalidArgument naming coverage.box if
/// fewer than one draw in 100 lies outside the obstacle
std::vector<StartSpec> coverageStarts(const Config& config, const Plant& plant, long& draws);

/// \brief The study of `surrogate` (and of the LQR law) on the plant: writes coverage.json (with
/// every start's row), coverage.md, coverage.csv and the plot into `out`; returns the summary.
/// \param[in] offline_solves what the summary reports as the open-loop solves spent offline
nlohmann::json coverageStudy(const Config& config,
                             const Plant& plant,
                             const MultiStageSurrogateTpl<double>& surrogate,
                             const std::filesystem::path& out,
                             const nlohmann::json& offline_solves);

/// Runs the study; writes coverage.json (with every start's row), coverage.md, coverage.csv and
/// the plot into `out`; returns the summary (per law: success rate, J/J* median and p95, excess
/// penetration, failed open loops).
nlohmann::json runCoverage(const CoverageOptions& options);

/// The summary table as Markdown.
std::string coverageMarkdown(const nlohmann::json& summary);

}  // namespace kfb::cli

#endif  // KFB_CLI_COVERAGE_HPP_
