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
                    CollocationJacobians<Problem>& jacobians,
                    int threads)
      : problem_(problem), conditions_(conditions), jacobians_(jacobians), threads_(threads) {}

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

  /// The Newton matrix ∂r/∂z into w.abd; needs w.f and w.mid of z (the last residual()). The
  /// block rows are assembled and eliminated in the ABD's two sweeps, on `threads` threads.
  void factorize(State& w, const VectorXs& z) {
    w.abd.begin(MatrixXs(conditions_.left), MatrixXs(conditions_.right), w.m);
    for (Scratch& s : scratch_) {  // z has changed
      s.j.clear();
      s.varying.clear();
    }
    addBlockRowsBySweep(w, threads_, [&](int i, int half) {
      Scratch& s = scratch_[half];
      if (jacobians_.split())
        splitBlockRow(w, z, i, s);
      else
        denseBlockRow(w, z, i, s);
      w.abd.addBlockRow(i, s.block_left, s.block_right);
    });
    w.abd.finish();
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
  struct Varying {  // split: H and W H at a node
    MatrixXs h, wh;
  };
  struct Scratch {                     // one sweep's
    NodeSlots<MatrixXs> j;             // dense: J at the nodes
    NodeSlots<Varying> varying;        // split
    MatrixXs block_left, block_right;  // ∂Φ_i/∂y_i, ∂Φ_i/∂y_{i+1}
    MatrixXs h_mid, wh_mid, h_mid_l, pq, low_rank, col_s, col_r;  // kept: no allocation per row
  };

  // ∂Φ_i/∂y_i and ∂Φ_i/∂y_{i+1}, with ∂y_{i+½}/∂y_i = I/2 + (h/8)J_i, ∂y_{i+½}/∂y_{i+1} = I/2 −
  // (h/8)J_{i+1}.
  void denseBlockRow(const State& w, const VectorXs& z, int i, Scratch& s) const {
    const int n = w.n;
    const auto jacobian = [&](int node) -> const MatrixXs& {
      return s.j.at(node,
                    [&](MatrixXs& j) { j = jacobians_.dense(w.t(node), z.segment(node * n, n)); });
    };
    const MatrixXs& j_left = jacobian(i);
    const MatrixXs& j_right = jacobian(i + 1);
    const Scalar h = w.step(i);
    const MatrixXs j_mid = jacobians_.dense(w.t(i) + h / Scalar(2), w.mid.col(i));
    s.block_left = -(h / Scalar(6)) * (j_left + Scalar(2) * j_mid);
    s.block_left.diagonal().array() -= Scalar(1);
    s.block_left.noalias() -= (h * h / Scalar(12)) * (j_mid * j_left);
    s.block_right = -(h / Scalar(6)) * (j_right + Scalar(2) * j_mid);
    s.block_right.diagonal().array() += Scalar(1);
    s.block_right.noalias() += (h * h / Scalar(12)) * (j_mid * j_right);
  }

  // With J_k = J₀ + W H_k Cᵀ the products of the Newton blocks expand to
  //   J_½ J_k = J₀² + W (H_½ L) + (P + W H_½ CᵀW) H_k Cᵀ,
  // a rank-r update of the constant J₀² plus updates of the c varying columns only.
  void splitBlockRow(const State& w, const VectorXs& z, int i, Scratch& s) const {
    const CollocationJacobians<Problem>& jac = jacobians_;
    const int n = w.n;
    const Eigen::Index rank = jac.varyingRows(), c = jac.varyingCols();
    const auto varying = [&](int node) -> const Varying& {
      return s.varying.at(node, [&](Varying& v) {
        jac.varying(w.t(node), z.segment(node * n, n), v.h);
        v.wh.noalias() = jac.w_rows * v.h;
      });
    };
    const Varying& left = varying(i);
    const Varying& right = varying(i + 1);
    const Scalar h = w.step(i), h6 = h / Scalar(6), h12 = h * h / Scalar(12);
    jac.varying(w.t(i) + h / Scalar(2), w.mid.col(i), s.h_mid);
    s.wh_mid.noalias() = jac.w_rows * s.h_mid;
    // Constant parts: ∂Φ_i/∂y_i     = −I − (h/2)J₀ − (h²/12)J₀²,
    //                 ∂Φ_i/∂y_{i+1} =  I − (h/2)J₀ + (h²/12)J₀².
    s.block_left = -(h / Scalar(2)) * jac.j0 - h12 * jac.j0_sq;
    s.block_left.diagonal().array() -= Scalar(1);
    s.block_right = -(h / Scalar(2)) * jac.j0 + h12 * jac.j0_sq;
    s.block_right.diagonal().array() += Scalar(1);
    if (rank == 0 || c == 0) return;
    s.h_mid_l.noalias() = s.h_mid * jac.j0_cols;
    s.low_rank.noalias() = jac.w_rows * s.h_mid_l;  // W H_½ L, shared by both blocks
    s.block_left.noalias() -= h12 * s.low_rank;
    s.block_right.noalias() += h12 * s.low_rank;
    s.pq = jac.j0_w;
    s.pq.noalias() += s.wh_mid * jac.w_cols;  // P + W H_½ CᵀW
    s.col_s.noalias() = -h6 * (left.wh + Scalar(2) * s.wh_mid);
    s.col_s.noalias() -= h12 * (s.pq * left.h);
    s.col_r.noalias() = -h6 * (right.wh + Scalar(2) * s.wh_mid);
    s.col_r.noalias() += h12 * (s.pq * right.h);
    for (Eigen::Index b = 0; b < c; ++b) {
      const int col = jac.cols[static_cast<std::size_t>(b)];
      s.block_left.col(col) += s.col_s.col(b);
      s.block_right.col(col) += s.col_r.col(b);
    }
  }

  const Problem& problem_;
  const Conditions& conditions_;
  CollocationJacobians<Problem>& jacobians_;
  int threads_;
  MatrixXs f_mid_;      // f at the midpoints (n × M)
  Scratch scratch_[2];  // one per sweep
};

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_LOBATTO_THREE_STAGE_HXX_
