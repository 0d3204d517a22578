// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_LOBATTO_THREE_STAGE_HXX_
#define KFB_BVP_LOBATTO_THREE_STAGE_HXX_

#include <cmath>
#include <vector>

#include "kfb/bvp/collocation-jacobians.hxx"
#include "kfb/bvp/collocation-state.hxx"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// The 3-stage Lobatto IIIA formula (Hermite–Simpson, order 4 at the mesh points), its midpoint
/// stage condensed explicitly as in bvp4c: per interval, h = t_{i+1} − t_i,
///     y_{i+½} = (y_i + y_{i+1})/2 − (h/8)(f_{i+1} − f_i),
///     Φ_i = y_{i+1} − y_i − (h/6)(f_i + 4 f_{i+½} + f_{i+1}) = 0.
/// The unknowns are the mesh values only.
template <typename Problem>
class LobattoThreeStage {
 public:
  using Scalar = typename Problem::Scalar;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Conditions = SeparatedBoundaryConditionsTpl<Scalar>;
  using State = CollocationState<Scalar>;

  static constexpr int kInteriorStages = 0;    // Newton unknowns per interval beside the nodes
  static constexpr int kInterpolantOrder = 4;  // the error estimate scales as h^4 (cubic)
  static constexpr bool kKeepsMidValues = false;

  LobattoThreeStage(const Problem& problem,
                    const Conditions& conditions,
                    CollocationJacobians<Problem>& jacobians)
      : problem_(problem), conditions_(conditions), jacobians_(jacobians) {}

  /// Residuals [B_a y_0 − g_a; Φ_0 … Φ_{M−1}; B_b y_M − g_b]; sets w.f and w.mid for z.
  void residual(State& w, const VectorXs& z, VectorXs& r) {
    const int n = w.n;
    MatrixXs g(n, w.m + 1);
    for (int i = 0; i <= w.m; ++i) problem_.rhs(w.t(i), z.segment(i * n, n), g.col(i));
    w.f = jacobians_.solveMass(g);
    w.mid.resize(n, w.m);
    MatrixXs g_mid(n, w.m);
    for (int i = 0; i < w.m; ++i) {
      const Scalar h = w.step(i);
      w.mid.col(i) = Scalar(0.5) * (z.segment(i * n, n) + z.segment((i + 1) * n, n)) -
                     (h / Scalar(8)) * (w.f.col(i + 1) - w.f.col(i));
      problem_.rhs(w.t(i) + h / Scalar(2), w.mid.col(i), g_mid.col(i));
    }
    f_mid_ = jacobians_.solveMass(g_mid);
    r.resize(z.size());
    r.head(w.na) = conditions_.left * z.head(n) - conditions_.left_value;
    for (int i = 0; i < w.m; ++i) {
      const Scalar h = w.step(i);
      r.segment(w.na + i * n, n) =
          z.segment((i + 1) * n, n) - z.segment(i * n, n) -
          (h / Scalar(6)) * (w.f.col(i) + Scalar(4) * f_mid_.col(i) + w.f.col(i + 1));
    }
    r.tail(n - w.na) = conditions_.right * z.tail(n) - conditions_.right_value;
  }

  /// The Newton matrix ∂r/∂z into w.abd; needs w.f and w.mid of z (the last residual()).
  void factorize(State& w, const VectorXs& z) {
    w.abd.begin(MatrixXs(conditions_.left), w.m);
    if (jacobians_.split())
      addSplitBlocks(w, z);
    else
      addDenseBlocks(w, z);
    w.abd.finish(MatrixXs(conditions_.right));
  }

  /// b ← (∂r/∂z)⁻¹ b.
  void solveNewtonSystem(const State& w, VectorXs& b) const { w.abd.solveInPlace(b); }

  /// The points τ ∈ (0, 1) of an interval where the residual of the interpolant is sampled for
  /// the error estimate: the interior 5-point Lobatto nodes ½ ± √(3/7)/2.
  static std::vector<Scalar> errorSamples() {
    return {Scalar(0.5) - std::sqrt(Scalar(3) / Scalar(7)) / Scalar(2),
            Scalar(0.5) + std::sqrt(Scalar(3) / Scalar(7)) / Scalar(2)};
  }

