// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_GAMMA_CROSS_VALIDATION_HPP_
#define KFB_KERNELS_GAMMA_CROSS_VALIDATION_HPP_

#include <functional>
#include <vector>

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/kernels/vkoga.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief The cross-validation curve over the γ grid.
template <typename Scalar>
struct GammaCrossValidationResultTpl {
  std::vector<Scalar> gammas;
  /// Root mean square over all held-out points of ‖y − s(x)‖₂ (each point held out once).
  std::vector<Scalar> rms_error;
  /// Max over all held-out points of ‖y − s(x)‖₂.
  std::vector<Scalar> max_error;
  /// Mean number of centres of the fold fits.
  std::vector<Scalar> mean_centers;
  Eigen::Index best = 0;  ///< index of the smallest rms_error (first on ties)
  Scalar bestGamma() const { return gammas[static_cast<std::size_t>(best)]; }
  double seconds = 0;
};

/// \brief k-fold cross-validation of the kernel width γ for one stage fitted by VKOGA.
///
/// Folds are formed from groups when the caller gives them — for trajectory data the
/// trajectory ids, so that a trajectory is never both trained on and tested against (its
/// neighbouring samples would make the estimate optimistic) — and otherwise from the point
/// index modulo the number of folds. Distinct groups, in increasing order, go to folds
/// 0, 1, …, k−1, 0, … . The result is deterministic.
template <typename Scalar_>
class GammaCrossValidationTpl {
 public:
  using Scalar = Scalar_;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Result = GammaCrossValidationResultTpl<Scalar>;

  /// \param[in] options the VKOGA options of every fold fit  \param[in] folds k ≥ 2
  GammaCrossValidationTpl(VkogaOptionsTpl<Scalar> options, Eigen::Index folds = 5);

  /// \param[in] type a kernel with a γ (gauss or lingauss)  \param[in] gammas the grid (> 0)
  /// \param[in] x N × d  \param[in] y N × q  \param[in] groups empty, or one id per point
  /// \param[in] progress optional, called with (fits done, fits in all)
  /// \throws InvalidArgument for a bad grid, a kernel without γ, fewer groups than folds.
  Result run(KernelType type,
             const std::vector<Scalar>& gammas,
             const Eigen::Ref<const MatrixXs>& x,
             const Eigen::Ref<const MatrixXs>& y,
             const std::vector<long long>& groups = {},
             const std::function<void(Eigen::Index, Eigen::Index)>& progress = {}) const;

  /// \brief The fold of each point (values in [0, k)), as run() forms them.
  std::vector<Eigen::Index> foldsOf(Eigen::Index num_points,
                                    const std::vector<long long>& groups) const;

 private:
  VkogaOptionsTpl<Scalar> options_;
  Eigen::Index folds_;
};

}  // namespace kfb

#include "kfb/kernels/gamma-cross-validation.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::GammaCrossValidationTpl)

#endif  // KFB_KERNELS_GAMMA_CROSS_VALIDATION_HPP_
