// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_COLLOCATION_SOLVER_HXX_
#define KFB_BVP_COLLOCATION_SOLVER_HXX_

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/SparseLU>

#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void CollocationOptionsTpl<Scalar>::validate() const {
  using std::isfinite;
  if (!isfinite(rel_tol) || !(rel_tol >= Scalar(1e-13)) || !(rel_tol < Scalar(1)))
    internal::throwOutOfRange("tol (relative tolerance)", rel_tol, "a number in [1e-13, 1)");
  requirePositive("abs_floor", abs_floor);
  if (max_nodes < 3) internal::throwOutOfRange("max_nodes", max_nodes, "an integer >= 3");
  if (max_mesh_iterations < 1)
    internal::throwOutOfRange("max_mesh_iterations", max_mesh_iterations, "an integer >= 1");
  if (max_newton_iterations < 1)
    internal::throwOutOfRange("max_newton_iterations", max_newton_iterations, "an integer >= 1");
  requirePositive("newton_tol_factor", newton_tol_factor);
  requirePositive("min_damping", min_damping);
}

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> gradedMesh(Scalar horizon, int nodes, Scalar grading) {
  requirePositive("horizon", horizon);
  if (nodes < 2) internal::throwOutOfRange("mesh nodes", nodes, "an integer >= 2");
  if (!(grading >= Scalar(0) && grading < Scalar(1)))
    internal::throwOutOfRange("mesh grading", grading, "a number in [0, 1)");
  const Scalar pi = Scalar(3.14159265358979323846264338327950288L);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> t(nodes);
  for (int k = 0; k < nodes; ++k) {
    const Scalar s = Scalar(k) / Scalar(nodes - 1);
    t(k) = horizon *
           ((Scalar(1) - grading) * s + grading * (Scalar(1) - std::cos(pi * s)) / Scalar(2));
  }
  t(0) = Scalar(0);
  t(nodes - 1) = horizon;
  return t;
}

template <typename Problem>
struct CollocationSolver<Problem>::Workspace {
  int n = 0, na = 0, m = 0;  // state dim, left BC rows, intervals
  VectorXs t;
  MatrixXs f;          // f = 𝓜⁻¹G at the nodes (n × (M+1))
  MatrixXs mid;        // condensed midpoint values (n × M)
  MatrixXs f_mid;      // f at the midpoints (n × M)
  VectorXs scale;      // w_k (size n)
  SparseMatrixXs jac;  // scratch: ∂G/∂z at one point
  MatrixXs s, r;  // scratch: ∂Φ_i/∂y_i and ∂Φ_i/∂y_{i+1}, streamed into the elimination
  AlmostBlockDiagonalSolverTpl<Scalar> abd;
  Eigen::SparseLU<SparseMatrixXs, Eigen::COLAMDOrdering<int>> mass_lu;
  // Split Jacobian, J(z) = J₀ + W H(z) Cᵀ (C selects the varying columns); constant per solve.
  bool split = false;
  std::vector<int> rows, cols;  // the varying block's rows and columns
  MatrixXs j0, j0_sq;           // J₀ = 𝓜⁻¹G₀ and J₀²
  MatrixXs w_rows;              // W = 𝓜⁻¹[e_rows]          (n × r)
  MatrixXs j0_cols;             // L = Cᵀ J₀ = J₀[cols, :]   (c × n)
  MatrixXs j0_w;                // P = J₀ W                  (n × r)
  MatrixXs w_cols;              // Cᵀ W = W[cols, :]         (c × r)
  // 4-stage formula: f at the interior stages (n × 2M, columns 2i and 2i+1), and per interval
  // the LU of the stage block ∂ψ/∂Y, (∂ψ/∂Y)⁻¹∂ψ/∂y_i, (∂ψ/∂Y)⁻¹∂ψ/∂y_{i+1} and ∂Φ/∂Y.
  MatrixXs f_stage;
  std::vector<Eigen::PartialPivLU<MatrixXs>> stage_lu;
  std::vector<MatrixXs> stage_left, stage_right, phi_stage;
  Eigen::Index nodeUnknowns() const { return static_cast<Eigen::Index>(n) * (m + 1); }
};

