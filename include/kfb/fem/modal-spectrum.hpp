// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_MODAL_SPECTRUM_HPP_
#define KFB_FEM_MODAL_SPECTRUM_HPP_

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/fem/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Undamped eigenfrequencies ω of the generalised problem K φ = ω² M φ.
template <typename Scalar_>
struct ModalSpectrumTpl {
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  VectorXs omega;       ///< all ω = √max(λ, 0), ascending (rigid modes first)
  int num_rigid_modes;  ///< modes with λ ≤ rigid_tolerance·λ_max
  Scalar omega_min;     ///< smallest elastic ω (rigid modes excluded)
  Scalar omega_max;     ///< largest ω

  /// Largest problem the dense solver accepts (n × n with n ≤ kMaxDenseSize): the modal
  /// analysis is a diagnostic, O(n³), and the only dense n × n step of the model.
  static constexpr int kMaxDenseSize = 4000;

  /// Peak memory of compute() for n × n matrices, in bytes: dense K and M, the Cholesky factor
  /// of M, the reduced matrix and its tridiagonal reduction (about 5 n²).
  static double memoryEstimate(Eigen::Index n) {
    return 5.0 * double(sizeof(Scalar)) * double(n) * double(n);
  }

  /// \param[in] stiffness K (n × n, symmetric positive semidefinite)
  /// \param[in] mass M (n × n, symmetric positive definite)
  /// \param[in] rigid_tolerance relative threshold on λ for a rigid-body mode (in (0, 1))
  /// \throws InvalidArgument for mismatched sizes or n > kMaxDenseSize; MemoryLimitError if
  ///         memoryEstimate(n) exceeds the memory limit;
  ///         NumericalError if M is not positive definite.
  static ModalSpectrumTpl compute(
      const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& stiffness,
      const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& mass,
      Scalar rigid_tolerance = Scalar(1e-8));
};

}  // namespace kfb

#include "kfb/fem/modal-spectrum.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::ModalSpectrumTpl)

#endif  // KFB_FEM_MODAL_SPECTRUM_HPP_
