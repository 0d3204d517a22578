// SPDX-License-Identifier: BSD-3-Clause
// The kfb subcommands; each returns its JSON summary.
#ifndef KFB_CLI_COMMANDS_HPP_
#define KFB_CLI_COMMANDS_HPP_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"

namespace kfb::cli {

struct Options {
  std::string config_path;      ///< empty: the default config
  std::string export_dir;       ///< empty: no export
  std::string x0;               ///< "dx,dy,vx,vy" or N comma-separated numbers
  bool no_obstacle = false;     ///< open-loop: the LQ problem without penalty
  double tol = 1e-6;            ///< open-loop: collocation relative tolerance
  int order = 4;                ///< open-loop: 4 (3-stage Lobatto IIIA) or 6 (4-stage)
  std::string out_csv;          ///< open-loop: trajectory CSV (empty: none)
  int max_nodes = 0;            ///< open-loop: collocation mesh cap (0: the solver's default)
  bool write_failed = false;    ///< open-loop: write the CSV of a solve that did not converge too
  bool all_strategies = false;  ///< open-loop: try every strategy, keep the cheapest
  int threads = 0;              ///< open-loop: threads of the solve (0: all cores; it uses two)
  std::vector<std::string> anchors;  ///< open-loop: further anchors of the start homotopy
};

/// A command whose result failed numerically (an open loop that did not converge, training
/// solves that failed) sets this key in its JSON to a one-line reason; kfb then prints the JSON
/// as usual, the reason on stderr, and exits 3.
inline constexpr const char* kFailureKey = "failure";

struct Plant;

/// \brief The solver settings of `kfb open-loop` (and of the Python module's open_loop): the
/// collocation tolerance, order 4 or 6, with or without the obstacle, the mesh cap (0: the
/// solver's default) and whether to try every strategy. \throws InvalidArgument naming the
/// setting out of range
OpenLoopOptionsTpl<double> openLoopSettings(
    double tol, int order, bool with_obstacle, int max_nodes, bool all_strategies);
/// \brief The start homotopy's anchors for x0: the same configuration at rest (where the plant has
/// a shorthand), then `extra`.
std::vector<Eigen::VectorXd> homotopyAnchors(const Plant& plant,
                                             const Eigen::VectorXd& x0,
                                             std::vector<Eigen::VectorXd> extra);

/// The LQR of the model, with a progress line while the dense Riccati solve runs.
LqrTpl<double> solveLqr(const DescriptorOcpTpl<double>& ocp);

nlohmann::json runConfig();
nlohmann::json runModel(const Options& options);
nlohmann::json runLqr(const Options& options);
nlohmann::json runOpenLoop(const Options& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_COMMANDS_HPP_
