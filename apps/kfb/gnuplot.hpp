// SPDX-License-Identifier: BSD-3-Clause
// Plots as gnuplot scripts beside their CSV data, rendered to PNG when gnuplot is installed.
#ifndef KFB_CLI_GNUPLOT_HPP_
#define KFB_CLI_GNUPLOT_HPP_

#include <filesystem>
#include <string>

namespace kfb::cli {

/// Writes `text` to `path` atomically (temporary file, then rename).
void writeText(const std::filesystem::path& path, const std::string& text);
/// Whether `gnuplot` is on the PATH.
bool haveGnuplot();
/// Runs `gnuplot script` in `dir`; returns "" on success, else why it failed (with its output).
std::string runGnuplot(const std::filesystem::path& dir, const std::string& script);
/// Renders `script` in `dir` into `png` if gnuplot is installed: returns `png`, or "not
/// written: " and why (gnuplot missing or failing) — what a command's JSON shows for its plot.
std::string renderPng(const std::filesystem::path& dir,
                      const std::string& script,
                      const std::string& png);

}  // namespace kfb::cli

#endif  // KFB_CLI_GNUPLOT_HPP_