namespace internal {
/// The 4-stage Lobatto IIIA tableau: nodes c, matrix A (row 0 zero, row 3 = b), weights b, and the
/// weights b_k(½) of its continuous extension at the midpoint.
template <typename Scalar>
struct LobattoFour {
  Scalar c[4], a[4][4], b[4], half[4];
  LobattoFour() {
    const Scalar r5 = std::sqrt(Scalar(5));
    const Scalar c_[4] = {Scalar(0), (Scalar(5) - r5) / Scalar(10), (Scalar(5) + r5) / Scalar(10),
                          Scalar(1)};
    const Scalar b_[4] = {Scalar(1) / Scalar(12), Scalar(5) / Scalar(12), Scalar(5) / Scalar(12),
                          Scalar(1) / Scalar(12)};
    const Scalar a1[4] = {(Scalar(11) + r5) / Scalar(120), (Scalar(25) - r5) / Scalar(120),
                          (Scalar(25) - Scalar(13) * r5) / Scalar(120),
                          (Scalar(-1) + r5) / Scalar(120)};
    const Scalar a2[4] = {(Scalar(11) - r5) / Scalar(120),
                          (Scalar(25) + Scalar(13) * r5) / Scalar(120),
                          (Scalar(25) + r5) / Scalar(120), (Scalar(-1) - r5) / Scalar(120)};
    const Scalar h_[4] = {Scalar(17) / Scalar(192), (Scalar(40) + Scalar(15) * r5) / Scalar(192),
                          (Scalar(40) - Scalar(15) * r5) / Scalar(192), Scalar(-1) / Scalar(192)};
    for (int k = 0; k < 4; ++k) {
      c[k] = c_[k];
      b[k] = b_[k];
      half[k] = h_[k];
      a[0][k] = Scalar(0);
      a[1][k] = a1[k];
      a[2][k] = a2[k];
      a[3][k] = b_[k];
    }
  }
};
}  // namespace internal

template <typename Problem>
CollocationSolver<Problem>::CollocationSolver(const Problem& problem,
                                              Conditions conditions,
                                              Options options)
    : problem_(problem), conditions_(std::move(conditions)), options_(std::move(options)) {
  options_.validate();
  conditions_.validate(problem_.dim());
  const auto& mass = problem_.massMatrix();
  if (mass.rows() != problem_.dim() || mass.cols() != problem_.dim())
    throw InvalidArgument("collocation: mass matrix must be n × n with n = " +
                          std::to_string(problem_.dim()));
}

template <typename Problem>
typename CollocationSolver<Problem>::VectorXs CollocationSolver<Problem>::scales(const VectorXs& z,
                                                                                 int n) const {
  const Eigen::Map<const MatrixXs> points(z.data(), n, z.size() / n);
  return points.cwiseAbs().rowwise().maxCoeff().array() + options_.abs_floor;
}

template <typename Problem>
typename CollocationSolver<Problem>::MatrixXs CollocationSolver<Problem>::denseJacobian(
    Workspace& w, Scalar t, const Eigen::Ref<const VectorXs>& y) const {
  problem_.jacobian(t, y, w.jac);
  return w.mass_lu.solve(MatrixXs(w.jac));
}

template <typename Problem>
void CollocationSolver<Problem>::residualFourStage(Workspace& w,
                                                   const VectorXs& z,
                                                   VectorXs& r) const {
  // Unknowns [y_0 … y_M; Y_{0,1} Y_{0,2} … Y_{M−1,2}], residuals [B_a y_0 − g_a; Φ_0 … Φ_{M−1};
  // B_b y_M − g_b; ψ_{0,1} ψ_{0,2} …] with, per interval, f_k = f(t_i + c_k h, Y_k), Y_0 = y_i,
  // Y_3 = y_{i+1}:  Φ_i = y_{i+1} − y_i − h Σ_k b_k f_k,  ψ_{i,j} = Y_j − y_i − h Σ_k a_jk f_k.
  const internal::LobattoFour<Scalar> lob;
  const int n = w.n;
  const Eigen::Index nodes = w.nodeUnknowns();
  MatrixXs g(n, w.m + 1), g_stage(n, 2 * w.m);
  for (int i = 0; i <= w.m; ++i) problem_.rhs(w.t(i), z.segment(i * n, n), g.col(i));
  for (int i = 0; i < w.m; ++i)
    for (int j = 0; j < 2; ++j)
      problem_.rhs(w.t(i) + lob.c[j + 1] * (w.t(i + 1) - w.t(i)),
                   z.segment(nodes + (2 * i + j) * n, n), g_stage.col(2 * i + j));
  w.f = w.mass_lu.solve(g);
  w.f_stage = w.mass_lu.solve(g_stage);
  r.resize(z.size());
  w.mid.resize(n, w.m);
  r.head(w.na) = conditions_.left * z.head(n) - conditions_.left_value;
  VectorXs sum(n);
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.t(i + 1) - w.t(i);
    const auto f = [&](int k) {
      return k == 0 ? w.f.col(i) : k == 3 ? w.f.col(i + 1) : w.f_stage.col(2 * i + k - 1);
    };
    const auto y_i = z.segment(i * n, n);
    auto weighted = [&](const Scalar* weights) -> const VectorXs& {
      sum = weights[0] * f(0) + weights[1] * f(1) + weights[2] * f(2) + weights[3] * f(3);
      return sum;
    };
    r.segment(w.na + i * n, n) = z.segment((i + 1) * n, n) - y_i - h * weighted(lob.b);
    for (int j = 1; j <= 2; ++j)
      r.segment(nodes + (2 * i + j - 1) * n, n) =
          z.segment(nodes + (2 * i + j - 1) * n, n) - y_i - h * weighted(lob.a[j]);
    w.mid.col(i) = y_i + h * weighted(lob.half);
  }
  r.segment(nodes - (n - w.na), n - w.na) =
      conditions_.right * z.segment(nodes - n, n) - conditions_.right_value;
}

