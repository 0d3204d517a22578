// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_MULTI_STAGE_TRAINER_HPP_
#define KFB_KERNELS_MULTI_STAGE_TRAINER_HPP_

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/gamma-cross-validation.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/kernels/vkoga.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief How one stage of a multi-stage surrogate is fitted: its kernel, its γ (fixed, or
/// chosen by k-fold cross-validation over a grid) and the VKOGA settings (budget, rule,
/// tolerances, threads).
template <typename Scalar>
struct StageSpecTpl {
  std::string name = "stage";  ///< for reports and progress ("stage 2")
  KernelType kernel = KernelType::kLinear;
  /// γ of a kernel with a Gaussian factor, used when gamma_grid is empty (> 0 then).
  Scalar gamma = Scalar(0);
  /// Non-empty: γ is the grid's value of least cross-validated RMS error (GammaCrossValidationTpl).
  std::vector<Scalar> gamma_grid;
  Eigen::Index folds = 5;  ///< folds of the cross-validation (≥ 2; only with a gamma_grid)
  /// The stage's input map L (r × d, finite): the stage is fitted, cross-validated and evaluated
  /// in z = Lx (KernelExpansionTpl). Empty: none.
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> input_map;
  /// VKOGA's settings for the stage's fit and the cross-validation's fold fits; its progress
  /// callback is not used (the trainer reports progress).
  VkogaOptionsTpl<Scalar> vkoga;

  /// \throws InvalidArgument naming the field out of range (a γ for the linear kernel, none for
  /// the others, fewer than two folds for a grid, a bad VKOGA option, a non-finite input map).
  void validate() const;
};

/// \brief What fitting one stage gave.
template <typename Scalar>
struct StageReportTpl {
  explicit StageReportTpl(StageSpecTpl<Scalar> spec_, VkogaResultTpl<Scalar> fit_)
      : spec(std::move(spec_)), fit(std::move(fit_)) {}
  StageSpecTpl<Scalar> spec;
  /// The cross-validation curve, if γ was chosen on a grid.
  std::optional<GammaCrossValidationResultTpl<Scalar>> cross_validation;
  /// max ‖y − s(x)‖₂ over the stage's data with the stages before it: what this stage fitted.
  Scalar max_residual_before = Scalar(0);
  /// The kernel (with the γ used) is fit.expansion.kernel(); fit.expansion carries the spec's
  /// input map.
  VkogaResultTpl<Scalar> fit;
  double seconds = 0;  ///< cross-validation and fit
};

/// \brief Builds a multi-stage surrogate stage by stage (paper section 4): each stage is fitted
/// by VKOGA to the residual y − s(x) of the stages before it on its own data — the LQR-stage
/// samples for the linear stage, the obstacle samples for the linear×Gaussian one — after
/// choosing its γ by cross-validation if its spec gives a grid.
///
/// \code
/// MultiStageTrainer trainer(n, n);
/// trainer.addStage(linear_spec, lqr.x, lqr.y);
/// trainer.addStage(lingauss_spec, obstacle.x, obstacle.y, obstacle.trajectory);
/// const MultiStageSurrogate& s = trainer.surrogate();
/// \endcode
template <typename Scalar_>
class MultiStageTrainerTpl {
 public:
  using Scalar = Scalar_;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using StageSpec = StageSpecTpl<Scalar>;
  using StageReport = StageReportTpl<Scalar>;
  using Surrogate = MultiStageSurrogateTpl<Scalar>;
  /// Called with what is being done ("stage 2: cross-validating gamma"), steps done and total.
  using Progress =
      std::function<void(const std::string& activity, Eigen::Index done, Eigen::Index total)>;

  /// \brief Starts from the zero surrogate R^d → R^q.
  MultiStageTrainerTpl(Eigen::Index input_dim, Eigen::Index output_dim);
  /// \brief Starts from `base`: its stages are kept and the next stage fits its residual.
  explicit MultiStageTrainerTpl(Surrogate base);

  /// \brief Fits one more stage to y − s(x) on the points x, y and appends it.
  /// \param[in] spec the stage's kernel, γ (or γ grid) and VKOGA settings
  /// \param[in] x N × d \param[in] y N × q
  /// \param[in] groups empty, or one id per point (trajectory ids): the cross-validation's folds
  /// never split a group
  /// \param[in] progress optional
  /// \return the stage's report (valid until the next addStage(); reports() keeps them all)
  /// \throws InvalidArgument for a bad spec or data that do not fit
  const StageReport& addStage(const StageSpec& spec,
                              const Eigen::Ref<const MatrixXs>& x,
                              const Eigen::Ref<const MatrixXs>& y,
                              const std::vector<long long>& groups = {},
                              const Progress& progress = {});

  const Surrogate& surrogate() const { return surrogate_; }
  /// One report per stage added by this trainer, in order.
  const std::vector<StageReport>& reports() const { return reports_; }

 private:
  Surrogate surrogate_;
  std::vector<StageReport> reports_;
};

}  // namespace kfb

#include "kfb/kernels/multi-stage-trainer.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::StageSpecTpl)
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::MultiStageTrainerTpl)

#endif  // KFB_KERNELS_MULTI_STAGE_TRAINER_HPP_
