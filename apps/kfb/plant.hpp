// SPDX-License-Identifier: BSD-3-Clause
// The system a kfb command runs on: the GST model the config describes, or a descriptor system
// the user brings as a directory of Matrix Market files (config model.matrix_market), in the
// layout `kfb model --export DIR` writes.
#ifndef KFB_CLI_PLANT_HPP_
#define KFB_CLI_PLANT_HPP_

#include <memory>
#include <optional>
#include <string>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/projected-feedback-law.hpp"
#include "kfb/fem/craig-bampton-reduction.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/state-constraints.hpp"
#include "kfb/training/closed-loop-aggregation.hpp"
#include "start-state.hpp"

namespace kfb::cli {

/// \brief What a reduced plant reduces: the basis and the full-order problem every closed loop
/// runs on (config `reduction`, docs/math/model-reduction.md).
struct PlantReduction {
  CraigBamptonReductionTpl<double> basis;
  /// The full-order problem and the basis's maps between the states (diag(T, T), diag(P, P)).
  std::shared_ptr<const FullOrderPlant> full_plant;
  StartShorthand full_shorthand;
  /// method, coordinates, modes (and whether from reduction.modes or .tol), N, reduced_N, the
  /// error indicators and key (a hash of the mechanics): what every summary reports; its
  /// reductionIdentity() is the coordinates tag of its surrogates.
  nlohmann::json description;
};

/// \brief A problem and how its start states may be written.
struct Plant {
  /// The problem the offline steps solve (LQR, open loops, data, surrogate); with a reduction,
  /// the reduced one, in its coordinates.
  DescriptorOcpTpl<double> ocp;
  std::optional<StartShorthand> shorthand;  ///< none: starts are given in full (N entries)
  std::string source;                       ///< "the GST model" or "matrix_market 'DIR'"
  /// What a training start must satisfy strictly: for the GST the ball on every node of the body
  /// (clamped ones too), for an imported model its own constraints; null: nothing.
  SharedStateConstraints<double> start_constraints;
  /// The reduction `ocp` is of; null: `ocp` is the model itself.
  std::shared_ptr<const PlantReduction> reduction;
  /// Whether this is the GST model of the config (its figures and test starts apply).
  bool isGst() const { return source == kGstSource; }
  /// The problem closed loops run on: the full-order model (`ocp` unless reduced).
  const DescriptorOcpTpl<double>& closedLoopOcp() const;
  /// States of `ocp` (columns) as states of closedLoopOcp(): lifted by the reduction's basis.
  Eigen::MatrixXd lift(const Eigen::MatrixXd& states) const;
  /// States of closedLoopOcp() (columns) in the coordinates of `ocp`: projected, z = W x.
  Eigen::MatrixXd project(const Eigen::MatrixXd& states) const;
  /// The reduction's description, or "none": the "reduction" entry of every JSON summary.
  nlohmann::json reductionJson() const;
  /// The surrogate coordinates tag of `ocp` (saveSurrogate): empty for the model's own state.
  std::string coordinates() const;
  /// \throws InvalidArgument naming `file` if a surrogate of tag `coordinates` is not of `ocp`
  void requireSurrogateOf(const std::string& coordinates, const std::string& file) const;
  /// \brief The shorthand, which the training grid and the named test starts need.
  /// \throws InvalidArgument naming `what` and problem.json's `start_shorthand` if there is none
  const StartShorthand& requireShorthand(const std::string& what) const;

  static constexpr const char* kGstSource = "the GST model";
};

/// \brief A law of `plant.ocp` as it acts in closed loops: itself, or through the reduction's
/// projection z = W x on the full-order state (ProjectedFeedbackLaw).
class ClosedLoopLaw {
 public:
  /// \param[in] law kept by reference: it must outlive this object
  ClosedLoopLaw(const Plant& plant, const FeedbackLaw& law);
  const FeedbackLaw& operator*() const { return projected_ ? *projected_ : law_; }

 private:
  const FeedbackLaw& law_;
  std::unique_ptr<ProjectedFeedbackLaw> projected_;
};

/// \brief What of a reduction's description (Plant::reductionJson()) fixes its coordinates:
/// method, coordinates, modes, N, reduced_N and the key of the mechanics — not the indicators or
/// how r was chosen. "none" stays "none".
nlohmann::json reductionIdentity(const nlohmann::json& description);

/// \brief The surrogate in `file`, checked to be of `plant.ocp`'s coordinates.
/// \throws FileError as loadSurrogate(); InvalidArgument if it is of other coordinates
MultiStageSurrogateTpl<double> loadSurrogateOf(const Plant& plant, const std::string& file);

/// \brief The plant of the config: the imported system if model.matrix_market is set, else the
/// GST model (assembled with the notes and stage of assembleModel()), reduced if
/// reduction.enabled.
/// \throws FileError, InvalidArgument naming the file and what is wrong
Plant loadPlant(const Config& config);
/// \brief The plant of a GST model: makeGstOcp(), its rigid-translation shorthand, its body
/// obstacle as the start constraints.
Plant gstPlant(const GstModelTpl<double>& model);
/// \brief The reduced plant of a GST model: makeReducedGstOcp() on the Craig–Bampton reduction
/// with `modes` modes, the shorthand through the basis (exact: a rigid translation is in its
/// range), the body obstacle through the basis as the start constraints.
/// `key` identifies the mechanics the model is of (in its description and coordinates tag).
/// \throws InvalidArgument as reduceGstModel()
Plant reducedGstPlant(const GstModelTpl<double>& model,
                      const ReductionConfig& reduction,
                      const std::string& key);
/// \brief Reads DIR/{E,A,D,Q,R}.mtx, DIR/problem.json (N, horizon, optional obstacle and
/// start_shorthand) and, with an obstacle, DIR/obstacle.csv.
Plant importPlant(const std::string& dir);
/// \brief Writes the GST model's problem into `dir` in the layout importPlant() reads.
void exportGstPlant(const GstModelTpl<double>& model, const std::string& dir);
/// \brief The start state `--x0` of a plant in the coordinates of `plant.ocp`: its shorthand
/// dx,dy,vx,vy (if it has one) or all N entries (of the full-order state, projected if reduced).
/// \throws InvalidArgument naming `option`
Eigen::VectorXd parseStartState(const std::string& text,
                                const Plant& plant,
                                const std::string& option = "--x0");

}  // namespace kfb::cli

#endif  // KFB_CLI_PLANT_HPP_
