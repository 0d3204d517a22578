// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_VKOGA_HXX_
#define KFB_KERNELS_VKOGA_HXX_

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#ifdef _OPENMP
#include <omp.h>
#endif

#include "kfb/errors.hpp"
#include "kfb/memory-advice.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

inline std::string toString(SelectionRule rule) {
  switch (rule) {
    case SelectionRule::kF:
      return "f";
    case SelectionRule::kP:
      return "p";
    case SelectionRule::kFP:
      return "fp";
  }
  return "unknown";
}

inline SelectionRule selectionRuleFromString(const std::string& name) {
  if (name == "f") return SelectionRule::kF;
  if (name == "p") return SelectionRule::kP;
  if (name == "fp") return SelectionRule::kFP;
  throw InvalidArgument("rule = \"" + name + "\" is unknown: expected f, p or fp");
}

inline std::string toString(VkogaStop stop) {
  switch (stop) {
    case VkogaStop::kMaxCenters:
      return "max_centers";
    case VkogaStop::kResidualTol:
      return "residual_tol";
    case VkogaStop::kPowerTol:
      return "power_tol";
    case VkogaStop::kNoCandidates:
      return "no_candidates";
  }
  return "unknown";
}

template <typename Scalar>
void VkogaOptionsTpl<Scalar>::validate() const {
  if (max_centers < 1) internal::throwOutOfRange("max_centers", max_centers, "an integer >= 1");
  requireNonNegative("residual_tol", residual_tol);
  requireNonNegative("power_tol", power_tol);
  if (!(reorthogonalization_tol >= Scalar(0) && reorthogonalization_tol <= Scalar(1)))
    internal::throwOutOfRange("reorthogonalization_tol", reorthogonalization_tol,
                              "a number in [0, 1]");
  if (!(pivot_tol >= Scalar(0) && pivot_tol < Scalar(1)))
    internal::throwOutOfRange("pivot_tol", pivot_tol, "a number in [0, 1)");
  requireNonNegative("regularization", regularization);
  requireNonNegative("noise_reference", noise_reference);
  for (Eigen::Index i = 0; i < noise_levels.size(); ++i)
    if (!(std::isfinite(noise_levels(i)) && noise_levels(i) > Scalar(0)))
      requirePositive("noise_levels[" + std::to_string(i) + "]", noise_levels(i));
  if (threads < 0) internal::throwOutOfRange("threads", threads, "an integer >= 0 (0: all cores)");
  requireAllFinite("output_weights", output_weights);
}

template <typename Scalar>
void VkogaOptionsTpl<Scalar>::requireNoiseLevelsFor(Eigen::Index points,
                                                    const std::string& who) const {
  if (noise_levels.size() != 0 && noise_levels.size() != points)
    throw InvalidArgument(who + ": noise_levels has " + std::to_string(noise_levels.size()) +
                          " entries, expected one per point (" + std::to_string(points) + ")");
}

template <typename Scalar>
VkogaTpl<Scalar>::VkogaTpl(Options options) : options_(std::move(options)) {
  options_.validate();
}

namespace internal {

/// The working arrays of one VKOGA run. Points are columns of the residual (q × N) so that a
/// point's q values are contiguous for its norm.
template <typename Scalar>
struct VkogaWorkspace {
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  enum State : unsigned char { kCandidate = 0, kCenter = 1, kRejected = 2 };

  MatrixXs basis;          // V, N × n_max: Newton basis on all points
  MatrixXs lower;          // L = V(X_n), n_max × n_max: row j stored when centre j is accepted
  MatrixXs residual;       // R, q × N
  VectorXs residual2;      // ‖R(:, i)‖² (‖W R(:, i)‖² with output weights)
  VectorXs power2;         // P_n(x_i)² by the cumulative update
  VectorXs diagonal;       // k(x_i, x_i)
  VectorXs squared_norms;  // ‖x_i‖²
  VectorXs noise2;         // σ_i² of noise_reference and noise_levels (empty: σ_i = 1)
  std::vector<unsigned char> state;

