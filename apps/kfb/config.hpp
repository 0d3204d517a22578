// SPDX-License-Identifier: BSD-3-Clause
// The kfb CLI's JSON configuration: strict parsing (unknown keys, wrong types and out-of-range
// values are errors naming the key) onto the library's parameter structs.
#ifndef KFB_CLI_CONFIG_HPP_
#define KFB_CLI_CONFIG_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "kfb/data/start-design.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/feedback/closed-loop-verdict.hpp"
#include "kfb/fem/gst-parameters.hpp"
#include "kfb/training/closed-loop-aggregation.hpp"
#include "kfb/training/replanning-closed-loop.hpp"

namespace kfb::cli {

/// The offline/online pipeline (kfb data, train, reproduce); defaults from docs/benchmark.md §5 and
/// the paper.
struct PipelineConfig {
  GridRange grid_dx{2, 11, 0.5}, grid_dy{-1.5, 6, 0.5};  ///< obstacle training grid
  /// Obstacle-stage starts with velocities besides the grid: the first `moving_starts` points of
  /// the Halton sequence in `moving_box` (after skipping `moving_skip`) outside the obstacle.
  int moving_starts = 0;
  std::uint64_t moving_skip = 0;
  StartBox moving_box{{2, 11}, {-1.5, 6}, {-10, 10}, {-10, 10}};
  /// Closed-loop-driven aggregation of the obstacle stage (docs/coverage.md): its rounds and
  /// selection rule, and its pool — the first `aggregation_pool` Halton points of
  /// `aggregation_box` after skipping `aggregation_skip` (apart from the moving starts' points).
  AggregationOptions aggregation = [] {
    AggregationOptions o;
    o.rounds = 0;
    return o;
  }();
  int aggregation_pool = 200;
  std::uint64_t aggregation_skip = 100000;
  /// The starts a pool-cost γ selection scores on: the first `aggregation_validation` Halton
  /// points of `aggregation_box` after skipping `aggregation_validation_skip` (0: the pool).
  int aggregation_validation = 0;
  std::uint64_t aggregation_validation_skip = 200000;
  StartBox aggregation_box{{2, 11}, {-1.5, 6}, {-10, 10}, {-10, 10}};
  double sample_step = 0.1;  ///< time between (x, p) samples along a trajectory
  /// Last sample time. Near T the costate feels the terminal condition p(T) = 0 and is not the
  /// gradient of the (practically infinite-horizon) value function any more; P(t) approaches the
  /// stationary Riccati solution like e^{−2·1.05·(T − t)}, so T − 6 keeps that bias below 1e-5.
  double sample_until = 16;
  double open_loop_tol = 1e-6;     ///< collocation tolerance of the training solves
  int open_loop_max_nodes = 5000;  ///< collocation mesh cap of the training solves
  int lqr_trajectories = 600;      ///< superposed LQR-stage trajectories
  std::uint64_t lqr_seed = 1;      ///< seed of their starts
  std::array<double, 2> lqr_dx{0, 11}, lqr_dy{-2, 6}, lqr_vx{-10, 10}, lqr_vy{-10, 10};
  int linear_centers = 28;                          ///< stage 1 (linear kernel) budget
  int centers = 566;                                ///< stage 2 (linear×Gaussian) budget
  std::vector<double> gamma_grid{0.01, 0.03, 0.1};  ///< stage 2 γ candidates (CV)
  int folds = 5;                                    ///< CV folds (by trajectory)
  /// Stage 2's greedy step on the control error ‖M r‖ ("control") or the costate error ‖r‖
  /// ("costate", the paper's); docs/coverage.md.
  std::string select_on = "costate";
  /// Stage 2 compares states in z = (q, velocity_scale·q̇), x = [q; q̇]: its input map
  /// (KernelExpansionTpl), 1 for none (the paper's isotropic kernel); docs/coverage.md.
  double velocity_scale = 1;
  /// Stage 2's ridge λ ≥ 0: it solves (K + λI)α = Y on its centres (VkogaOptions), 0:
  /// interpolation.
  double regularization = 0;
  /// Stage 2's noise reference y_ref ≥ 0 (VkogaOptions::noise_reference): samples whose
  /// selection norm exceeds it get the ridge λ(‖W y‖/y_ref)² and are selected on their relative
  /// residual; 0: off.
  double noise_reference = 0;
  int threads = 0;  ///< 0: all cores
};

/// A force pulse on the gripper: (fx, fy) during [start, start + duration).
struct PulseConfig {
  double start = 0, duration = 0;
  std::array<double, 2> force{0, 0};
};

/// kfb robustness (docs/robustness.md): the test starts, the perturbations, the success rule.
struct RobustnessConfig {
  /// The paper's three test starts, then the grid (starts inside the obstacle are skipped).
  std::vector<std::array<double, 4>> starts{{8, 4, 0, 0}, {9, 0, 0, 0}, {8, 4, 0, -10}};
  /// Beside and level with the ball, where the obstacle shapes the optimal path, with velocities
  /// (the training data have none).
  GridRange dx{8, 10, 2}, dy{-1, 1, 2}, vx{-2, 2, 4}, vy{-2, 2, 4};
  /// Pushes of about an eighth of the open loop's peak control (|u| ≈ 85 from x0,2) while the
  /// body passes the obstacle: down towards it, then against the direction of travel.
  std::vector<PulseConfig> pulses{{1.0, 0.5, {0, -10}}, {3.0, 0.5, {10, 0}}};
  double mismatch = 0.2;         ///< plants with Young's modulus and masses × (1 ± mismatch)
  double noise_sigma = 0.05;     ///< state-measurement noise σ (state units)
  double noise_hold = 0.01;      ///< sensor period: noise held piecewise constant
  std::uint64_t noise_seed = 1;  ///< SplitMix64 seed (the same noise for every start)
  double success_factor = 1e-2;  ///< success: ‖x(T)‖ ≤ success_factor·‖x0‖ ...
  /// ... and max(C, 0) ≤ max(C_open loop, 0) + penetration_tolerance·r_ob².
  double penetration_tolerance = 1e-3;
};

/// kfb coverage (docs/coverage.md): a fixed, seeded set of moving starts and the success rule.
struct CoverageConfig {
  int starts = 200;         ///< starts evaluated (drawn until this many lie outside the obstacle)
  std::uint64_t seed = 15;  ///< SplitMix64 seed of the draws (uniformStarts)
  /// The box of the training region with velocities: where the law has to hold.
  StartBox box{{2, 11}, {-1.5, 6}, {-10, 10}, {-10, 10}};
  double success_factor = 1e-2;         ///< ‖x(T)‖ ≤ success_factor·‖x0‖ ...
  double penetration_tolerance = 1e-3;  ///< ... max(C, 0) ≤ max(C*, 0) + this·r_ob² ...
  double cost_factor = 1.05;            ///< ... and J ≤ cost_factor·J*
  /// The surrogate law that replans where its data end (ReplanningClosedLoop), judged as a
  /// third law; off for a reduced plant (its plan would be the reduced model's).
  bool replan = true;
  ReplanningOptions replanning;
  /// Collocation tolerance of its online plans: looser than the training's (the plan is tracked
  /// by the LQR gain, and its mesh, hence each Newton step, is 3× smaller at 1e-4 than at 1e-6).
  double plan_tol = 1e-4;
};

/// Where the system comes from: the GST model of the config's mechanics (the default), or a
/// directory of Matrix Market files as `kfb model --export` writes them (docs/config.md).
struct ModelSourceConfig {
  std::string matrix_market;  ///< empty: the GST model
};

/// Model order reduction of the GST body (docs/math/model-reduction.md): off by default. When
/// enabled, the offline pipeline (LQR, open loops, data, surrogate) runs on the reduced model and
/// every closed loop on the full-order plant, the law acting on the projected state.
struct ReductionConfig {
  bool enabled = false;
  std::string method = "craig-bampton";  ///< the only method so far
  /// r, the fixed-interface modes kept; unset: the smallest r whose neglected effective mass
  /// (CraigBamptonReductionTpl::neglectedEffectiveMass) is at most `tol`.
  std::optional<int> modes;
  std::optional<double> tol;  ///< in (0, 1); unset: kDefaultTol (exclusive with `modes`)
  /// 90 % of the effective mass kept: the structural-dynamics rule of thumb. It gives r = 6 at
  /// N = 116 and 12 at N = 420 (docs/math/model-reduction.md).
  static constexpr double kDefaultTol = 0.1;
  /// The most modes `tol` may pick (a reduced open-loop solve grows as r³: 30 s at r = 80).
  static constexpr int kMaxModesFromTol = 80;
  double tolerance() const { return tol.value_or(kDefaultTol); }
};

/// Everything a config file can set. Every key is optional and defaults to docs/benchmark.md.
struct Config {
  ModelSourceConfig model;
  GstParametersTpl<double> gst;
  PipelineConfig pipeline;
  RobustnessConfig robustness;
  CoverageConfig coverage;
  ReductionConfig reduction;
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
/// \brief The success rule of Table 1 and kfb robustness: robustness.success_factor, and
/// robustness.penetration_tolerance·r_ob² as the penetration allowance.
ClosedLoopVerdictRuleTpl<double> verdictRule(const Config& config);
/// \brief The success rule of kfb coverage: the same from the coverage keys, and the cost within
/// coverage.cost_factor of the optimum's.
ClosedLoopVerdictRuleTpl<double> coverageRule(const Config& config);

}  // namespace kfb::cli

#endif  // KFB_CLI_CONFIG_HPP_