template <typename Problem>
void CollocationSolver<Problem>::residual(Workspace& w, const VectorXs& z, VectorXs& r) const {
  if (fourStage()) {
    residualFourStage(w, z, r);
    return;
  }
  const int n = w.n;
  MatrixXs g(n, w.m + 1);
  for (int i = 0; i <= w.m; ++i) problem_.rhs(w.t(i), z.segment(i * n, n), g.col(i));
  w.f = w.mass_lu.solve(g);
  w.mid.resize(n, w.m);
  MatrixXs g_mid(n, w.m);
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.t(i + 1) - w.t(i);
    w.mid.col(i) = Scalar(0.5) * (z.segment(i * n, n) + z.segment((i + 1) * n, n)) -
                   (h / Scalar(8)) * (w.f.col(i + 1) - w.f.col(i));
    problem_.rhs(w.t(i) + h / Scalar(2), w.mid.col(i), g_mid.col(i));
  }
  w.f_mid = w.mass_lu.solve(g_mid);
  r.resize(z.size());
  r.head(w.na) = conditions_.left * z.head(n) - conditions_.left_value;
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.t(i + 1) - w.t(i);
    r.segment(w.na + i * n, n) =
        z.segment((i + 1) * n, n) - z.segment(i * n, n) -
        (h / Scalar(6)) * (w.f.col(i) + Scalar(4) * w.f_mid.col(i) + w.f.col(i + 1));
  }
  r.tail(n - w.na) = conditions_.right * z.tail(n) - conditions_.right_value;
}

template <typename Problem>
void CollocationSolver<Problem>::prepareSplitJacobian(Workspace& w) const {
  if constexpr (internal::HasSplitJacobian<Problem>::value) {
    const int n = w.n;
    const SparseMatrixXs& g0 = problem_.constantJacobian();
    if (g0.rows() != n || g0.cols() != n)
      throw InvalidArgument("collocation: constantJacobian() must be n × n with n = " +
                            std::to_string(n));
    w.rows = problem_.varyingJacobianRows();
    w.cols = problem_.varyingJacobianCols();
    for (const auto* indices : {&w.rows, &w.cols}) {
      std::vector<int> sorted = *indices;
      std::sort(sorted.begin(), sorted.end());
      if (!sorted.empty() && (sorted.front() < 0 || sorted.back() >= n ||
                              std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()))
        throw InvalidArgument(
            "collocation: the varying Jacobian rows and columns must be distinct "
            "indices in [0, " +
            std::to_string(n) + ")");
    }
    const auto r = static_cast<Eigen::Index>(w.rows.size());
    const auto c = static_cast<Eigen::Index>(w.cols.size());
    w.j0 = w.mass_lu.solve(MatrixXs(g0));
    w.j0_sq.noalias() = w.j0 * w.j0;
    MatrixXs unit = MatrixXs::Zero(n, r);
    for (Eigen::Index a = 0; a < r; ++a) unit(w.rows[static_cast<std::size_t>(a)], a) = Scalar(1);
    // SparseLU cannot take a right-hand side without columns (it indexes column 0).
    w.w_rows = r > 0 ? MatrixXs(w.mass_lu.solve(unit)) : MatrixXs(n, 0);
    w.j0_cols.resize(c, n);
    w.w_cols.resize(c, r);
    for (Eigen::Index b = 0; b < c; ++b) {
      w.j0_cols.row(b) = w.j0.row(w.cols[static_cast<std::size_t>(b)]);
      w.w_cols.row(b) = w.w_rows.row(w.cols[static_cast<std::size_t>(b)]);
    }
    w.j0_w.noalias() = w.j0 * w.w_rows;
    w.split = true;
  }
}