  std::size_t bytes() const {
    const auto scalars = basis.size() + lower.size() + residual.size() + residual2.size() +
                         power2.size() + diagonal.size() + squared_norms.size() + noise2.size();
    return sizeof(Scalar) * static_cast<std::size_t>(scalars) + state.size();
  }
};

/// Maxima over one block of points, for the stop tests and the next selection.
template <typename Scalar>
struct VkogaScan {
  Scalar f_max = 0, p_max = 0, best_value = -std::numeric_limits<Scalar>::infinity();
  Eigen::Index best = -1;
  /// Merges the scan of a later block: ties go to the earlier block (the smaller index).
  void merge(const VkogaScan& later) {
    f_max = std::max(f_max, later.f_max);
    p_max = std::max(p_max, later.p_max);
    if (later.best_value > best_value) best_value = later.best_value, best = later.best;
  }
};

/// Fixed blocks of rows: the unit of parallel work and of the reduction order, so that results
/// do not depend on the thread count. 2048 rows keep a block's residual (q × 2048) in L2.
inline constexpr Eigen::Index kVkogaBlockRows = 2048;

/// A fresh P(x*)² within this factor of its rounding level (VkogaRun::roundingLevel) is too
/// inaccurate to divide by: a pivot known to a relative δ spoils the later basis by about δ
/// k(x, x), so that later steps see P² of that size where the true one is zero. Measured, the
/// pivots of the pipeline's fits lie 3·10⁴ times above their level or more, the spurious ones
/// past the linear kernel's rank below 1/5 of it.
inline constexpr double kRoundingMargin = 1000;

/// One VkogaTpl::fit(): the workspace and the greedy loop's state, and the steps of a greedy
/// iteration — select (the merged block scans, or a stop), form the new direction, reject it by
/// the pivot guard or accept it (update the residual and the power function) — and finish (the
/// coefficients α from the Newton basis).
template <typename Scalar>
class VkogaRun {
 public:
  using Index = Eigen::Index;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Workspace = VkogaWorkspace<Scalar>;
  using Scan = VkogaScan<Scalar>;
  using Result = VkogaResultTpl<Scalar>;

  VkogaRun(const VkogaOptionsTpl<Scalar>& options,
           const KernelTpl<Scalar>& kernel,
           const Eigen::Ref<const MatrixXs>& x,
           const Eigen::Ref<const MatrixXs>& y)
      : options_(options), kernel_(kernel), x_(x), y_(y), n_points_(x.rows()) {
    requireData(y);
    n_max_ = std::min(options_.max_centers, n_points_);
    requireMemory("VKOGA: the Newton basis for " + std::to_string(n_points_) +
                      " points and max_centers = " + std::to_string(n_max_) +
                      " (lower max_centers or the number of points)",
                  VkogaTpl<Scalar>::memoryEstimate(n_points_, n_max_, y.cols()));
    allocate(y);
    n_blocks_ = (n_points_ + kVkogaBlockRows - 1) / kVkogaBlockRows;
    scans_.resize(static_cast<std::size_t>(n_blocks_));
    for (Index b = 0; b < n_blocks_; ++b) scanBlock(b);
    newton_.resize(n_max_, y.cols());
    centers_.reserve(static_cast<std::size_t>(n_max_));
    message_.precision(6);
#ifdef _OPENMP
    threads_ = options_.threads > 0 ? options_.threads : omp_get_max_threads();
#endif
  }

  Result run() {
    // Each step selects the best point of the merged block scans, unless a stop criterion holds.
    for (Scan all = merged(); !stopped(all); all = merged()) {
      const Index best = all.best;
      newDirection(best);
      if (!passesPivotGuard(best)) continue;
      accept(best, all);
      if (options_.progress) options_.progress(n_, n_max_);
    }
    return finish();
  }

