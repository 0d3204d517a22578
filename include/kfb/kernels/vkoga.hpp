// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_VKOGA_HPP_
#define KFB_KERNELS_VKOGA_HPP_

#include <algorithm>
#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "kfb/kernels/fwd.hpp"
#include "kfb/kernels/kernel-expansion.hpp"
#include "kfb/kernels/kernel.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Greedy selection rule of VKOGA.
enum class SelectionRule {
  kF,   ///< f-greedy: argmax ‖r_n(x)‖² (the default; the paper's choice)
  kP,   ///< P-greedy: argmax P_n(x)² (data independent)
  kFP,  ///< f/P-greedy: argmax ‖r_n(x)‖² / P_n(x)² (largest native-norm gain)
};
/// "f", "p" or "fp".
std::string toString(SelectionRule rule);
/// \throws InvalidArgument naming `rule` unless the name is f, p or fp.
SelectionRule selectionRuleFromString(const std::string& name);

/// \brief Why a VKOGA run stopped.
enum class VkogaStop {
  kMaxCenters,    ///< the centre budget is used up (or every point is a centre)
  kResidualTol,   ///< max ‖r(x)‖₂ over the non-centres ≤ residual_tol
  kPowerTol,      ///< max P(x)² over the non-centres ≤ power_tol · max k(x, x)
  kNoCandidates,  ///< every remaining point was rejected by the pivot guard
};
std::string toString(VkogaStop stop);

/// \brief Options of VkogaTpl::fit().
template <typename Scalar>
struct VkogaOptionsTpl {
  SelectionRule rule = SelectionRule::kF;
  /// Centre budget (≥ 1; capped at the number of points).
  Eigen::Index max_centers = 100;
  /// Stop when max over the non-centres of ‖r(x)‖₂ (absolute, not squared) ≤ residual_tol (≥ 0).
  Scalar residual_tol = Scalar(1e-10);
  /// Stop when max over the non-centres of P(x)² ≤ power_tol · max_x k(x, x) (relative, ≥ 0).
  Scalar power_tol = Scalar(1e-12);
  /// Pivot guard: a selected point whose freshly computed P(x*)² ≤ pivot_tol · k(x*, x*) is
  /// numerically in the span of the centres (a duplicate, or the linear kernel past its rank);
  /// it is excluded and the next best point is taken, so no coefficient blows up (in [0, 1)).
  /// The guard also rejects P(x*)² below 1000 times its rounding level,
  /// eps (√k(x*, x*) + Σⱼ |wⱼ| √k(cⱼ, cⱼ))² with w = K(X_n, X_n)⁻¹ k(X_n, x*): with nearly
  /// dependent centres a relative tolerance alone passes pivots that are rounding noise.
  Scalar pivot_tol = Scalar(1e-10);
  /// A step whose new direction is small, P(x*)² < reorthogonalization_tol · k(x*, x*), gets a
  /// second Gram–Schmidt pass (one more GEMV) so that round-off cannot accumulate in the basis
  /// (in [0, 1]; 0: never, 1: always).
  Scalar reorthogonalization_tol = Scalar(1e-2);
  /// Regularisation λ ≥ 0: the result interpolates (K + λI)α = Y on the centres.
  Scalar regularization = Scalar(0);
  /// Relative noise above a reference (≥ 0; 0: off). With y_ref > 0 point i is taken to carry
  /// noise of level σ_i = max(1, ‖W y_i‖₂ / y_ref) (W = output_weights, or I), as samples whose
  /// size spans orders of magnitude do (costates of size e^{βC} near a penalised obstacle):
  /// its ridge is λσ_i², so the result solves (K + λΣ²)α = Y on the centres, and the greedy
  /// selection and the residual_tol stop measure ‖W r(x_i)‖₂ / σ_i. Samples up to y_ref
  /// keep λ and their residual as they are.
  Scalar noise_reference = Scalar(0);
  /// Empty, or one base noise level σ⁰_i > 0 (finite) per point, for data of known unequal
  /// accuracy: point i's level becomes σ_i = σ⁰_i · max(1, ‖W y_i‖₂ / y_ref) (σ⁰_i with
  /// noise_reference 0), with the ridge λσ_i² and the selection's ‖W r(x_i)‖₂ / σ_i as above — a
  /// point of σ⁰ < 1 is fitted more closely and chosen sooner. fit() checks the size.
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> noise_levels;
  /// Threads for the per-step work (0: OpenMP's default, i.e. all cores). The points are
  /// split into fixed blocks whatever the thread count, so the result is bit-identical for
  /// any number of threads.
  int threads = 0;
  /// Empty, or a q' × q matrix W (finite): the greedy selection and the residual_tol stop then
  /// measure ‖W r(x)‖₂ instead of ‖r(x)‖₂ — e.g. W = M, the feedback law's control map
  /// −½R⁻¹B̃ᵀ, so that centres go where the control the residual causes is largest. The fit
  /// still interpolates all q outputs on the centres; Result::max_residual stays ‖r‖₂.
  Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic> output_weights;
  /// Called after every step with (centres so far, max_centers).
  std::function<void(Eigen::Index, Eigen::Index)> progress;

  /// \throws InvalidArgument naming the option out of range.
  void validate() const;
  /// \throws InvalidArgument, prefixed by `who`, unless noise_levels is empty or has one
  /// entry per point of a fit on `points` points.
  void requireNoiseLevelsFor(Eigen::Index points, const std::string& who) const;
};