template <typename Problem>
void CollocationSolver<Problem>::assembleSplitBlocks(Workspace& w, const VectorXs& z) const {
  if constexpr (internal::HasSplitJacobian<Problem>::value) {
    // With J_k = J₀ + W H_k Cᵀ the products of the Newton blocks expand to
    //   J_½ J_k = J₀² + W (H_½ L) + (P + W H_½ CᵀW) H_k Cᵀ,
    // a rank-r update of the constant J₀² plus updates of the c varying columns only.
    const int n = w.n;
    const auto r = static_cast<Eigen::Index>(w.rows.size());
    const auto c = static_cast<Eigen::Index>(w.cols.size());
    auto varying = [&](Scalar t, const auto& y, MatrixXs& h) {
      h.resize(r, c);
      problem_.varyingJacobian(t, y, h);
    };
    MatrixXs h_left, h_right, h_mid, wh_left, wh_right, wh_mid, pq, low_rank, col_s, col_r;
    varying(w.t(0), z.head(n), h_left);
    wh_left.noalias() = w.w_rows * h_left;
    for (int i = 0; i < w.m; ++i) {
      const Scalar h = w.t(i + 1) - w.t(i), h6 = h / Scalar(6), h12 = h * h / Scalar(12);
      varying(w.t(i + 1), z.segment((i + 1) * n, n), h_right);
      varying(w.t(i) + h / Scalar(2), w.mid.col(i), h_mid);
      wh_right.noalias() = w.w_rows * h_right;
      wh_mid.noalias() = w.w_rows * h_mid;
      // Constant parts: ∂Φ_i/∂y_i     = −I − (h/2)J₀ − (h²/12)J₀²,
      //                 ∂Φ_i/∂y_{i+1} =  I − (h/2)J₀ + (h²/12)J₀².
      w.s = -(h / Scalar(2)) * w.j0 - h12 * w.j0_sq;
      w.s.diagonal().array() -= Scalar(1);
      w.r = -(h / Scalar(2)) * w.j0 + h12 * w.j0_sq;
      w.r.diagonal().array() += Scalar(1);
      if (r > 0 && c > 0) {
        low_rank.noalias() = w.w_rows * (h_mid * w.j0_cols);  // W H_½ L, shared by both blocks
        w.s.noalias() -= h12 * low_rank;
        w.r.noalias() += h12 * low_rank;
        pq = w.j0_w;
        pq.noalias() += wh_mid * w.w_cols;  // P + W H_½ CᵀW
        col_s.noalias() = -h6 * (wh_left + Scalar(2) * wh_mid);
        col_s.noalias() -= h12 * (pq * h_left);
        col_r.noalias() = -h6 * (wh_right + Scalar(2) * wh_mid);
        col_r.noalias() += h12 * (pq * h_right);
        for (Eigen::Index b = 0; b < c; ++b) {
          const int col = w.cols[static_cast<std::size_t>(b)];
          w.s.col(col) += col_s.col(b);
          w.r.col(col) += col_r.col(b);
        }
      }
      w.abd.addBlockRow(w.s, w.r);
      h_left.swap(h_right);
      wh_left.swap(wh_right);
    }
  }
}

template <typename Problem>
typename CollocationSolver<Problem>::MatrixXs CollocationSolver<Problem>::pointJacobian(
    Workspace& w, Scalar t, const Eigen::Ref<const VectorXs>& y) const {
  if constexpr (internal::HasSplitJacobian<Problem>::value) {
    if (w.split) {
      MatrixXs j = w.j0;  // J = J₀ + W H Cᵀ
      if (!w.rows.empty() && !w.cols.empty()) {
        MatrixXs h(static_cast<Eigen::Index>(w.rows.size()),
                   static_cast<Eigen::Index>(w.cols.size()));
        problem_.varyingJacobian(t, y, h);
        const MatrixXs wh = w.w_rows * h;
        for (std::size_t b = 0; b < w.cols.size(); ++b)
          j.col(w.cols[b]) += wh.col(static_cast<Eigen::Index>(b));
      }
      return j;
    }
  }
  return denseJacobian(w, t, y);
}

template <typename Problem>
void CollocationSolver<Problem>::factorizeFourStage(Workspace& w, const VectorXs& z) const {
  // Per interval the stage rows ψ = [ψ_1; ψ_2] are eliminated locally: with K = ∂ψ/∂Y (2n × 2n),
  // ΔY = K⁻¹(b_ψ − ∂ψ/∂y_i Δy_i − ∂ψ/∂y_{i+1} Δy_{i+1}), which leaves on the mesh values
  // S_i = ∂Φ/∂y_i − ∂Φ/∂Y K⁻¹∂ψ/∂y_i and R_i = ∂Φ/∂y_{i+1} − ∂Φ/∂Y K⁻¹∂ψ/∂y_{i+1}.
  const internal::LobattoFour<Scalar> lob;
  const int n = w.n;
  const Eigen::Index nodes = w.nodeUnknowns();
  w.abd.begin(MatrixXs(conditions_.left), w.m);
  w.stage_lu.resize(w.m);
  w.stage_left.resize(w.m);
  w.stage_right.resize(w.m);
  w.phi_stage.resize(w.m);
  MatrixXs k(2 * n, 2 * n), k_left(2 * n, n), k_right(2 * n, n);
  MatrixXs jac[4];
  jac[0] = pointJacobian(w, w.t(0), z.head(n));
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.t(i + 1) - w.t(i);
    for (int j = 1; j <= 2; ++j)
      jac[j] = pointJacobian(w, w.t(i) + lob.c[j] * h, z.segment(nodes + (2 * i + j - 1) * n, n));
    jac[3] = pointJacobian(w, w.t(i + 1), z.segment((i + 1) * n, n));
    for (int j = 1; j <= 2; ++j) {
      for (int l = 1; l <= 2; ++l) {
        auto block = k.block((j - 1) * n, (l - 1) * n, n, n);
        block = (-h * lob.a[j][l]) * jac[l];
        if (j == l) block.diagonal().array() += Scalar(1);
      }
      k_left.middleRows((j - 1) * n, n) = (-h * lob.a[j][0]) * jac[0];
      k_left.middleRows((j - 1) * n, n).diagonal().array() -= Scalar(1);
      k_right.middleRows((j - 1) * n, n) = (-h * lob.a[j][3]) * jac[3];
    }
    auto& lu = w.stage_lu[i];
    lu.compute(k);
    const Scalar rcond = lu.rcond();
    if (!(rcond > Scalar(100) * std::numeric_limits<Scalar>::epsilon()))
      throw NumericalError("the stage system of interval " + std::to_string(i) +
                           " is singular (rcond " + internal::formatValue(rcond) + ")");
    w.stage_left[i] = lu.solve(k_left);
    w.stage_right[i] = lu.solve(k_right);
    auto& phi = w.phi_stage[i];
    phi.resize(n, 2 * n);
    phi.leftCols(n) = (-h * lob.b[1]) * jac[1];
    phi.rightCols(n) = (-h * lob.b[2]) * jac[2];
    w.s = (-h * lob.b[0]) * jac[0];
    w.s.diagonal().array() -= Scalar(1);
    w.s.noalias() -= phi * w.stage_left[i];
    w.r = (-h * lob.b[3]) * jac[3];
    w.r.diagonal().array() += Scalar(1);
    w.r.noalias() -= phi * w.stage_right[i];
    w.abd.addBlockRow(w.s, w.r);
    jac[0].swap(jac[3]);
  }
  w.abd.finish(MatrixXs(conditions_.right));
}

