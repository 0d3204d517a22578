// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_MODAL_SPECTRUM_HXX_
#define KFB_FEM_MODAL_SPECTRUM_HXX_

#include <cmath>
#include <string>

#include <Eigen/Eigenvalues>

#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
ModalSpectrumTpl<Scalar> ModalSpectrumTpl<Scalar>::compute(
    const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& stiffness,
    const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& mass,
    Scalar rigid_tolerance) {
  const Eigen::Index n = stiffness.rows();
  if (stiffness.cols() != n || mass.rows() != n || mass.cols() != n)
    throw InvalidArgument("ModalSpectrum: K and M must be square of equal size");
  if (n < 1) throw InvalidArgument("ModalSpectrum: empty matrices");
  if (n > kMaxDenseSize)
    internal::throwOutOfRange("ModalSpectrum: matrix size", n,
                              "at most " + std::to_string(kMaxDenseSize) + " (dense solver)");
  if (!(rigid_tolerance > Scalar(0) && rigid_tolerance < Scalar(1)))
    internal::throwOutOfRange("ModalSpectrum: rigid_tolerance", rigid_tolerance,
                              "a number in (0, 1)");
  requireMemory("the modal analysis (dense generalised eigenproblem) of size " + std::to_string(n),
                memoryEstimate(n));
  using Dense = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  const Dense k = Dense(stiffness);
  const Dense m = Dense(mass);
  Eigen::GeneralizedSelfAdjointEigenSolver<Dense> solver(k, m, Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success)
    throw NumericalError(
        "ModalSpectrum: generalised eigenproblem failed (is M positive definite?)");
  const VectorXs lambda = solver.eigenvalues();  // ascending
  ModalSpectrumTpl spectrum;
  spectrum.omega = lambda.cwiseMax(Scalar(0)).cwiseSqrt();
  const Scalar lambda_max = lambda(n - 1);
  spectrum.num_rigid_modes = 0;
  while (spectrum.num_rigid_modes < n &&
         lambda(spectrum.num_rigid_modes) <= rigid_tolerance * lambda_max)
    ++spectrum.num_rigid_modes;
  spectrum.omega_max = spectrum.omega(n - 1);
  spectrum.omega_min =
      spectrum.num_rigid_modes < n ? spectrum.omega(spectrum.num_rigid_modes) : Scalar(0);
  return spectrum;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_MODAL_SPECTRUM_HXX_
