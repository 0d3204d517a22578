// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_LYAPUNOV_HPP_
#define KFB_OCP_LYAPUNOV_HPP_

#include <Eigen/Core>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief Dense solver of the continuous Lyapunov equation Fᵀ X + X F + W = 0.
///
/// Bartels–Stewart in complex arithmetic: with the complex Schur form F = U T Uᴴ the equation
/// becomes Tᴴ Y + Y T = −Uᴴ W U, solved column by column by forward substitution (Tᴴ is lower
/// triangular), then X = U Y Uᴴ. Solvable iff λ_i(F) + conj(λ_j(F)) ≠ 0 for all i, j — in
/// particular for Hurwitz F. O(n³).
template <typename Scalar_>
class LyapunovSolverTpl {
 public:
  using Scalar = Scalar_;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// \param[in] f F (n × n)  \param[in] w W (n × n, symmetric for a symmetric X)
  /// \return X (n × n), symmetrised when W is symmetric.
  /// \throws InvalidArgument on size mismatch or non-finite input;
  ///         NumericalError if the equation is (numerically) singular.
  static MatrixXs solve(const MatrixXs& f, const MatrixXs& w);
};

}  // namespace kfb

#include "kfb/ocp/lyapunov.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::LyapunovSolverTpl)

#endif  // KFB_OCP_LYAPUNOV_HPP_
