// SPDX-License-Identifier: BSD-3-Clause
// Parsing of a start state given on the command line.
#ifndef KFB_CLI_START_STATE_HPP_
#define KFB_CLI_START_STATE_HPP_

#include <string>

#include <Eigen/Core>

#include "kfb/fem/gst-model.hpp"

namespace kfb::cli {

/// \brief "dx,dy,vx,vy" (a rigid translation, gst-model.md §5) or all N entries of x0,
/// comma-separated. \throws kfb::InvalidArgument naming `--x0` and what was wrong.
Eigen::VectorXd parseStartState(const std::string& text, const GstModelTpl<double>& model);

}  // namespace kfb::cli

#endif  // KFB_CLI_START_STATE_HPP_
