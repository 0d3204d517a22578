// SPDX-License-Identifier: BSD-3-Clause
// The kfb CLI's JSON configuration: strict parsing (unknown keys, wrong types and out-of-range
// values are errors naming the key) onto the library's parameter structs.
#ifndef KFB_CLI_CONFIG_HPP_
#define KFB_CLI_CONFIG_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <vector>

#include "kfb/data/start-grid.hpp"
#include "kfb/fem/gst-parameters.hpp"

namespace kfb::cli {

/// The offline/online pipeline (kfb data, train, reproduce); defaults from gst-model.md §5 and
/// the paper.
struct PipelineConfig {
  GridRange grid_dx{2, 11, 0.5}, grid_dy{-1.5, 6, 0.5};  ///< obstacle training grid
  double sample_step = 0.1;  ///< time between (x, p) samples along a trajectory
  /// Last sample time. Near T the costate feels the terminal condition p(T) = 0 and is not the
  /// gradient of the (practically infinite-horizon) value function any more; P(t) approaches the
  /// stationary Riccati solution like e^{−2·1.05·(T − t)}, so T − 6 keeps that bias below 1e-5.
  double sample_until = 16;
  double open_loop_tol = 1e-6;  ///< collocation tolerance of the training solves
  int lqr_trajectories = 600;   ///< superposed LQR-stage trajectories
  std::uint64_t lqr_seed = 1;   ///< seed of their starts
  std::array<double, 2> lqr_dx{0, 11}, lqr_dy{-2, 6}, lqr_vx{-10, 10}, lqr_vy{-10, 10};
  int linear_centers = 28;                          ///< stage 1 (linear kernel) budget
  int centers = 566;                                ///< stage 2 (linear×Gaussian) budget
  std::vector<double> gamma_grid{0.01, 0.03, 0.1};  ///< stage 2 γ candidates (CV)
  int folds = 5;                                    ///< CV folds (by trajectory)
  int threads = 0;                                  ///< 0: all cores
};

/// Everything a config file can set. Every key is optional and defaults to gst-model.md.
struct Config {
  GstParametersTpl<double> gst;
  PipelineConfig pipeline;
};

/// \brief Parses config text. \param[in] source name used in messages (file path or "<string>")
/// \throws kfb::InvalidArgument naming the key (or the JSON syntax error's position).
Config parseConfig(const std::string& text, const std::string& source);
/// \brief Reads and parses a config file. \throws kfb::FileError, kfb::InvalidArgument
Config loadConfig(const std::string& path);
/// \brief loadConfig(path), or the defaults when path is empty (no --config given).
Config loadConfigOrDefaults(const std::string& path);
/// \brief The full config as JSON (what `kfb config` prints for the defaults).
nlohmann::json toJson(const Config& config);

}  // namespace kfb::cli

#endif  // KFB_CLI_CONFIG_HPP_
