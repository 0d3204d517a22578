// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_LYAPUNOV_HXX_
#define KFB_OCP_LYAPUNOV_HXX_

#include <cmath>
#include <complex>
#include <limits>

#include <Eigen/Eigenvalues>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
typename LyapunovSolverTpl<Scalar>::MatrixXs LyapunovSolverTpl<Scalar>::solve(const MatrixXs& f,
                                                                              const MatrixXs& w) {
  const Eigen::Index n = f.rows();
  if (f.cols() != n || w.rows() != n || w.cols() != n)
    throw InvalidArgument("Lyapunov: F and W must be square of equal size");
  requireAllFinite("Lyapunov: F", f);
  requireAllFinite("Lyapunov: W", w);
  using Complex = std::complex<Scalar>;
  using MatrixXc = Eigen::Matrix<Complex, Eigen::Dynamic, Eigen::Dynamic>;
  Eigen::ComplexSchur<MatrixXs> schur(f);
  if (schur.info() != Eigen::Success) throw NumericalError("Lyapunov: Schur decomposition failed");
  const MatrixXc& u = schur.matrixU();
  const MatrixXc& t = schur.matrixT();
  const MatrixXc rhs = -(u.adjoint() * w.template cast<Complex>() * u);
  const MatrixXc t_adjoint = t.adjoint();  // lower triangular

  const Scalar scale = t.cwiseAbs().maxCoeff() + std::numeric_limits<Scalar>::min();
  const Scalar singular_tol = Scalar(100) * std::numeric_limits<Scalar>::epsilon() * scale;
  MatrixXc y(n, n);
  MatrixXc shifted = t_adjoint;
  for (Eigen::Index j = 0; j < n; ++j) {
    // (Tᴴ + t_jj I) y_j = rhs_j − Σ_{k<j} t_kj y_k
    Eigen::Matrix<Complex, Eigen::Dynamic, 1> b = rhs.col(j);
    if (j > 0) b.noalias() -= y.leftCols(j) * t.col(j).head(j);
    for (Eigen::Index i = 0; i < n; ++i) {
      shifted(i, i) = t_adjoint(i, i) + t(j, j);
      if (std::abs(shifted(i, i)) <= singular_tol)
        throw NumericalError(
            "Lyapunov: singular equation, eigenvalues of F sum to ~0 (|λ_i + conj(λ_j)| = " +
            internal::formatValue(std::abs(shifted(i, i))) + ")");
    }
    y.col(j) = shifted.template triangularView<Eigen::Lower>().solve(b);
  }
  MatrixXs x = (u * y * u.adjoint()).real();
  if ((w - w.transpose()).cwiseAbs().maxCoeff() == Scalar(0))
    x = (Scalar(0.5) * (x + x.transpose())).eval();
  return x;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_LYAPUNOV_HXX_