 private:
  void requireData(const Eigen::Ref<const MatrixXs>& y) const {
    if (n_points_ < 1) throw InvalidArgument("VKOGA: the data set is empty (0 points)");
    if (x_.cols() < 1 || y.cols() < 1)
      throw InvalidArgument("VKOGA: points or values of dimension 0");
    const auto& w = options_.output_weights;
    if (w.size() != 0 && w.cols() != y.cols())
      throw InvalidArgument("VKOGA: output_weights has " + std::to_string(w.cols()) +
                            " columns, expected one per output (" + std::to_string(y.cols()) + ")");
    if (y.rows() != n_points_)
      throw InvalidArgument("VKOGA: " + std::to_string(n_points_) + " points but " +
                            std::to_string(y.rows()) + " values");
    options_.requireNoiseLevelsFor(n_points_, "VKOGA");
    requireAllFinite("VKOGA: X", x_);
    requireAllFinite("VKOGA: Y", y);
  }

  void allocate(const Eigen::Ref<const MatrixXs>& y) {
    ws_.basis.resize(n_points_, n_max_);
    ws_.lower.resize(n_max_, n_max_);
    ws_.residual = y.transpose();
    ws_.state.assign(static_cast<std::size_t>(n_points_), Workspace::kCandidate);
#ifdef KFB_EXPLICIT_INSTANTIATION
    adviseHugePages(ws_.basis.data(), sizeof(Scalar) * std::size_t(ws_.basis.size()));
#endif
    ws_.squared_norms = x_.rowwise().squaredNorm();
    ws_.diagonal = kernel_.diagonal(x_);
    if (options_.noise_reference > 0)
      ws_.noise2 =
          (selectionNorms2(ws_.residual) / (options_.noise_reference * options_.noise_reference))
              .cwiseMax(Scalar(1));
    if (options_.noise_levels.size()) {
      if (!ws_.noise2.size()) ws_.noise2.setOnes(n_points_);
      ws_.noise2.array() *= options_.noise_levels.array().square();
    }
    ws_.power2 = ws_.diagonal;
    for (Index i = 0; i < n_points_; ++i) ws_.power2(i) += regularizationAt(i);
    ws_.residual2 = selectionNorms2(ws_.residual);
    if (ws_.noise2.size()) ws_.residual2.array() /= ws_.noise2.array();
    max_diagonal_ = ws_.diagonal.maxCoeff();
  }

  // λ_i = λ σ_i²: the ridge of point i.
  Scalar regularizationAt(Index i) const {
    return ws_.noise2.size() ? options_.regularization * ws_.noise2(i) : options_.regularization;
  }

  // ‖W r‖² per column of r (‖r‖² without weights): the norm of the selection and the stop.
  template <typename Residual>
  VectorXs selectionNorms2(const Residual& r) const {
    if (options_.output_weights.size() == 0) return r.colwise().squaredNorm().transpose();
    return (options_.output_weights * r).colwise().squaredNorm().transpose();
  }

  Index blockBegin(Index block) const { return block * kVkogaBlockRows; }
  Index blockRows(Index block) const {
    return std::min(kVkogaBlockRows, n_points_ - blockBegin(block));
  }

  // The scan of one block: maxima over its non-centres, and its best candidate by the rule
  // among the points that pass the pivot guard on the cumulative power function.
  void scanBlock(Index block) {
    Scan scan;
    const Index end = blockBegin(block) + blockRows(block);
    for (Index i = blockBegin(block); i < end; ++i) {
      const unsigned char state = ws_.state[static_cast<std::size_t>(i)];
      if (state == Workspace::kCenter) continue;
      const Scalar r2 = ws_.residual2(i), p2 = ws_.power2(i);
      scan.f_max = std::max(scan.f_max, r2);
      scan.p_max = std::max(scan.p_max, p2);
      if (state != Workspace::kCandidate || !(p2 > options_.pivot_tol * ws_.diagonal(i)) ||
          !(p2 > Scalar(0)))
        continue;
      const Scalar value = options_.rule == SelectionRule::kF   ? r2
                           : options_.rule == SelectionRule::kP ? p2
                                                                : r2 / p2;
      if (value > scan.best_value) scan.best_value = value, scan.best = i;
    }
    scans_[static_cast<std::size_t>(block)] = scan;
  }

