// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_RICCATI_HPP_
#define KFB_OCP_RICCATI_HPP_

#include <functional>

#include <Eigen/Core>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief Stabilising solution of the continuous algebraic Riccati equation (CARE)
/// \f[ \mathcal R(P) = A^\top P + P A - P B R^{-1} B^\top P + Q = 0 . \f]
template <typename Scalar_>
struct CareSolutionTpl {
  using Scalar = Scalar_;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  MatrixXs P;  ///< symmetric stabilising solution (n × n)
  Scalar relative_residual;  ///< ‖𝓡(P)‖_F / (‖Q‖_F + 2‖AᵀP‖_F + ‖P G P‖_F), G = B R⁻¹ Bᵀ
  Scalar spectral_abscissa;   ///< max Re λ(A − G P) (< 0: closed loop Hurwitz)
  int sign_iterations = 0;    ///< matrix-sign iterations
  int newton_iterations = 0;  ///< Newton (defect-correction) refinement steps
};

/// \brief Dense CARE solver: matrix-sign iteration on the Hamiltonian, refined by Newton.
///
/// 1. sign(H) of H = [[A, −G], [−Q, −Aᵀ]] by the Newton iteration Z ← ½(Z/c + c Z⁻¹) with
///    determinantal scaling c = |det Z|^{1/2n} (Byers 1987); the stable invariant subspace
///    [I; P] is the null space of sign(H) + I, giving P by a least-squares solve.
/// 2. Newton–Kleinman in defect-correction form: (A − GP)ᵀ Δ + Δ (A − GP) = −𝓡(P), P ← P + Δ,
///    while the residual decreases (quadratic convergence from the sign estimate).
/// See docs/math/lqr.md.
template <typename Scalar_>
class CareSolverTpl {
 public:
  using Scalar = Scalar_;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Solution = CareSolutionTpl<Scalar>;

  struct Options {
    int max_sign_iterations = 100;
    Scalar sign_tolerance = Scalar(1e-12);  ///< relative change that ends the sign iteration
    int max_newton_iterations = 20;
    /// Called after every matrix-sign step (1, 2, …) with its relative change, then after every
    /// Newton step with the relative residual, `newton` telling which; for progress lines (one
    /// step is O((2n)³): about 2·10¹² flops at n = 5000).
    std::function<void(int step, Scalar value, bool newton)> progress;
  };

  /// \brief Peak memory of solve() for an n × n A, in bytes: the 2n × 2n Hamiltonian, its LU,
  /// the identity its inverse is solved from, the inverse and the next iterate (20 n²) beside
  /// A, G, Q and Eigen's temporaries: 32 n² in all.
  static double memoryEstimate(Eigen::Index n) {
    return 32.0 * double(sizeof(Scalar)) * double(n) * double(n);
  }

  /// \brief Floating-point operations of one matrix-sign step (LU and inverse of the 2n × 2n
  /// Hamiltonian, 2·(2n)³); a solve takes 10–20 of them and a few Newton steps of about 25 n³.
  static double flopsPerSignStep(Eigen::Index n) {
    return 16.0 * double(n) * double(n) * double(n);
  }

  /// \param[in] a A (n × n)  \param[in] b B (n × m)
  /// \param[in] q Q (n × n, symmetric positive semidefinite)
  /// \param[in] r R (m × m, symmetric positive definite)
  /// \param[in] options iteration limits, tolerances and progress
  /// \throws InvalidArgument for bad sizes, non-finite or non-symmetric/definite Q, R;
  ///         MemoryLimitError if memoryEstimate(n) exceeds the memory limit (kfb/memory-limit.hpp);
  ///         NumericalError if no stabilising solution was found (with diagnostics).
  static Solution solve(const MatrixXs& a,
                        const MatrixXs& b,
                        const MatrixXs& q,
                        const MatrixXs& r,
                        const Options& options);
  static Solution solve(const MatrixXs& a,
                        const MatrixXs& b,
                        const MatrixXs& q,
                        const MatrixXs& r) {
    return solve(a, b, q, r, Options());
  }

  /// \brief 𝓡(P) for G = B R⁻¹ Bᵀ given directly.
  static MatrixXs residual(const MatrixXs& a,
                           const MatrixXs& g,
                           const MatrixXs& q,
                           const MatrixXs& p);
  /// \brief The relative residual defined in CareSolutionTpl.
  static Scalar relativeResidual(const MatrixXs& a,
                                 const MatrixXs& g,
                                 const MatrixXs& q,
                                 const MatrixXs& p);
};

}  // namespace kfb

#include "kfb/ocp/riccati.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::CareSolutionTpl)
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::CareSolverTpl)

#endif  // KFB_OCP_RICCATI_HPP_