 private:
  // ∂Φ_i/∂y_i and ∂Φ_i/∂y_{i+1}, with ∂y_{i+½}/∂y_i = I/2 + (h/8)J_i, ∂y_{i+½}/∂y_{i+1} = I/2 −
  // (h/8)J_{i+1}.
  void addDenseBlocks(State& w, const VectorXs& z) {
    const int n = w.n;
    const MatrixXs eye = MatrixXs::Identity(n, n);
    MatrixXs j_left = jacobians_.dense(w.t(0), z.head(n));
    for (int i = 0; i < w.m; ++i) {
      const Scalar h = w.step(i);
      const MatrixXs j_right = jacobians_.dense(w.t(i + 1), z.segment((i + 1) * n, n));
      const MatrixXs j_mid = jacobians_.dense(w.t(i) + h / Scalar(2), w.mid.col(i));
      w.block_left = -eye - (h / Scalar(6)) * (j_left + Scalar(2) * j_mid);
      w.block_left.noalias() -= (h * h / Scalar(12)) * (j_mid * j_left);
      w.block_right = eye - (h / Scalar(6)) * (j_right + Scalar(2) * j_mid);
      w.block_right.noalias() += (h * h / Scalar(12)) * (j_mid * j_right);
      w.abd.addBlockRow(w.block_left, w.block_right);
      j_left = j_right;
    }
  }

  // With J_k = J₀ + W H_k Cᵀ the products of the Newton blocks expand to
  //   J_½ J_k = J₀² + W (H_½ L) + (P + W H_½ CᵀW) H_k Cᵀ,
  // a rank-r update of the constant J₀² plus updates of the c varying columns only.
  void addSplitBlocks(State& w, const VectorXs& z) {
    const CollocationJacobians<Problem>& s = jacobians_;
    const int n = w.n;
    const Eigen::Index rank = s.varyingRows(), c = s.varyingCols();
    MatrixXs h_left, h_right, h_mid, wh_left, wh_right, wh_mid, pq, low_rank, col_s, col_r;
    s.varying(w.t(0), z.head(n), h_left);
    wh_left.noalias() = s.w_rows * h_left;
    for (int i = 0; i < w.m; ++i) {
      const Scalar h = w.step(i), h6 = h / Scalar(6), h12 = h * h / Scalar(12);
      s.varying(w.t(i + 1), z.segment((i + 1) * n, n), h_right);
      s.varying(w.t(i) + h / Scalar(2), w.mid.col(i), h_mid);
      wh_right.noalias() = s.w_rows * h_right;
      wh_mid.noalias() = s.w_rows * h_mid;
      // Constant parts: ∂Φ_i/∂y_i     = −I − (h/2)J₀ − (h²/12)J₀²,
      //                 ∂Φ_i/∂y_{i+1} =  I − (h/2)J₀ + (h²/12)J₀².
      w.block_left = -(h / Scalar(2)) * s.j0 - h12 * s.j0_sq;
      w.block_left.diagonal().array() -= Scalar(1);
      w.block_right = -(h / Scalar(2)) * s.j0 + h12 * s.j0_sq;
      w.block_right.diagonal().array() += Scalar(1);
      if (rank > 0 && c > 0) {
        low_rank.noalias() = s.w_rows * (h_mid * s.j0_cols);  // W H_½ L, shared by both blocks
        w.block_left.noalias() -= h12 * low_rank;
        w.block_right.noalias() += h12 * low_rank;
        pq = s.j0_w;
        pq.noalias() += wh_mid * s.w_cols;  // P + W H_½ CᵀW
        col_s.noalias() = -h6 * (wh_left + Scalar(2) * wh_mid);
        col_s.noalias() -= h12 * (pq * h_left);
        col_r.noalias() = -h6 * (wh_right + Scalar(2) * wh_mid);
        col_r.noalias() += h12 * (pq * h_right);
        for (Eigen::Index b = 0; b < c; ++b) {
          const int col = s.cols[static_cast<std::size_t>(b)];
          w.block_left.col(col) += col_s.col(b);
          w.block_right.col(col) += col_r.col(b);
        }
      }
      w.abd.addBlockRow(w.block_left, w.block_right);
      h_left.swap(h_right);
      wh_left.swap(wh_right);
    }
  }

  const Problem& problem_;
  const Conditions& conditions_;
  CollocationJacobians<Problem>& jacobians_;
  MatrixXs f_mid_;  // f at the midpoints (n × M)
};

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_LOBATTO_THREE_STAGE_HXX_
