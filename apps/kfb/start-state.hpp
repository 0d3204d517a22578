// SPDX-License-Identifier: BSD-3-Clause
// Parsing of a start state given on the command line.
#ifndef KFB_CLI_START_STATE_HPP_
#define KFB_CLI_START_STATE_HPP_

#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/data/start-shorthand.hpp"
#include "kfb/fem/gst-model.hpp"

namespace kfb::cli {

/// Largest magnitude of a start-state entry the CLI accepts. The benchmark's lengths and speeds
/// are O(1)–O(10); beyond 1e6 the squared distances of the obstacle constraints and the cost
/// (x'Qx ~ 1e12·N) leave the range where a tolerance of 1e-6 means anything, and near 1e154
/// they overflow. A start that large is a typo, not a problem to solve.
inline constexpr double kMaxStartMagnitude = 1e6;

/// \brief "dx,dy,vx,vy" (with a shorthand) or all n entries of x0, comma-separated, each finite
/// with |value| <= kMaxStartMagnitude. \throws kfb::InvalidArgument naming `option` and what was
/// wrong.
Eigen::VectorXd parseStartState(const std::string& text,
                                Eigen::Index n,
                                const std::optional<StartShorthand>& shorthand,
                                const std::string& option = "--x0");
/// \brief The same for the GST model (a rigid translation, docs/benchmark.md §5).
Eigen::VectorXd parseStartState(const std::string& text, const GstModelTpl<double>& model);

}  // namespace kfb::cli

#endif  // KFB_CLI_START_STATE_HPP_
