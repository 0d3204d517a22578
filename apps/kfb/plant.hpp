// SPDX-License-Identifier: BSD-3-Clause
// The system a kfb command runs on: the GST model the config describes, or a descriptor system
// the user brings as a directory of Matrix Market files (config model.matrix_market), in the
// layout `kfb model --export DIR` writes.
#ifndef KFB_CLI_PLANT_HPP_
#define KFB_CLI_PLANT_HPP_

#include <optional>
#include <string>

#include <Eigen/Core>

#include "config.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/state-constraints.hpp"
#include "start-state.hpp"

namespace kfb::cli {

/// \brief A problem and how its start states may be written.
struct Plant {
  DescriptorOcpTpl<double> ocp;
  std::optional<StartShorthand> shorthand;  ///< none: starts are given in full (N entries)
  std::string source;                       ///< "the GST model" or "matrix_market 'DIR'"
  /// What a training start must satisfy strictly: for the GST the ball on every node of the body
  /// (clamped ones too), for an imported model its own constraints; null: nothing.
  SharedStateConstraints<double> start_constraints;
  /// Whether this is the GST model of the config (its figures and test starts apply).
  bool isGst() const { return source == kGstSource; }
  /// \brief The shorthand, which the training grid and the named test starts need.
  /// \throws InvalidArgument naming `what` and problem.json's `start_shorthand` if there is none
  const StartShorthand& requireShorthand(const std::string& what) const;

  static constexpr const char* kGstSource = "the GST model";
};

/// \brief The plant of the config: the imported system if model.matrix_market is set, else the
/// GST model (assembled with the notes and stage of assembleModel()).
/// \throws FileError, InvalidArgument naming the file and what is wrong
Plant loadPlant(const Config& config);
/// \brief The plant of a GST model: makeGstOcp(), its rigid-translation shorthand, its body
/// obstacle as the start constraints.
Plant gstPlant(const GstModelTpl<double>& model);
/// \brief Reads DIR/{E,A,D,Q,R}.mtx, DIR/problem.json (N, horizon, optional obstacle and
/// start_shorthand) and, with an obstacle, DIR/obstacle.csv.
Plant importPlant(const std::string& dir);
/// \brief Writes the GST model's problem into `dir` in the layout importPlant() reads.
void exportGstPlant(const GstModelTpl<double>& model, const std::string& dir);
/// \brief The start state `--x0` of a plant: its shorthand dx,dy,vx,vy (if it has one) or all N
/// entries. \throws InvalidArgument naming `option`
Eigen::VectorXd parseStartState(const std::string& text,
                                const Plant& plant,
                                const std::string& option = "--x0");

}  // namespace kfb::cli

#endif  // KFB_CLI_PLANT_HPP_