template <typename Problem>
void CollocationSolver<Problem>::solveNewtonSystem(const Workspace& w, VectorXs& b) const {
  if (!fourStage()) {
    w.abd.solveInPlace(b);
    return;
  }
  const int n = w.n;
  const Eigen::Index nodes = w.nodeUnknowns();
  VectorXs u;
  for (int i = 0; i < w.m; ++i) {  // condense: b_Φ ← b_Φ − ∂Φ/∂Y K⁻¹ b_ψ
    auto stage = b.segment(nodes + 2 * i * n, 2 * n);
    u = w.stage_lu[i].solve(stage);
    stage = u;
    b.segment(w.na + i * n, n).noalias() -= w.phi_stage[i] * u;
  }
  w.abd.solveInPlace(b.head(nodes));
  for (int i = 0; i < w.m; ++i) {  // recover ΔY = K⁻¹b_ψ − X_i Δy_i − X_{i+1} Δy_{i+1}
    auto stage = b.segment(nodes + 2 * i * n, 2 * n);
    stage.noalias() -= w.stage_left[i] * b.segment(i * n, n);
    stage.noalias() -= w.stage_right[i] * b.segment((i + 1) * n, n);
  }
}

template <typename Problem>
void CollocationSolver<Problem>::factorizeJacobian(Workspace& w, const VectorXs& z) const {
  // Needs w.f and w.mid of z (the last residual() call).
  if (fourStage()) {
    factorizeFourStage(w, z);
    return;
  }
  const int n = w.n;
  w.abd.begin(MatrixXs(conditions_.left), w.m);
  if (w.split) {
    assembleSplitBlocks(w, z);
    w.abd.finish(MatrixXs(conditions_.right));
    return;
  }
  const MatrixXs eye = MatrixXs::Identity(n, n);
  MatrixXs j_left = denseJacobian(w, w.t(0), z.head(n));
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.t(i + 1) - w.t(i);
    const MatrixXs j_right = denseJacobian(w, w.t(i + 1), z.segment((i + 1) * n, n));
    const MatrixXs j_mid = denseJacobian(w, w.t(i) + h / Scalar(2), w.mid.col(i));
    // ∂Φ_i/∂y_i and ∂Φ_i/∂y_{i+1}, with ∂y_{i+½}/∂y_i = I/2 + (h/8)J_i, ∂y_{i+½}/∂y_{i+1} = I/2 −
    // (h/8)J_{i+1}.
    w.s = -eye - (h / Scalar(6)) * (j_left + Scalar(2) * j_mid);
    w.s.noalias() -= (h * h / Scalar(12)) * (j_mid * j_left);
    w.r = eye - (h / Scalar(6)) * (j_right + Scalar(2) * j_mid);
    w.r.noalias() += (h * h / Scalar(12)) * (j_mid * j_right);
    w.abd.addBlockRow(w.s, w.r);
    j_left = j_right;
  }
  w.abd.finish(MatrixXs(conditions_.right));
}