/// \brief One greedy step: the point chosen and the state before it was added.
template <typename Scalar>
struct VkogaStepTpl {
  Eigen::Index index;  ///< row of X that became the centre
  /// Max over the non-centres of ‖r_n(x)‖₂ before the step, in the selection's norm: ‖W r‖₂
  /// with output_weights, divided by σᵢ with noise_reference or noise_levels.
  Scalar max_residual;
  Scalar max_power;       ///< max over the non-centres of P_n(x) before the step
  Scalar selected_power;  ///< P_n(x*) of the chosen point (fresh, from its new basis column)
};

/// \brief The result of a VKOGA run.
template <typename Scalar>
struct VkogaResultTpl {
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  explicit VkogaResultTpl(KernelExpansionTpl<Scalar> fitted) : expansion(std::move(fitted)) {}
  KernelExpansionTpl<Scalar> expansion;  ///< s(x) = Σ αⱼ k(x, x_{iⱼ})
  std::vector<Eigen::Index> centers;     ///< rows of X chosen, in order
  std::vector<VkogaStepTpl<Scalar>> history;
  VkogaStop stop = VkogaStop::kMaxCenters;
  std::string message;  ///< the stop reason in words, with the numbers
  /// Final max ‖r(x)‖₂ over the points that are not centres (all points when interpolating,
  /// where r vanishes at the centres; with a ridge a centre's own misfit is λᵢαᵢ).
  Scalar max_residual = Scalar(0);
  Scalar max_power = Scalar(0);  ///< final max P(x) over the non-centres
  /// max over the centres of ‖((K + λI)α − Y)ⱼ‖₂, with s = Kα evaluated from the coefficients
  /// as its users evaluate it: rounding near 0 for a well-conditioned fit, large where nearly
  /// dependent centres make α huge and the sum Σ αⱼ k(x, cⱼ) cancel (max_residual, from the
  /// Newton basis, does not see that).
  Scalar center_error = Scalar(0);
  MatrixXs newton_coefficients;  ///< c (n × q): s = Σ cⱼ vⱼ in the Newton basis
  /// V(X_n) (n × n): the Newton basis at the centres, row j at centre j. Lower triangular up to
  /// rounding (vⱼ vanishes at the earlier centres) with K(X_n, X_n) + λI = V(X_n) V(X_n)ᵀ.
  MatrixXs basis_at_centers;
  Eigen::Index rejected_points = 0;         ///< points excluded by the pivot guard
  Eigen::Index reorthogonalized_steps = 0;  ///< steps that needed a second Gram–Schmidt pass
  std::size_t memory_bytes = 0;             ///< working memory of the run (Newton basis etc.)
  double seconds = 0;
};

/// \brief The vectorial kernel orthogonal greedy algorithm (Wirtz & Haasdonk 2013) for data
/// X ∈ R^{N×d}, Y ∈ R^{N×q}: greedy centre selection with an incremental Newton basis.
///
/// Step n → n+1 picks x* by the rule, forms the new Newton basis column
/// v = (k(X, x*) − V V(x*)ᵀ)/P_n(x*) on all points, and updates the residual r ← r − v cᵀ
/// (c = r(x*)/P_n(x*)) and the squared power function P² ← P² − v². At the end
/// α = L⁻ᵀ c with L = V(X_n) lower triangular, so that K(X_n, X_n) + λI = L Lᵀ.
///
/// Each step is one pass over the points, fused per block of rows: the kernel column, the GEMV
/// with the basis, the residual and power updates, and the maxima for the next selection.
/// Memory is O(N·n): the Newton basis V (N × max_centers) dominates — 8·N·n bytes, 0.45 GB for
/// N = 10⁵, n = 566 — plus the residual (N × q); time is O(N·n·(n/2 + d + q)).
/// It stays correct for positive semi-definite kernels: the pivot guard and the power
/// tolerance stop the linear kernel at its numerical rank, and duplicates are rejected.
template <typename Scalar_>
class VkogaTpl {
 public:
  using Scalar = Scalar_;
  using Kernel = KernelTpl<Scalar>;
  using Options = VkogaOptionsTpl<Scalar>;
  using Result = VkogaResultTpl<Scalar>;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  explicit VkogaTpl(Options options = Options());
  const Options& options() const { return options_; }

  /// \brief Working memory of fit() in bytes for N points, q outputs and a budget of
  /// `max_centers` (at most N are used): the Newton basis N × n (n = min(N, max_centers)), its
  /// rows at the centres n × n, the residual N × q and five vectors over the points.
  static double memoryEstimate(Eigen::Index points,
                               Eigen::Index max_centers,
                               Eigen::Index outputs) {
    const double centers = double(std::min(points, max_centers));
    return double(sizeof(Scalar)) *
               (double(points) * (centers + double(outputs) + 5.0) + centers * centers) +
           double(points);
  }

  /// \brief Fits s ≈ Y on X. \param[in] kernel the kernel k
  /// \param[in] x N × d (N ≥ 1, finite) \param[in] y N × q (finite)
  /// \throws InvalidArgument for empty, mismatched or non-finite data, or noise_levels of
  /// another size than N; MemoryLimitError if
  /// memoryEstimate() exceeds the memory limit (kfb/memory-limit.hpp).
  Result fit(const Kernel& kernel,
             const Eigen::Ref<const MatrixXs>& x,
             const Eigen::Ref<const MatrixXs>& y) const;

 private:
  Options options_;
};

}  // namespace kfb

#include "kfb/kernels/vkoga.hxx"

KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::VkogaOptionsTpl)
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::VkogaTpl)

#endif  // KFB_KERNELS_VKOGA_HPP_
