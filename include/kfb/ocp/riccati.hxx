// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_RICCATI_HXX_
#define KFB_OCP_RICCATI_HXX_

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>

#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/ocp/lyapunov.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

template <typename Matrix>
typename Matrix::Scalar spectralAbscissa(const Matrix& m) {
  Eigen::EigenSolver<Matrix> eig(m, false);
  if (eig.info() != Eigen::Success) throw NumericalError("eigenvalue computation failed");
  return eig.eigenvalues().real().maxCoeff();
}

}  // namespace internal

template <typename Scalar>
typename CareSolverTpl<Scalar>::MatrixXs CareSolverTpl<Scalar>::residual(const MatrixXs& a,
                                                                         const MatrixXs& g,
                                                                         const MatrixXs& q,
                                                                         const MatrixXs& p) {
  const MatrixXs atp = a.transpose() * p;
  return atp + atp.transpose() - p * g * p + q;
}

template <typename Scalar>
Scalar CareSolverTpl<Scalar>::relativeResidual(const MatrixXs& a,
                                               const MatrixXs& g,
                                               const MatrixXs& q,
                                               const MatrixXs& p) {
  const MatrixXs atp = a.transpose() * p;
  const MatrixXs pgp = p * g * p;
  const Scalar scale = q.norm() + Scalar(2) * atp.norm() + pgp.norm();
  const Scalar res = (atp + atp.transpose() - pgp + q).norm();
  return scale > Scalar(0) ? res / scale : res;
}

template <typename Scalar>
typename CareSolverTpl<Scalar>::Solution CareSolverTpl<Scalar>::solve(const MatrixXs& a,
                                                                      const MatrixXs& b,
                                                                      const MatrixXs& q,
                                                                      const MatrixXs& r,
                                                                      const Options& options) {
  using std::abs;
  using std::exp;
  using std::log;
  const Eigen::Index n = a.rows();
  const Eigen::Index m = b.cols();
  if (n < 1 || a.cols() != n) throw InvalidArgument("CARE: A must be square and non-empty");
  if (b.rows() != n || m < 1)
    throw InvalidArgument("CARE: B must have " + std::to_string(n) + " rows and >= 1 column");
  if (q.rows() != n || q.cols() != n)
    throw InvalidArgument("CARE: Q must be " + std::to_string(n) + " × " + std::to_string(n));
  if (r.rows() != m || r.cols() != m)
    throw InvalidArgument("CARE: R must be " + std::to_string(m) + " × " + std::to_string(m));
  requireMemory("the dense Riccati (CARE) solve for n = " + std::to_string(n) +
                    " (matrix sign of the 2n x 2n Hamiltonian)",
                memoryEstimate(n));
  requireAllFinite("CARE: A", a);
  requireAllFinite("CARE: B", b);
  requireAllFinite("CARE: Q", q);
  requireAllFinite("CARE: R", r);
  internal::requireSymmetric("CARE: Q", q);
  internal::requireSymmetric("CARE: R", r);
  const Eigen::LLT<MatrixXs> r_chol(r);
  if (r_chol.info() != Eigen::Success)
    throw InvalidArgument("CARE: R must be symmetric positive definite");
  {
    Eigen::SelfAdjointEigenSolver<MatrixXs> q_eig(q, Eigen::EigenvaluesOnly);
    const Scalar q_scale = q.cwiseAbs().maxCoeff();
    if (q_eig.eigenvalues().minCoeff() <
        -Scalar(1e3) * std::numeric_limits<Scalar>::epsilon() * q_scale * Scalar(n))
      throw InvalidArgument("CARE: Q must be positive semidefinite (min eigenvalue " +
                            internal::formatValue(q_eig.eigenvalues().minCoeff()) + ")");
  }
  const MatrixXs g = b * r_chol.solve(b.transpose());

  // 1. Matrix sign function of the Hamiltonian.
  MatrixXs z(2 * n, 2 * n);
  z << a, -g, -q, -a.transpose();
  Solution sol;
  bool converged = false;
  bool scaling = true;
  for (int k = 0; k < options.max_sign_iterations; ++k) {
    const Eigen::PartialPivLU<MatrixXs> lu(z);
    const MatrixXs z_inv = lu.inverse();
    Scalar c = Scalar(1);
    if (scaling) {
      const auto& lu_matrix = lu.matrixLU();
      const Scalar log_det = lu_matrix.diagonal().cwiseAbs().array().log().sum();
      c = exp(log_det / Scalar(2 * n));
      if (!(c > Scalar(0)) || !std::isfinite(c)) c = Scalar(1);
    }
    MatrixXs z_next = Scalar(0.5) * (z / c + c * z_inv);
    if (!z_next.allFinite())
      throw NumericalError("CARE: matrix-sign iteration diverged at step " + std::to_string(k) +
                           " (the Hamiltonian has eigenvalues on or near the imaginary axis: "
                           "is (A, B) stabilisable and (A, Q) detectable?)");
    const Scalar change = (z_next - z).template lpNorm<1>() / z_next.template lpNorm<1>();
    z.swap(z_next);
    sol.sign_iterations = k + 1;
    if (options.progress) options.progress(k + 1, change, false);
    // Scaling speeds up the early phase; switching it off restores quadratic convergence.
    if (change < Scalar(1e-2)) scaling = false;
    if (change <= options.sign_tolerance) {
      converged = true;
      break;
    }
  }
  MatrixXs lhs(2 * n, n), rhs(2 * n, n);
  lhs << z.topRightCorner(n, n), z.bottomRightCorner(n, n) + MatrixXs::Identity(n, n);
  rhs << z.topLeftCorner(n, n) + MatrixXs::Identity(n, n), z.bottomLeftCorner(n, n);
  MatrixXs p = -lhs.colPivHouseholderQr().solve(rhs);
  p = (Scalar(0.5) * (p + p.transpose())).eval();
  if (!p.allFinite())
    throw NumericalError("CARE: no stabilising solution from the matrix sign function after " +
                         std::to_string(sol.sign_iterations) + " iterations");

  // 2. Newton refinement in defect-correction form, keeping the best iterate.
  Scalar best = relativeResidual(a, g, q, p);
  for (int k = 0; k < options.max_newton_iterations; ++k) {
    const MatrixXs f = a - g * p;
    MatrixXs delta;
    try {
      delta = LyapunovSolverTpl<Scalar>::solve(f, residual(a, g, q, p));
    } catch (const NumericalError&) {
      break;  // closed loop not Hurwitz yet; the final check below reports it
    }
    const MatrixXs candidate = p + delta;
    const Scalar res = relativeResidual(a, g, q, candidate);
    if (!(res < best)) break;
    p = (Scalar(0.5) * (candidate + candidate.transpose())).eval();
    best = relativeResidual(a, g, q, p);
    sol.newton_iterations = k + 1;
    if (options.progress) options.progress(k + 1, best, true);
    if (best <= Scalar(4) * std::numeric_limits<Scalar>::epsilon()) break;
  }
  sol.P = p;
  sol.relative_residual = best;
  sol.spectral_abscissa = internal::spectralAbscissa(MatrixXs(a - g * p));
  if (!(sol.spectral_abscissa < Scalar(0)))
    throw NumericalError("CARE: solution is not stabilising: max Re λ(A − GP) = " +
                         internal::formatValue(sol.spectral_abscissa) + " after " +
                         std::to_string(sol.sign_iterations) + " sign iterations (" +
                         (converged ? "converged" : "not converged") + "), relative residual " +
                         internal::formatValue(best) +
                         ". Is (A, B) stabilisable and (A, Q) detectable?");
  return sol;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_RICCATI_HXX_