  Scan merged() const {
    Scan all;
    for (const Scan& scan : scans_) all.merge(scan);
    return all;
  }

  // Whether a stop criterion holds for the scan `all` (recorded with its reason); if not,
  // all.best is the next point by the rule.
  bool stopped(const Scan& all) {
    using std::sqrt;
    if (n_ == n_max_) {
      stop_ = VkogaStop::kMaxCenters;
      message_ << "reached max_centers = " << n_max_;
    } else if (all.f_max <= options_.residual_tol * options_.residual_tol) {
      stop_ = VkogaStop::kResidualTol;
      message_ << "max residual " << sqrt(all.f_max)
               << " <= residual_tol = " << options_.residual_tol;
    } else if (all.p_max <= options_.power_tol * max_diagonal_) {
      stop_ = VkogaStop::kPowerTol;
      message_ << "max power function squared " << all.p_max
               << " <= power_tol * max k(x,x) = " << options_.power_tol * max_diagonal_;
    } else if (all.best < 0) {
      stop_ = VkogaStop::kNoCandidates;
      message_ << "no point left whose power function passes the pivot guard (pivot_tol = "
               << options_.pivot_tol << ", and " << kRoundingMargin
               << " times its rounding level); " << rejected_ << " rejected";
    } else {
      return false;
    }
    return true;
  }

  // Pass 1: u = k(X, x*) − V V(x*)ᵀ, the new direction on all points (into V's column n).
  void newDirection(Index best) {
    const VectorXs selected_basis = ws_.basis.row(best).head(n_).transpose();
    const VectorXs selected_point = x_.row(best).transpose();
    auto u = ws_.basis.col(n_);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads_)
#endif
    for (Index block = 0; block < n_blocks_; ++block) {
      const Index begin = blockBegin(block), rows = blockRows(block);
      auto ub = u.segment(begin, rows);
      kernel_.column(x_.middleRows(begin, rows), ws_.squared_norms.segment(begin, rows),
                     selected_point, ub);
      if (n_ > 0) ub.noalias() -= ws_.basis.block(begin, 0, rows, n_) * selected_basis;
    }
    if (n_ > 0 && u(best) < options_.reorthogonalization_tol * ws_.diagonal(best))
      reorthogonalize();
    rounding_level_ = n_ > 0 ? roundingLevel(best) : Scalar(0);
  }

  auto lowerAtCenters() const {
    return ws_.lower.topLeftCorner(n_, n_).template triangularView<Eigen::Lower>();
  }

