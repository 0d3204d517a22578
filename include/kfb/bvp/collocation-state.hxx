// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_COLLOCATION_STATE_HXX_
#define KFB_BVP_COLLOCATION_STATE_HXX_

#include <Eigen/Core>

#include "kfb/bvp/almost-block-diagonal.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// What every collocation formula shares on one mesh during a solve: the mesh, f = 𝓜⁻¹G at its
/// nodes, the solution at the interval midpoints, the component scales and the elimination of
/// the almost-block-diagonal Newton matrix with the block row being streamed into it.
template <typename Scalar>
struct CollocationState {
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  int n = 0;       // ODE dimension
  int na = 0;      // rows of the left boundary conditions
  int m = 0;       // intervals
  VectorXs t;      // the mesh t_0 < … < t_M
  MatrixXs f;      // f = 𝓜⁻¹G at the nodes (n × (M+1))
  MatrixXs mid;    // the solution at the interval midpoints (n × M)
  VectorXs scale;  // the component scales w_k (size n)
  AlmostBlockDiagonalSolverTpl<Scalar> abd;
  MatrixXs block_left, block_right;  // ∂Φ_i/∂y_i, ∂Φ_i/∂y_{i+1} of the block row being added

  Scalar step(int i) const { return t(i + 1) - t(i); }
  /// The unknowns at the mesh nodes, n·(M+1); a formula's interior stages follow them.
  Eigen::Index nodeUnknowns() const { return static_cast<Eigen::Index>(n) * (m + 1); }
};

/// The vectors of one Newton iteration and its damping state.
template <typename Scalar>
struct NewtonIterate {
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  VectorXs r;          // the residual at z
  VectorXs delta;      // the Newton correction (or the simplified one, in a chord step)
  VectorXs z_trial;    // z + λΔ
  VectorXs r_trial;    // its residual
  VectorXs delta_bar;  // its simplified correction
  Scalar lambda = Scalar(1), theta = Scalar(0);  // damping factor, contraction ‖Δ̄‖/‖Δ‖
};

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_COLLOCATION_STATE_HXX_