template <typename Problem>
bool CollocationSolver<Problem>::newton(Workspace& w, VectorXs& z, Solution& out) const {
  const int n = w.n;
  w.scale = scales(z, n);
  const Scalar tol = options_.newton_tol_factor * options_.rel_tol;
  auto scaled_norm = [&](const VectorXs& v) {
    const Eigen::Map<const MatrixXs> points(v.data(), n, v.size() / n);
    return (points.cwiseAbs().array().colwise() / w.scale.array()).maxCoeff();
  };
  VectorXs r, r_trial, delta, delta_bar, z_trial;
  residual(w, z, r);
  if (!r.allFinite()) {
    out.status = BvpStatus::kNotConverged;
    out.message = "the initial guess gives a non-finite residual";
    return false;
  }
  bool need_jacobian = true;
  Scalar lambda = Scalar(1);
  for (int iter = 0; iter < options_.max_newton_iterations; ++iter) {
    ++out.newton_iterations;
    if (need_jacobian) {
      try {
        factorizeJacobian(w, z);
      } catch (const NumericalError& e) {
        out.status = BvpStatus::kSingular;
        out.message = std::string("Newton matrix singular on a mesh of ") +
                      std::to_string(w.m + 1) + " nodes: " + e.what();
        return false;
      }
      ++out.factorizations;
      delta = -r;
      solveNewtonSystem(w, delta);
    }  // else: delta holds the simplified correction of the previous step (chord step)
    const Scalar norm_delta = scaled_norm(delta);
    if (!std::isfinite(norm_delta)) break;
    if (norm_delta <= tol) {
      z += delta;
      return true;
    }
    // Damped step with the natural monotonicity test ‖J⁻¹R(z + λΔ)‖ ≤ (1 − λ/4)‖Δ‖ (Deuflhard).
    Scalar theta = 0;
    bool accepted = false;
    while (lambda >= options_.min_damping) {
      z_trial = z + lambda * delta;
      residual(w, z_trial, r_trial);
      if (r_trial.allFinite()) {
        delta_bar = -r_trial;
        solveNewtonSystem(w, delta_bar);
        theta = scaled_norm(delta_bar) / norm_delta;
        if (std::isfinite(theta) && theta <= Scalar(1) - lambda / Scalar(4)) {
          accepted = true;
          break;
        }
      }
      // Roundoff floor: a full step that no longer contracts although the correction is already
      // within 10× the Newton tolerance cannot be improved by damping — accept it.
      if (lambda == Scalar(1) && norm_delta <= Scalar(10) * tol) {
        z += delta;
        return true;
      }
      lambda *= Scalar(0.5);
    }
    if (!accepted) {
      out.status = BvpStatus::kNotConverged;
      out.message = "Newton damping fell below " + internal::formatValue(options_.min_damping) +
                    " on a mesh of " + std::to_string(w.m + 1) + " nodes (scaled correction " +
                    internal::formatValue(norm_delta) + ")";
      return false;
    }
    z.swap(z_trial);
    r.swap(r_trial);  // w.f, w.mid now belong to z (the last residual() evaluated z_trial)
    // The scales follow the iterate: a guess with λ = 0 must not make λ's corrections look huge.
    w.scale = scales(z, n);
    const bool full_step = lambda == Scalar(1);
    if (full_step && scaled_norm(delta_bar) <= tol) {
      z += delta_bar;
      return true;
    }
    // Fast contraction after a full step: keep the factorisation (chord step with Δ̄).
    need_jacobian = !(full_step && theta <= Scalar(0.25));
    if (!need_jacobian) delta.swap(delta_bar);
    lambda = full_step ? Scalar(1) : std::min(Scalar(1), Scalar(2) * lambda);
  }
  out.status = BvpStatus::kNotConverged;
  out.message = "Newton did not converge in " + std::to_string(options_.max_newton_iterations) +
                " iterations on a mesh of " + std::to_string(w.m + 1) + " nodes";
  return false;
}

template <typename Problem>
void CollocationSolver<Problem>::fillSolution(Workspace& w,
                                              const VectorXs& z,
                                              Solution& out) const {
  const int n = w.n;
  VectorXs r;
  residual(w, z, r);  // refreshes w.f for z
  out.t = w.t;
  out.y = Eigen::Map<const MatrixXs>(z.data(), n, w.m + 1);
  out.dy = w.f;
  if (fourStage())
    out.y_mid = w.mid;
  else
    out.y_mid.resize(n, 0);
}

