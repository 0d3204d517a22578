// SPDX-License-Identifier: BSD-3-Clause
// kfb closed-loop: simulate the GST model under the surrogate or the LQR law.
#ifndef KFB_CLI_CLOSED_LOOP_COMMAND_HPP_
#define KFB_CLI_CLOSED_LOOP_COMMAND_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include "kfb/feedback/closed-loop.hpp"

namespace kfb::cli {

struct ClosedLoopCommandOptions {
  std::string config_path;   ///< empty: the default config
  std::string surrogate;     ///< .kfbs file (exclusive with law == "lqr")
  std::string law;           ///< "lqr" or empty
  std::string x0;            ///< "dx,dy,vx,vy" or N numbers
  std::string reference;     ///< trajectory CSV on the same grid (e.g. from kfb open-loop)
  std::string out_csv;       ///< t, x, u on the grid (empty: none)
  bool no_obstacle = false;  ///< metrics without the penalty
  bool replan = false;       ///< the surrogate law that replans where its data end
  double rel_tol = 1e-6, abs_tol = 1e-8;
  std::string method = "bdf";
  std::string newton_solver = "auto";
};

nlohmann::json runClosedLoop(const ClosedLoopCommandOptions& options);

/// \brief "bdf" or "adams". \throws InvalidArgument naming `option` (e.g. "--method")
ClosedLoopOptions::Method closedLoopMethod(const std::string& name, const std::string& option);
/// \brief "auto", "dense" or "krylov". \throws InvalidArgument naming `option`
ClosedLoopOptions::NewtonSolver newtonSolver(const std::string& name, const std::string& option);

}  // namespace kfb::cli

#endif  // KFB_CLI_CLOSED_LOOP_COMMAND_HPP_
