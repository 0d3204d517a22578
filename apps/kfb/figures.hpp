// SPDX-License-Identifier: BSD-3-Clause
// Figures 2 and 3 of the paper (CSV + gnuplot script + PNG), Table 1 as Markdown, the report.
#ifndef KFB_CLI_FIGURES_HPP_
#define KFB_CLI_FIGURES_HPP_

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/data/start-grid.hpp"

namespace kfb::cli {

/// The lower-left corner's path (2 × K) under the open loop and the surrogate, on grid t.
struct TrajectoryPair {
  std::string name;
  Eigen::VectorXd t;
  Eigen::MatrixXd open_loop, surrogate;
};

/// Figure 2 (training starts and centres, coloured by speed) and Figure 3 (corner paths).
/// Writes fig2-*.csv, fig3.csv, fig*.gp into `dir` and runs gnuplot on them if it is installed;
/// returns the file names (and why PNGs are missing, if they are).
nlohmann::json writeFigures(const std::filesystem::path& dir,
                            const Config& config,
                            const std::vector<StartSpec>& starts,
                            const nlohmann::json& center_corners,
                            const std::vector<TrajectoryPair>& paths);

/// Table 1 as a Markdown table (from the JSON rows of kfb reproduce), with a verdict column
/// that marks failed rows in bold.
std::string table1Markdown(const nlohmann::json& rows);
/// Why a Table 1 row failed, in one line ("" if it succeeded): the target not reached, the
/// obstacle entered deeper than by the open loop, or both.
std::string failedRowReason(const nlohmann::json& row);

/// How stage 2's γ was chosen, as Markdown (from the JSON of kfb train): the cross-validation's
/// curve, and each closed-loop selection's candidates (γ, λ, y_ref) with the kept one marked.
std::string gammaSelectionMarkdown(const nlohmann::json& train);

/// report.md in `dir`: Table 1, the figures, training and data summaries.
void writeReport(const std::filesystem::path& dir, const nlohmann::json& summary);

}  // namespace kfb::cli

#endif  // KFB_CLI_FIGURES_HPP_
