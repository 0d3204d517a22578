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
  if (threads < 0) internal::throwOutOfRange("threads", threads, "an integer >= 0 (0: all cores)");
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
  MatrixXs residual;       // R, q × N
  VectorXs residual2;      // ‖R(:, i)‖²
  VectorXs power2;         // P_n(x_i)² by the cumulative update
  VectorXs diagonal;       // k(x_i, x_i)
  VectorXs squared_norms;  // ‖x_i‖²
  std::vector<unsigned char> state;

  std::size_t bytes() const {
    const auto scalars = basis.size() + residual.size() + residual2.size() + power2.size() +
                         diagonal.size() + squared_norms.size();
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

}  // namespace internal

template <typename Scalar>
typename VkogaTpl<Scalar>::Result VkogaTpl<Scalar>::fit(const Kernel& kernel,
                                                        const Eigen::Ref<const MatrixXs>& x,
                                                        const Eigen::Ref<const MatrixXs>& y) const {
  using Index = Eigen::Index;
  using Workspace = internal::VkogaWorkspace<Scalar>;
  using Scan = internal::VkogaScan<Scalar>;
  const auto start = std::chrono::steady_clock::now();
  const Index n_points = x.rows(), dim = x.cols(), out_dim = y.cols();
  if (n_points < 1) throw InvalidArgument("VKOGA: the data set is empty (0 points)");
  if (dim < 1 || out_dim < 1) throw InvalidArgument("VKOGA: points or values of dimension 0");
  if (y.rows() != n_points)
    throw InvalidArgument("VKOGA: " + std::to_string(n_points) + " points but " +
                          std::to_string(y.rows()) + " values");
  requireAllFinite("VKOGA: X", x);
  requireAllFinite("VKOGA: Y", y);

  const Index n_max = std::min(options_.max_centers, n_points);
  const Scalar lambda = options_.regularization;
  requireMemory("VKOGA: the Newton basis for " + std::to_string(n_points) +
                    " points and max_centers = " + std::to_string(n_max) +
                    " (lower max_centers or the number of points)",
                memoryEstimate(n_points, n_max, out_dim));
  Workspace ws;
  ws.basis.resize(n_points, n_max);
  ws.residual = y.transpose();
  ws.state.assign(static_cast<std::size_t>(n_points), Workspace::kCandidate);
#ifdef KFB_EXPLICIT_INSTANTIATION
  internal::adviseHugePages(ws.basis.data(), sizeof(Scalar) * std::size_t(ws.basis.size()));
#endif
  ws.squared_norms = x.rowwise().squaredNorm();
  ws.diagonal = kernel.diagonal(x);
  ws.power2 = ws.diagonal.array() + lambda;
  ws.residual2 = ws.residual.colwise().squaredNorm().transpose();
  const Scalar max_diagonal = ws.diagonal.maxCoeff();

  const Index block_rows = internal::kVkogaBlockRows;
  const Index n_blocks = (n_points + block_rows - 1) / block_rows;
  std::vector<Scan> scans(static_cast<std::size_t>(n_blocks));
  // The scan of one block: maxima over its non-centres, and its best candidate by the rule
  // among the points that pass the pivot guard on the cumulative power function.
  auto scanBlock = [&](Index block) {
    Scan scan;
    const Index end = std::min(n_points, (block + 1) * block_rows);
    for (Index i = block * block_rows; i < end; ++i) {
      const unsigned char state = ws.state[static_cast<std::size_t>(i)];
      if (state == Workspace::kCenter) continue;
      const Scalar r2 = ws.residual2(i), p2 = ws.power2(i);
      scan.f_max = std::max(scan.f_max, r2);
      scan.p_max = std::max(scan.p_max, p2);
      if (state != Workspace::kCandidate || !(p2 > options_.pivot_tol * ws.diagonal(i)) ||
          !(p2 > Scalar(0)))
        continue;
      const Scalar value = options_.rule == SelectionRule::kF   ? r2
                           : options_.rule == SelectionRule::kP ? p2
                                                                : r2 / p2;
      if (value > scan.best_value) scan.best_value = value, scan.best = i;
    }
    scans[static_cast<std::size_t>(block)] = scan;
  };
  for (Index b = 0; b < n_blocks; ++b) scanBlock(b);

  MatrixXs newton(n_max, out_dim);
  VectorXs selected_basis, selected_point(dim), c(out_dim);
  std::vector<Index> centers;
  std::vector<VkogaStepTpl<Scalar>> history;
  centers.reserve(static_cast<std::size_t>(n_max));
  Index n = 0, rejected = 0, reorthogonalized = 0;
  VkogaStop stop = VkogaStop::kMaxCenters;
  std::ostringstream message;
  message.precision(6);
#ifdef _OPENMP
  const int threads = options_.threads > 0 ? options_.threads : omp_get_max_threads();
#endif

  for (;;) {
    Scan all;
    for (const Scan& scan : scans) all.merge(scan);
    using std::sqrt;
    if (n == n_max) {
      stop = VkogaStop::kMaxCenters;
      message << "reached max_centers = " << n_max;
      break;
    }
    if (all.f_max <= options_.residual_tol * options_.residual_tol) {
      stop = VkogaStop::kResidualTol;
      message << "max residual " << sqrt(all.f_max)
              << " <= residual_tol = " << options_.residual_tol;
      break;
    }
    if (all.p_max <= options_.power_tol * max_diagonal) {
      stop = VkogaStop::kPowerTol;
      message << "max power function squared " << all.p_max
              << " <= power_tol * max k(x,x) = " << options_.power_tol * max_diagonal;
      break;
    }
    if (all.best < 0) {
      stop = VkogaStop::kNoCandidates;
      message << "no point left whose power function passes the pivot guard (pivot_tol = "
              << options_.pivot_tol << "); " << rejected << " rejected";
      break;
    }
    const Index best = all.best;

    // Pass 1: u = k(X, x*) − V V(x*)ᵀ, the new direction on all points (into V's column n).
    selected_basis = ws.basis.row(best).head(n).transpose();
    selected_point = x.row(best).transpose();
    auto u = ws.basis.col(n);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (Index block = 0; block < n_blocks; ++block) {
      const Index begin = block * block_rows, rows = std::min(block_rows, n_points - begin);
      auto ub = u.segment(begin, rows);
      kernel.column(x.middleRows(begin, rows), ws.squared_norms.segment(begin, rows),
                    selected_point, ub);
      if (n > 0) ub.noalias() -= ws.basis.block(begin, 0, rows, n) * selected_basis;
    }
    // A small new direction (P(x*)² ≪ k(x*, x*)) is the difference of nearly equal numbers and
    // keeps round-off components along the earlier vⱼ, which then spoil every later step (the
    // linear kernel near its rank, clustered trajectory data). One more Gram–Schmidt pass in the
    // native space removes them: u's Newton coefficients are δ = L⁻¹ u(X_n), u ← u − V δ.
    if (n > 0 && u(best) < options_.reorthogonalization_tol * ws.diagonal(best)) {
      MatrixXs lower(n, n);
      VectorXs at_centers(n);
      for (Index j = 0; j < n; ++j) {
        const Index cj = centers[static_cast<std::size_t>(j)];
        lower.row(j) = ws.basis.row(cj).head(n);
        at_centers(j) = u(cj);
      }
      lower.template triangularView<Eigen::Lower>().solveInPlace(at_centers);
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
      for (Index block = 0; block < n_blocks; ++block) {
        const Index begin = block * block_rows, rows = std::min(block_rows, n_points - begin);
        u.segment(begin, rows).noalias() -= ws.basis.block(begin, 0, rows, n) * at_centers;
      }
      ++reorthogonalized;
    }
    // Pivot guard on the freshly computed P(x*)² = u(x*), not the cumulative update (which loses
    // accuracy by cancellation once P² is small).
    const Scalar fresh_p2 = u(best);
    if (!(fresh_p2 > options_.pivot_tol * ws.diagonal(best)) || !(fresh_p2 > Scalar(0))) {
      ws.state[static_cast<std::size_t>(best)] = Workspace::kRejected;
      ws.power2(best) = std::max(Scalar(0), fresh_p2);
      ++rejected;
      scanBlock(best / block_rows);
      continue;
    }
    const Scalar pivot = sqrt(fresh_p2 + lambda);
    history.push_back({best, sqrt(all.f_max), sqrt(all.p_max), sqrt(fresh_p2)});
    c = ws.residual.col(best) / pivot;
    newton.row(n) = c.transpose();
    ws.state[static_cast<std::size_t>(best)] = Workspace::kCenter;
    u(best) = fresh_p2 + lambda;  // so that v(x*) = P(x*) exactly: V(X_n)'s diagonal is the pivot

    // Pass 2, per block: v = u/P(x*), R ← R − c vᵀ, ‖R‖², P² ← P² − v², and the block's scan
    // for the next step (the residual block stays in cache).
#ifdef _OPENMP
#pragma omp parallel for schedule(static) num_threads(threads)
#endif
    for (Index block = 0; block < n_blocks; ++block) {
      const Index begin = block * block_rows, rows = std::min(block_rows, n_points - begin);
      auto v = u.segment(begin, rows);
      v /= pivot;
      auto r = ws.residual.middleCols(begin, rows);
      r.noalias() -= c * v.transpose();
      ws.residual2.segment(begin, rows) = r.colwise().squaredNorm().transpose();
      ws.power2.segment(begin, rows).array() -= v.array().square();
      scanBlock(block);
    }
    ws.power2(best) = 0;
    centers.push_back(best);
    ++n;
    if (!c.allFinite() || !ws.basis.col(n - 1).allFinite())
      throw NumericalError("VKOGA: non-finite Newton basis at step " + std::to_string(n) +
                           " (pivot P(x*)^2 = " + internal::formatValue(fresh_p2) + ")");
    if (options_.progress) options_.progress(n, n_max);
  }

  // α = L⁻ᵀ c with L = V(X_n) (n × n, lower triangular).
  MatrixXs lower(n, n), centres(n, dim);
  for (Index j = 0; j < n; ++j) {
    lower.row(j) = ws.basis.row(centers[static_cast<std::size_t>(j)]).head(n);
    centres.row(j) = x.row(centers[static_cast<std::size_t>(j)]);
  }
  MatrixXs alpha = newton.topRows(n);
  if (n > 0) lower.template triangularView<Eigen::Lower>().transpose().solveInPlace(alpha);
  if (!alpha.allFinite())
    throw NumericalError(
        "VKOGA: the coefficients overflow (" + std::to_string(n) +
        " centres, smallest pivot P(x*) = " + internal::formatValue(lower.diagonal().minCoeff()) +
        "); raise pivot_tol (now " + internal::formatValue(options_.pivot_tol) +
        ") or regularization");

  Result result(n > 0 ? KernelExpansionTpl<Scalar>(kernel, std::move(centres), std::move(alpha))
                      : KernelExpansionTpl<Scalar>(kernel, dim, out_dim));
  result.centers = std::move(centers);
  result.history = std::move(history);
  result.stop = stop;
  result.message = message.str();
  result.newton_coefficients = newton.topRows(n);
  result.basis_at_centers = std::move(lower);
  result.rejected_points = rejected;
  result.reorthogonalized_steps = reorthogonalized;
  result.memory_bytes = ws.bytes();
  {
    using std::sqrt;
    Scan all;
    for (const Scan& scan : scans) all.merge(scan);
    result.max_residual = sqrt(ws.residual2.maxCoeff());
    result.max_power = sqrt(std::max(Scalar(0), all.p_max));
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_KERNELS_VKOGA_HXX_
