// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_LOBATTO_FOUR_STAGE_HXX_
#define KFB_BVP_LOBATTO_FOUR_STAGE_HXX_

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/LU>

#include "kfb/bvp/collocation-jacobians.hxx"
#include "kfb/bvp/collocation-state.hxx"
#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// The 4-stage Lobatto IIIA tableau: nodes c, matrix A (row 0 zero, row 3 = b), weights b, and the
/// weights b_k(½) of its continuous extension at the midpoint.
template <typename Scalar>
struct LobattoFourTableau {
  Scalar c[4], a[4][4], b[4], half[4];
  LobattoFourTableau() {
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

/// The 4-stage Lobatto IIIA formula (order 6 at the mesh points, as bvp5c). Unknowns
/// [y_0 … y_M; Y_{0,1} Y_{0,2} … Y_{M−1,2}]: the mesh values, then the two interior stages of
/// each interval. Residuals [B_a y_0 − g_a; Φ_0 … Φ_{M−1}; B_b y_M − g_b; ψ_{0,1} ψ_{0,2} …] with,
/// per interval, f_k = f(t_i + c_k h, Y_k), Y_0 = y_i, Y_3 = y_{i+1}:
///     Φ_i = y_{i+1} − y_i − h Σ_k b_k f_k,   ψ_{i,j} = Y_j − y_i − h Σ_k a_jk f_k.
/// The stages are eliminated per interval (a local 2n × 2n LU), which leaves on the mesh values
/// the same almost-block-diagonal structure as the 3-stage formula.
template <typename Problem>
class LobattoFourStage {
 public:
  using Scalar = typename Problem::Scalar;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Conditions = SeparatedBoundaryConditionsTpl<Scalar>;
  using State = CollocationState<Scalar>;
  using Solution = BvpSolutionTpl<Scalar>;

  static constexpr int kInteriorStages = 2;
  static constexpr int kInterpolantOrder = 5;  // quartic: the error estimate scales as h^5
  static constexpr bool kKeepsMidValues = true;

  LobattoFourStage(const Problem& problem,
                   const Conditions& conditions,
                   CollocationJacobians<Problem>& jacobians,
                   int threads)
      : problem_(problem), conditions_(conditions), jacobians_(jacobians), threads_(threads) {}

  /// The residuals; sets w.f, the stages' f and w.mid (the continuous extension at ½) for z.
  void residual(State& w, const VectorXs& z, VectorXs& r) {
    const int n = w.n;
    const Eigen::Index nodes = w.nodeUnknowns();
    MatrixXs g(n, w.m + 1), g_stage(n, 2 * w.m);
    for (int i = 0; i <= w.m; ++i) problem_.rhs(w.t(i), z.segment(i * n, n), g.col(i));
    for (int i = 0; i < w.m; ++i)
      for (int j = 0; j < 2; ++j)
        problem_.rhs(w.t(i) + tableau_.c[j + 1] * w.step(i), z.segment(nodes + (2 * i + j) * n, n),
                     g_stage.col(2 * i + j));
    w.f = jacobians_.solveMass(g);
    f_stage_ = jacobians_.solveMass(g_stage);
    r.resize(z.size());
    w.mid.resize(n, w.m);
    r.head(w.na) = conditions_.left * z.head(n) - conditions_.left_value;
    VectorXs sum(n);
    for (int i = 0; i < w.m; ++i) {
      const Scalar h = w.step(i);
      const auto f = [&](int k) {
        return k == 0 ? w.f.col(i) : k == 3 ? w.f.col(i + 1) : f_stage_.col(2 * i + k - 1);
      };
      const auto y_i = z.segment(i * n, n);
      auto weighted = [&](const Scalar* weights) -> const VectorXs& {
        sum = weights[0] * f(0) + weights[1] * f(1) + weights[2] * f(2) + weights[3] * f(3);
        return sum;
      };
      r.segment(w.na + i * n, n) = z.segment((i + 1) * n, n) - y_i - h * weighted(tableau_.b);
      for (int j = 1; j <= 2; ++j)
        r.segment(nodes + (2 * i + j - 1) * n, n) =
            z.segment(nodes + (2 * i + j - 1) * n, n) - y_i - h * weighted(tableau_.a[j]);
      w.mid.col(i) = y_i + h * weighted(tableau_.half);
    }
    r.segment(nodes - (n - w.na), n - w.na) =
        conditions_.right * z.segment(nodes - n, n) - conditions_.right_value;
  }

  /// Per interval the stage rows ψ = [ψ_1; ψ_2] are eliminated locally: with K = ∂ψ/∂Y
  /// (2n × 2n), ΔY = K⁻¹(b_ψ − ∂ψ/∂y_i Δy_i − ∂ψ/∂y_{i+1} Δy_{i+1}), which leaves on the mesh
  /// values S_i = ∂Φ/∂y_i − ∂Φ/∂Y K⁻¹∂ψ/∂y_i and R_i = ∂Φ/∂y_{i+1} − ∂Φ/∂Y K⁻¹∂ψ/∂y_{i+1}.
  /// \throws NumericalError for a singular stage system
  void factorize(State& w, const VectorXs& z) {
    w.abd.begin(MatrixXs(conditions_.left), MatrixXs(conditions_.right), w.m);
    stage_lu_.resize(w.m);
    stage_left_.resize(w.m);
    stage_right_.resize(w.m);
    phi_stage_.resize(w.m);
    for (Scratch& s : scratch_) s.j.clear();  // z has changed
    addBlockRowsBySweep(w, threads_, [&](int i, int half) {
      Scratch& s = scratch_[half];
      blockRow(w, z, i, s);
      w.abd.addBlockRow(i, s.block_left, s.block_right);
    });
    w.abd.finish();
  }

  /// b ← (∂r/∂z)⁻¹ b: condense the stage rows, solve on the mesh values, recover the stages.
  void solveNewtonSystem(const State& w, VectorXs& b) const {
    const int n = w.n;
    const Eigen::Index nodes = w.nodeUnknowns();
    VectorXs u;
    for (int i = 0; i < w.m; ++i) {  // condense: b_Φ ← b_Φ − ∂Φ/∂Y K⁻¹ b_ψ
      auto stage = b.segment(nodes + 2 * i * n, 2 * n);
      u = stage_lu_[i].solve(stage);
      stage = u;
      b.segment(w.na + i * n, n).noalias() -= phi_stage_[i] * u;
    }
    w.abd.solveInPlace(b.head(nodes));
    for (int i = 0; i < w.m; ++i) {  // recover ΔY = K⁻¹b_ψ − X_i Δy_i − X_{i+1} Δy_{i+1}
      auto stage = b.segment(nodes + 2 * i * n, 2 * n);
      stage.noalias() -= stage_left_[i] * b.segment(i * n, n);
      stage.noalias() -= stage_right_[i] * b.segment((i + 1) * n, n);
    }
  }

  /// The residual of the interpolant is sampled at ½ and ½ ± √15/10 (as bvp5c).
  static std::vector<Scalar> errorSamples() {
    return {Scalar(0.5) - std::sqrt(Scalar(15)) / Scalar(10), Scalar(0.5),
            Scalar(0.5) + std::sqrt(Scalar(15)) / Scalar(10)};
  }

  /// The interior stages of z (after its n·(M+1) node values) from an interpolant.
  static void stagesFrom(const VectorXs& mesh, const Solution& interpolant, VectorXs& z) {
    const LobattoFourTableau<Scalar> tableau;
    const Eigen::Index n = interpolant.y.rows(), m = mesh.size() - 1;
    for (Eigen::Index i = 0; i < m; ++i)
      for (int j = 0; j < 2; ++j)
        z.segment(n * (m + 1 + 2 * i + j), n) =
            interpolant.evaluate(mesh(i) + tableau.c[j + 1] * (mesh(i + 1) - mesh(i)));
  }
  /// The same when only node values are known: the stages from the linear interpolant.
  static void stagesFromNodes(const MatrixXs& nodes, VectorXs& z) {
    const LobattoFourTableau<Scalar> tableau;
    const Eigen::Index n = nodes.rows(), m = nodes.cols() - 1;
    for (Eigen::Index i = 0; i < m; ++i)
      for (int j = 0; j < 2; ++j)
        z.segment(n * (m + 1 + 2 * i + j), n) =
            (Scalar(1) - tableau.c[j + 1]) * nodes.col(i) + tableau.c[j + 1] * nodes.col(i + 1);
  }

 private:
  struct Scratch {                     // one sweep's
    NodeSlots<MatrixXs> j;             // J at the nodes
    MatrixXs jac[4];                   // J at the interval's four stages
    MatrixXs k, k_left, k_right;       // K, ∂ψ/∂y_i, ∂ψ/∂y_{i+1}
    MatrixXs block_left, block_right;  // S_i, R_i
  };

  // S_i, R_i into s, and interval i's stage elimination into stage_lu_, stage_left_,
  // stage_right_, phi_stage_.
  void blockRow(const State& w, const VectorXs& z, int i, Scratch& s) {
    const int n = w.n;
    const Eigen::Index nodes = w.nodeUnknowns();
    const Scalar h = w.step(i);
    const auto atNode = [&](int node) -> const MatrixXs& {
      return s.j.at(node,
                    [&](MatrixXs& j) { j = jacobians_.at(w.t(node), z.segment(node * n, n)); });
    };
    s.jac[0] = atNode(i);
    s.jac[3] = atNode(i + 1);
    for (int j = 1; j <= 2; ++j)
      s.jac[j] =
          jacobians_.at(w.t(i) + tableau_.c[j] * h, z.segment(nodes + (2 * i + j - 1) * n, n));
    eliminateStages(i, h, s);
    auto& phi = phi_stage_[i];
    phi.resize(n, 2 * n);
    phi.leftCols(n) = (-h * tableau_.b[1]) * s.jac[1];
    phi.rightCols(n) = (-h * tableau_.b[2]) * s.jac[2];
    s.block_left = (-h * tableau_.b[0]) * s.jac[0];
    s.block_left.diagonal().array() -= Scalar(1);
    s.block_left.noalias() -= phi * stage_left_[i];
    s.block_right = (-h * tableau_.b[3]) * s.jac[3];
    s.block_right.diagonal().array() += Scalar(1);
    s.block_right.noalias() -= phi * stage_right_[i];
  }

  // The LU of K = ∂ψ/∂Y of interval i and K⁻¹∂ψ/∂y_i, K⁻¹∂ψ/∂y_{i+1}, from the Jacobians at its
  // four stages (s.jac).
  void eliminateStages(int i, Scalar h, Scratch& s) {
    const MatrixXs(&jac)[4] = s.jac;
    const Eigen::Index n = jac[0].rows();
    MatrixXs& k = s.k;
    MatrixXs& k_left = s.k_left;
    MatrixXs& k_right = s.k_right;
    k.resize(2 * n, 2 * n);
    k_left.resize(2 * n, n);
    k_right.resize(2 * n, n);
    for (int j = 1; j <= 2; ++j) {
      for (int l = 1; l <= 2; ++l) {
        auto block = k.block((j - 1) * n, (l - 1) * n, n, n);
        block = (-h * tableau_.a[j][l]) * jac[l];
        if (j == l) block.diagonal().array() += Scalar(1);
      }
      k_left.middleRows((j - 1) * n, n) = (-h * tableau_.a[j][0]) * jac[0];
      k_left.middleRows((j - 1) * n, n).diagonal().array() -= Scalar(1);
      k_right.middleRows((j - 1) * n, n) = (-h * tableau_.a[j][3]) * jac[3];
    }
    auto& lu = stage_lu_[i];
    lu.compute(k);
    const Scalar rcond = lu.rcond();
    if (!(rcond > Scalar(100) * std::numeric_limits<Scalar>::epsilon()))
      throw NumericalError("the stage system of interval " + std::to_string(i) +
                           " is singular (rcond " + internal::formatValue(rcond) + ")");
    stage_left_[i] = lu.solve(k_left);
    stage_right_[i] = lu.solve(k_right);
  }

  const Problem& problem_;
  const Conditions& conditions_;
  CollocationJacobians<Problem>& jacobians_;
  const LobattoFourTableau<Scalar> tableau_;
  MatrixXs f_stage_;  // f at the interior stages (n × 2M, columns 2i and 2i+1)
  // Per interval: the LU of K, K⁻¹∂ψ/∂y_i, K⁻¹∂ψ/∂y_{i+1} and ∂Φ/∂Y.
  std::vector<Eigen::PartialPivLU<MatrixXs>> stage_lu_;
  std::vector<MatrixXs> stage_left_, stage_right_, phi_stage_;
  int threads_;
  Scratch scratch_[2];  // one per sweep
};

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_LOBATTO_FOUR_STAGE_HXX_