  // A small new direction (P(x*)² ≪ k(x*, x*)) is the difference of nearly equal numbers and
  // keeps round-off components along the earlier vⱼ, which then spoil every later step (the
  // linear kernel near its rank, clustered trajectory data). One more Gram–Schmidt pass in the
  // native space removes them: u's Newton coefficients are δ = L⁻¹ u(X_n), u ← u − V δ.
  void reorthogonalize() {
    auto u = ws_.basis.col(n_);
    VectorXs at_centers(n_);
    for (Index j = 0; j < n_; ++j) at_centers(j) = u(centers_[static_cast<std::size_t>(j)]);
    lowerAtCenters().solveInPlace(at_centers);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads_)
#endif
    for (Index block = 0; block < n_blocks_; ++block) {
      const Index begin = blockBegin(block), rows = blockRows(block);
      u.segment(begin, rows).noalias() -= ws_.basis.block(begin, 0, rows, n_) * at_centers;
    }
    ++reorthogonalized_;
  }

  // How accurately any factorisation can know a small P(x*)²: it is the Schur complement
  // k(x*, x*) − k_n(x*)ᵀ K_n⁻¹ k_n(x*), and kernel values perturbed by eps relative (|δk(x, y)| ≤
  // eps √(k(x, x) k(y, y))) move it by up to eps (√k(x*, x*) + Σⱼ |wⱼ| √k(cⱼ, cⱼ))², where
  // w = K_n⁻¹ k_n(x*) = L⁻ᵀ v(x*) are x*'s weights on the centres. Nearly dependent centres make
  // w large: the linear kernel one past its rank then computes its zero P² as 10⁻¹⁰ k(x*, x*) or
  // more, which a relative pivot_tol passes, and the interpolation matrix is singular.
  Scalar roundingLevel(Index best) const {
    using std::sqrt;
    VectorXs weights = ws_.basis.row(best).head(n_).transpose();
    ws_.lower.topLeftCorner(n_, n_)
        .transpose()
        .template triangularView<Eigen::Upper>()
        .solveInPlace(weights);
    Scalar sum = sqrt(ws_.diagonal(best));
    for (Index j = 0; j < n_; ++j)
      sum += std::abs(weights(j)) * sqrt(ws_.diagonal(centers_[static_cast<std::size_t>(j)]));
    return std::numeric_limits<Scalar>::epsilon() * sum * sum;
  }

  // Pivot guard on the freshly computed P(x*)² = u(x*), not the cumulative update (which loses
  // accuracy by cancellation once P² is small): a point that fails is excluded for good. It
  // fails below pivot_tol · k(x*, x*), and below kRoundingMargin times the rounding level.
  bool passesPivotGuard(Index best) {
    const Scalar fresh_p2 = ws_.basis(best, n_);
    if (fresh_p2 > options_.pivot_tol * ws_.diagonal(best) &&
        fresh_p2 > Scalar(kRoundingMargin) * rounding_level_ && fresh_p2 > Scalar(0))
      return true;
    ws_.state[static_cast<std::size_t>(best)] = Workspace::kRejected;
    ws_.power2(best) = std::max(Scalar(0), fresh_p2);
    ++rejected_;
    scanBlock(best / kVkogaBlockRows);
    return false;
  }

  // Pass 2, per block: v = u/P(x*), R ← R − c vᵀ, ‖R‖², P² ← P² − v², and the block's scan for
  // the next step (the residual block stays in cache).
  void accept(Index best, const Scan& all) {
    using std::sqrt;
    auto u = ws_.basis.col(n_);
    const Scalar fresh_p2 = u(best);
    const Scalar pivot = sqrt(fresh_p2 + regularizationAt(best));
    history_.push_back({best, sqrt(all.f_max), sqrt(all.p_max), sqrt(fresh_p2)});
    const VectorXs c = ws_.residual.col(best) / pivot;
    newton_.row(n_) = c.transpose();
    ws_.state[static_cast<std::size_t>(best)] = Workspace::kCenter;
    u(best) = fresh_p2 + regularizationAt(best);  // v(x*) = P(x*): V(X_n)'s diagonal, the pivot
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads_)
#endif
    for (Index block = 0; block < n_blocks_; ++block) {
      const Index begin = blockBegin(block), rows = blockRows(block);
      auto v = u.segment(begin, rows);
      v /= pivot;
      auto r = ws_.residual.middleCols(begin, rows);
      r.noalias() -= c * v.transpose();
      ws_.residual2.segment(begin, rows) = selectionNorms2(r);
      if (ws_.noise2.size())
        ws_.residual2.segment(begin, rows).array() /= ws_.noise2.segment(begin, rows).array();
      ws_.power2.segment(begin, rows).array() -= v.array().square();
      scanBlock(block);
    }
    ws_.power2(best) = 0;
    ws_.lower.row(n_).head(n_ + 1) = ws_.basis.row(best).head(n_ + 1);
    centers_.push_back(best);
    ++n_;
    if (!c.allFinite() || !ws_.basis.col(n_ - 1).allFinite())
      throw NumericalError("VKOGA: non-finite Newton basis at step " + std::to_string(n_) +
                           " (pivot P(x*)^2 = " + formatValue(fresh_p2) + ")");
  }

  // L = V(X_n) (n × n): the Newton basis at the centres, lower triangular up to rounding.
  MatrixXs basisAtCenters() const {
    MatrixXs lower(n_, n_);
    for (Index j = 0; j < n_; ++j)
      lower.row(j) = ws_.basis.row(centers_[static_cast<std::size_t>(j)]).head(n_);
    return lower;
  }

  // max over the centres of ‖((K + Λ)α − Y)ⱼ‖₂, Λ = diag(λ_j), with Kα evaluated by the expansion.
  Scalar centerError(const KernelExpansionTpl<Scalar>& s, const std::vector<Index>& rows) const {
    if (rows.empty()) return Scalar(0);
    VectorXs lambda(Index(rows.size()));
    for (std::size_t j = 0; j < rows.size(); ++j) lambda(Index(j)) = regularizationAt(rows[j]);
    const MatrixXs error =
        s.evaluateRows(s.centers()) + lambda.asDiagonal() * s.coefficients() - y_(rows, Eigen::all);
    return error.rowwise().norm().maxCoeff();
  }

  // α = L⁻ᵀ c, and the result with its diagnostics.
  Result finish() {
    using std::sqrt;
    MatrixXs lower = basisAtCenters(), centres(n_, x_.cols());
    for (Index j = 0; j < n_; ++j) centres.row(j) = x_.row(centers_[static_cast<std::size_t>(j)]);
    MatrixXs alpha = newton_.topRows(n_);
    if (n_ > 0) lower.template triangularView<Eigen::Lower>().transpose().solveInPlace(alpha);
    if (!alpha.allFinite())
      throw NumericalError(
          "VKOGA: the coefficients overflow (" + std::to_string(n_) +
          " centres, smallest pivot P(x*) = " + formatValue(lower.diagonal().minCoeff()) +
          "); raise pivot_tol (now " + formatValue(options_.pivot_tol) + ") or regularization");
    Result result(n_ > 0 ? KernelExpansionTpl<Scalar>(kernel_, std::move(centres), std::move(alpha))
                         : KernelExpansionTpl<Scalar>(kernel_, x_.cols(), newton_.cols()));
    result.centers = std::move(centers_);
    result.history = std::move(history_);
    result.stop = stop_;
    result.message = message_.str();
    result.newton_coefficients = newton_.topRows(n_);
    result.basis_at_centers = std::move(lower);
    result.rejected_points = rejected_;
    result.reorthogonalized_steps = reorthogonalized_;
    result.memory_bytes = ws_.bytes();
    result.max_residual = options_.output_weights.size() == 0 && ws_.noise2.size() == 0
                              ? sqrt(ws_.residual2.maxCoeff())
                              : sqrt(ws_.residual.colwise().squaredNorm().maxCoeff());
    result.max_power = sqrt(std::max(Scalar(0), merged().p_max));
    result.center_error = centerError(result.expansion, result.centers);
    result.seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    return result;
  }

  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  const VkogaOptionsTpl<Scalar>& options_;
  const KernelTpl<Scalar>& kernel_;
  const Eigen::Ref<const MatrixXs>& x_;
  const Eigen::Ref<const MatrixXs>& y_;
  const Index n_points_;
  Index n_max_ = 0, n_blocks_ = 0;
  Scalar max_diagonal_ = 0;
  Workspace ws_;
  std::vector<Scan> scans_;
  MatrixXs newton_;  // c (n_max × q): the coefficients in the Newton basis
  std::vector<Index> centers_;
  std::vector<VkogaStepTpl<Scalar>> history_;
  Index n_ = 0, rejected_ = 0, reorthogonalized_ = 0;
  Scalar rounding_level_ = 0;  // of this step's fresh P(x*)² (0 in the first step)
  VkogaStop stop_ = VkogaStop::kMaxCenters;
  std::ostringstream message_;
  int threads_ = 1;
};

}  // namespace internal

template <typename Scalar>
typename VkogaTpl<Scalar>::Result VkogaTpl<Scalar>::fit(const Kernel& kernel,
                                                        const Eigen::Ref<const MatrixXs>& x,
                                                        const Eigen::Ref<const MatrixXs>& y) const {
  return internal::VkogaRun<Scalar>(options_, kernel, x, y).run();
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_VKOGA_HXX_