template <typename Problem>
void CollocationSolver<Problem>::estimateError(Workspace& w,
                                               const VectorXs& z,
                                               Solution& out) const {
  fillSolution(w, z, out);
  const int n = w.n;
  // Residual r = S' − 𝓜⁻¹G(S) between the collocation points, where r vanishes: 3-stage at the
  // interior 5-point Lobatto nodes ½ ± √(3/7)/2, 4-stage at ½ and ½ ± √15/10 (as bvp5c).
  std::vector<Scalar> samples;
  if (fourStage())
    samples = {Scalar(0.5) - std::sqrt(Scalar(15)) / Scalar(10), Scalar(0.5),
               Scalar(0.5) + std::sqrt(Scalar(15)) / Scalar(10)};
  else
    samples = {Scalar(0.5) - std::sqrt(Scalar(3) / Scalar(7)) / Scalar(2),
               Scalar(0.5) + std::sqrt(Scalar(3) / Scalar(7)) / Scalar(2)};
  const int per = static_cast<int>(samples.size());
  MatrixXs s(n, per * w.m), ds(n, per * w.m), g(n, per * w.m);
  for (int i = 0; i < w.m; ++i)
    for (int k = 0; k < per; ++k) {
      const Scalar tau = w.t(i) + samples[static_cast<std::size_t>(k)] * (w.t(i + 1) - w.t(i));
      s.col(per * i + k) = out.evaluate(tau);
      ds.col(per * i + k) = out.evaluateDerivative(tau);
      problem_.rhs(tau, s.col(per * i + k), g.col(per * i + k));
    }
  const MatrixXs residual = ds - MatrixXs(w.mass_lu.solve(g));
  w.scale = scales(z, n);
  out.error_estimate.resize(w.m);
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.t(i + 1) - w.t(i);
    const Scalar worst =
        (residual.middleCols(per * i, per).cwiseAbs().array().colwise() / w.scale.array())
            .maxCoeff();
    out.error_estimate(i) =
        std::isfinite(worst) ? h * worst : std::numeric_limits<Scalar>::infinity();
  }
  out.max_error_estimate = out.error_estimate.maxCoeff();
}

template <typename Problem>
std::string CollocationSolver<Problem>::meshCapExceeded(int n, Eigen::Index nodes) const {
  if (nodes > options_.max_nodes)
    return "more than max_nodes = " + std::to_string(options_.max_nodes);
  std::string source;
  const double limit = memoryLimitBytes(&source), need = options_.memoryEstimate(n, nodes);
  if (limit > 0 && !(need <= limit))
    return "whose factorisation needs about " + formatBytes(need) + ", more than " + source + " (" +
           formatBytes(limit) + ")";
  return {};
}

template <typename Problem>
typename CollocationSolver<Problem>::VectorXs CollocationSolver<Problem>::adaptMesh(
    const Solution& current, bool allow_removal) const {
  const Scalar tol = options_.rel_tol;
  // est ∝ h^p with p the order of the interpolant: 4 (cubic) or 5 (quartic).
  const Scalar order = fourStage() ? Scalar(5) : Scalar(4);
  const Scalar merge_below = tol / (Scalar(4) * std::pow(Scalar(2), order));
  const auto& t = current.t;
  const auto& est = current.error_estimate;
  const Eigen::Index m = est.size();
  std::vector<Scalar> mesh{t(0)};
  for (Eigen::Index i = 0; i < m;) {
    const Scalar e = est(i);
    if (e > tol) {
      // k pieces reduce the estimate by k^p; aim at half the tolerance, 2 to 4 pieces.
      const Scalar wanted = std::ceil(std::pow(e / (Scalar(0.5) * tol), Scalar(1) / order));
      const int pieces = std::isfinite(wanted) ? std::clamp(static_cast<int>(wanted), 2, 4) : 4;
      for (int k = 1; k < pieces; ++k)
        mesh.push_back(t(i) + (t(i + 1) - t(i)) * Scalar(k) / Scalar(pieces));
      mesh.push_back(t(i + 1));
      ++i;
    } else if (allow_removal && i + 1 < m && std::max(e, est(i + 1)) < merge_below &&
               (t(i + 2) - t(i)) < Scalar(3) * std::min(t(i + 1) - t(i), t(i + 2) - t(i + 1))) {
      mesh.push_back(t(i + 2));  // merging doubles h: predicted estimate ≤ 2^p·max < tol/4
      i += 2;
    } else {
      mesh.push_back(t(i + 1));
      ++i;
    }
  }
  return Eigen::Map<const VectorXs>(mesh.data(), static_cast<Eigen::Index>(mesh.size()));
}

template <typename Problem>
typename CollocationSolver<Problem>::VectorXs CollocationSolver<Problem>::unknownsOn(
    const VectorXs& mesh, const Solution& interpolant) const {
  const int n = problem_.dim();
  const Eigen::Index m = mesh.size() - 1;
  VectorXs z(n * (mesh.size() + (fourStage() ? 2 * m : 0)));
  for (Eigen::Index i = 0; i <= m; ++i) z.segment(i * n, n) = interpolant.evaluate(mesh(i));
  if (fourStage()) {
    const internal::LobattoFour<Scalar> lob;
    for (Eigen::Index i = 0; i < m; ++i)
      for (int j = 0; j < 2; ++j)
        z.segment(n * (m + 1 + 2 * i + j), n) =
            interpolant.evaluate(mesh(i) + lob.c[j + 1] * (mesh(i + 1) - mesh(i)));
  }
  return z;
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solve(
    const VectorXs& mesh, const MatrixXs& guess) const {
  return solveFrom(mesh, guess, nullptr);
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solve(
    const Solution& previous) const {
  const bool usable = previous.t.size() >= 2 && previous.dy.rows() == previous.y.rows() &&
                      previous.dy.cols() == previous.y.cols();
  return solveFrom(previous.t, previous.y, usable ? &previous : nullptr);
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solveFrom(
    const VectorXs& mesh, const MatrixXs& guess, const Solution* shape) const {
  const int n = problem_.dim();
  const Eigen::Index nodes = mesh.size();
  if (nodes < 2) throw InvalidArgument("collocation: the initial mesh needs at least 2 nodes");
  if (nodes > options_.max_nodes)
    throw InvalidArgument("collocation: the initial mesh has " + std::to_string(nodes) +
                          " nodes, more than max_nodes = " + std::to_string(options_.max_nodes));
  requireAllFinite("collocation: mesh", mesh);
  for (Eigen::Index i = 0; i + 1 < nodes; ++i)
    if (!(mesh(i + 1) > mesh(i)))
      throw InvalidArgument("collocation: mesh must be strictly increasing (t[" +
                            std::to_string(i + 1) + "] <= t[" + std::to_string(i) + "])");
  if (guess.rows() != n || guess.cols() != nodes)
    throw InvalidArgument("collocation: guess is " + std::to_string(guess.rows()) + " × " +
                          std::to_string(guess.cols()) + ", expected n × nodes = " +
                          std::to_string(n) + " × " + std::to_string(nodes));
  requireAllFinite("collocation: guess", guess);
  requireMemory("collocation on the initial mesh of " + std::to_string(nodes) +
                    " nodes (ODE dimension " + std::to_string(n) + ")",
                options_.memoryEstimate(n, nodes));

  Workspace w;
  w.n = n;
  w.na = static_cast<int>(conditions_.left.rows());
  w.abd = AlmostBlockDiagonalSolverTpl<Scalar>(options_.elimination);
  w.mass_lu.compute(problem_.massMatrix());
  if (w.mass_lu.info() != Eigen::Success)
    throw NumericalError("collocation: the mass matrix is singular");
  prepareSplitJacobian(w);
  VectorXs z = Eigen::Map<const VectorXs>(guess.data(), guess.size());
  if (fourStage()) {
    if (shape) {
      z = unknownsOn(mesh, *shape);  // the previous solution's interpolant gives the stages
    } else {
      // Only node values given: the stages from the linear interpolant between them.
      const internal::LobattoFour<Scalar> lob;
      const Eigen::Index m = nodes - 1;
      z.conservativeResize(n * (nodes + 2 * m));
      for (Eigen::Index i = 0; i < m; ++i)
        for (int j = 0; j < 2; ++j)
          z.segment(n * (nodes + 2 * i + j), n) =
              (Scalar(1) - lob.c[j + 1]) * guess.col(i) + lob.c[j + 1] * guess.col(i + 1);
    }
  }
  Solution out;
  VectorXs current_mesh = mesh;
  std::vector<Eigen::Index> sizes_seen;
  bool allow_removal = options_.remove_nodes;
  for (int iteration = 0; iteration < options_.max_mesh_iterations; ++iteration) {
    w.t = current_mesh;
    w.m = static_cast<int>(current_mesh.size()) - 1;
    ++out.mesh_iterations;
    if (!newton(w, z, out)) {
      fillSolution(w, z, out);
      return out;
    }
    estimateError(w, z, out);
    if (options_.progress) options_.progress(w.m + 1, out.max_error_estimate);
    if (!options_.adapt_mesh || out.max_error_estimate <= options_.rel_tol) {
      out.status = BvpStatus::kConverged;
      out.message.clear();
      return out;
    }
    const VectorXs next = adaptMesh(out, allow_removal);
    const std::string over_cap = meshCapExceeded(n, next.size());
    if (!over_cap.empty()) {
      out.status = BvpStatus::kMaxNodes;
      out.message = "meeting rel_tol = " + internal::formatValue(options_.rel_tol) + " needs " +
                    std::to_string(next.size()) + " nodes, " + over_cap + " (max error estimate " +
                    internal::formatValue(out.max_error_estimate) + ")";
      return out;
    }
    // A mesh size seen before means insertion and removal are cycling: stop removing.
    if (std::find(sizes_seen.begin(), sizes_seen.end(), next.size()) != sizes_seen.end())
      allow_removal = false;
    sizes_seen.push_back(next.size());
    VectorXs next_z = unknownsOn(next, out);
    z.swap(next_z);
    current_mesh = next;
  }
  out.status = BvpStatus::kNotConverged;
  out.message = "mesh adaptation did not meet the tolerance in " +
                std::to_string(options_.max_mesh_iterations) + " iterations (max error estimate " +
                internal::formatValue(out.max_error_estimate) + ")";
  return out;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_COLLOCATION_SOLVER_HXX_
