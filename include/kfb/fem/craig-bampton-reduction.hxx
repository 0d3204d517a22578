// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_CRAIG_BAMPTON_REDUCTION_HXX_
#define KFB_FEM_CRAIG_BAMPTON_REDUCTION_HXX_

#include <limits>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

// The neglected-effective-mass fraction ε(r) a reduction is asked to stay below.
template <typename Scalar>
void requireEffectiveMassTolerance(Scalar tolerance) {
  if (!(tolerance > Scalar(0) && tolerance < Scalar(1)))
    throwOutOfRange("reduction.tol", double(tolerance), "a number in (0, 1)");
}

}  // namespace internal

template <typename Scalar>
CraigBamptonReductionTpl<Scalar>::CraigBamptonReductionTpl(const SparseMatrixXs& mass,
                                                           const SparseMatrixXs& stiffness,
                                                           const std::vector<int>& interface_dofs,
                                                           int modes)
    : CraigBamptonReductionTpl(mass, stiffness, interface_dofs, modes, std::nullopt) {}

template <typename Scalar>
CraigBamptonReductionTpl<Scalar> CraigBamptonReductionTpl<Scalar>::withNeglectedEffectiveMass(
    const SparseMatrixXs& mass,
    const SparseMatrixXs& stiffness,
    const std::vector<int>& interface_dofs,
    Scalar tolerance) {
  return CraigBamptonReductionTpl(mass, stiffness, interface_dofs, 0, tolerance);
}

template <typename Scalar>
CraigBamptonReductionTpl<Scalar>::CraigBamptonReductionTpl(const SparseMatrixXs& mass,
                                                           const SparseMatrixXs& stiffness,
                                                           const std::vector<int>& interface_dofs,
                                                           int modes,
                                                           std::optional<Scalar> tolerance)
    : interface_(interface_dofs), modes_(modes) {
  const Eigen::Index n = mass.rows();
  if (n < 1 || mass.cols() != n || stiffness.rows() != n || stiffness.cols() != n)
    throw InvalidArgument("Craig-Bampton reduction: M and K must be square of equal size (got " +
                          std::to_string(mass.rows()) + "x" + std::to_string(mass.cols()) +
                          " and " + std::to_string(stiffness.rows()) + "x" +
                          std::to_string(stiffness.cols()) + ")");
  if (interface_dofs.empty())
    throw InvalidArgument(
        "Craig-Bampton reduction: no interface dofs (the dofs the inputs act on)");
  std::vector<char> is_interface(static_cast<std::size_t>(n), 0);
  for (int d : interface_dofs) {
    if (d < 0 || d >= n || is_interface[std::size_t(d)])
      throw InvalidArgument("Craig-Bampton reduction: interface dof " + std::to_string(d) +
                            " is outside [0, " + std::to_string(n) + ") or repeated");
    is_interface[std::size_t(d)] = 1;
  }
  std::vector<int> internal;
  for (int d = 0; d < n; ++d)
    if (!is_interface[std::size_t(d)]) internal.push_back(d);
  const Eigen::Index nb = static_cast<Eigen::Index>(internal.size()),
                     ni = static_cast<Eigen::Index>(interface_.size());
  if (nb == 0)
    throw InvalidArgument("Craig-Bampton reduction: every dof is an interface dof, none to reduce");
  if (modes < 0 || modes > nb)
    internal::throwOutOfRange("reduction modes", modes,
                              "an integer in [0, " + std::to_string(nb) + "] (the internal dofs)");
  if (tolerance) internal::requireEffectiveMassTolerance(*tolerance);
  if (nb > kMaxInternalDofs)
    internal::throwOutOfRange(
        "Craig-Bampton reduction: internal dofs", nb,
        "at most " + std::to_string(kMaxInternalDofs) + " (dense fixed-interface eigenproblem)");
  requireMemory(
      "the Craig-Bampton reduction's fixed-interface eigenproblem of size " + std::to_string(nb),
      memoryEstimate(nb));

  const MatrixXs k = MatrixXs(stiffness), m = MatrixXs(mass);
  const MatrixXs kbb = k(internal, internal), mbb = m(internal, internal),
                 kbi = k(internal, interface_), mbi = m(internal, interface_);
  Eigen::GeneralizedSelfAdjointEigenSolver<MatrixXs> eigen(kbb, mbb, Eigen::ComputeEigenvectors);
  if (eigen.info() != Eigen::Success)
    throw NumericalError(
        "Craig-Bampton reduction: the fixed-interface eigenproblem failed (is M positive "
        "definite?)");
  // A rigid motion left with the interface held shows as λ ≈ 0 (a Cholesky of K_bb may still
  // pass on rounding): the static modes would then be meaningless.
  const VectorXs& lambda = eigen.eigenvalues();
  if (!(lambda(0) > Scalar(1e-10) * lambda(nb - 1)))
    throw NumericalError(
        "Craig-Bampton reduction: K_bb is singular (lowest fixed-interface eigenvalue " +
        std::to_string(double(lambda(0))) + ", highest " + std::to_string(double(lambda(nb - 1))) +
        ") — with the interface dofs held, the structure still has a rigid motion");
  const Eigen::LLT<MatrixXs> kbb_llt(kbb);
  if (kbb_llt.info() != Eigen::Success)
    throw NumericalError("Craig-Bampton reduction: K_bb is not positive definite");
  const MatrixXs psi = -kbb_llt.solve(kbi);  // static constraint modes
  omega_ = eigen.eigenvalues().cwiseMax(Scalar(0)).cwiseSqrt();
  // Mode j's participation in the interface's inertial load F = M_bb Ψ + M_bi: L_j = φ_jᵀF.
  effective_mass_ = (eigen.eigenvectors().transpose() * (mbb * psi + mbi)).rowwise().squaredNorm();
  if (tolerance) modes = modes_ = modesForNeglectedEffectiveMass(*tolerance);

  // Each mode's sign fixed (its largest entry positive), so that the reduced coordinates — and a
  // surrogate trained in them — do not depend on the eigensolver's arbitrary choice.
  MatrixXs phi = eigen.eigenvectors().leftCols(modes);
  for (Eigen::Index c = 0; c < modes; ++c) {
    Eigen::Index largest = 0;
    phi.col(c).cwiseAbs().maxCoeff(&largest);
    if (phi(largest, c) < Scalar(0)) phi.col(c) = -phi.col(c);
  }
  basis_ = MatrixXs::Zero(n, modes + ni);
  for (Eigen::Index row = 0; row < nb; ++row) {
    if (modes > 0)  // no modes: phi has no storage, and a row of it would offset a null pointer
      basis_.row(internal[std::size_t(row)]).head(modes) = phi.row(row);
    basis_.row(internal[std::size_t(row)]).tail(ni) = psi.row(row);
  }
  for (Eigen::Index c = 0; c < ni; ++c) basis_(interface_[std::size_t(c)], modes + c) = Scalar(1);
  const MatrixXs mt = mass * basis_;
  reduced_mass_ = basis_.transpose() * mt;
  const Eigen::LLT<MatrixXs> mr_llt(reduced_mass_);
  if (mr_llt.info() != Eigen::Success)
    throw NumericalError("Craig-Bampton reduction: Tᵀ M T is not positive definite");
  projector_ = mr_llt.solve(mt.transpose());
}

template <typename Scalar>
typename CraigBamptonReductionTpl<Scalar>::MatrixXs CraigBamptonReductionTpl<Scalar>::reduce(
    const SparseMatrixXs& a) const {
  if (a.rows() != fullDim() || a.cols() != fullDim())
    throw InvalidArgument("Craig-Bampton reduction: the operator is " + std::to_string(a.rows()) +
                          "x" + std::to_string(a.cols()) + ", expected " +
                          std::to_string(fullDim()) + "x" + std::to_string(fullDim()));
  return basis_.transpose() * (a * basis_);
}

template <typename Scalar>
typename CraigBamptonReductionTpl<Scalar>::VectorXs CraigBamptonReductionTpl<Scalar>::lift(
    const Eigen::Ref<const VectorXs>& reduced) const {
  requireSize("reduced coordinates", reduced, reducedDim());
  return basis_ * reduced;
}

template <typename Scalar>
typename CraigBamptonReductionTpl<Scalar>::VectorXs CraigBamptonReductionTpl<Scalar>::project(
    const Eigen::Ref<const VectorXs>& q) const {
  requireSize("full coordinates", q, fullDim());
  return projector_ * q;
}

template <typename Scalar>
typename CraigBamptonReductionTpl<Scalar>::VectorXs CraigBamptonReductionTpl<Scalar>::liftState(
    const Eigen::Ref<const VectorXs>& reduced) const {
  requireSize("reduced state", reduced, 2 * reducedDim());
  VectorXs x(2 * fullDim());
  x << basis_ * reduced.head(reducedDim()), basis_ * reduced.tail(reducedDim());
  return x;
}

template <typename Scalar>
typename CraigBamptonReductionTpl<Scalar>::VectorXs CraigBamptonReductionTpl<Scalar>::projectState(
    const Eigen::Ref<const VectorXs>& x) const {
  requireSize("full state", x, 2 * fullDim());
  VectorXs reduced(2 * reducedDim());
  reduced << projector_ * x.head(fullDim()), projector_ * x.tail(fullDim());
  return reduced;
}

template <typename Scalar>
int CraigBamptonReductionTpl<Scalar>::reducedInterfaceDof(int k) const {
  if (orthonormal_)
    throw InvalidArgument(
        "Craig-Bampton reduction: in orthonormalized coordinates no coordinate is an interface "
        "dof");
  if (k < 0 || k >= int(interface_.size()))
    internal::throwOutOfRange("interface dof index", k,
                              "[0, " + std::to_string(interface_.size()) + ")");
  return modes_ + k;
}

template <typename Scalar>
CraigBamptonReductionTpl<Scalar> CraigBamptonReductionTpl<Scalar>::orthonormalized() const {
  if (orthonormal_) return *this;
  // Interface columns first: Gram–Schmidt then keeps their directions (the rigid translations
  // for the GST model) and orthogonalises the modes against them.
  const Eigen::Index ni = Eigen::Index(interface_.size()), r = reducedDim();
  Eigen::VectorXi order(r);
  for (Eigen::Index c = 0; c < ni; ++c) order(c) = int(modes_ + c);
  for (Eigen::Index c = 0; c < modes_; ++c) order(ni + c) = int(c);
  const MatrixXs mr = reduced_mass_(order, order);
  const Eigen::LLT<MatrixXs> gram(mr);  // TᵀMT = L Lᵀ, U = Lᵀ
  if (gram.info() != Eigen::Success)
    throw NumericalError("Craig-Bampton reduction: Tᵀ M T is not positive definite");
  CraigBamptonReductionTpl out = *this;
  const MatrixXs l = gram.matrixL();
  out.basis_ = l.template triangularView<Eigen::Lower>()
                   .solve(basis_(Eigen::all, order).transpose())
                   .transpose();
  out.projector_ = l.transpose() * projector_(order, Eigen::all);
  out.reduced_mass_ = MatrixXs::Identity(r, r);
  out.orthonormal_ = true;
  return out;
}

template <typename Scalar>
Scalar CraigBamptonReductionTpl<Scalar>::neglectedEffectiveMass(int modes) const {
  if (modes < 0 || modes > effective_mass_.size())
    internal::throwOutOfRange(
        "reduction modes", modes,
        "an integer in [0, " + std::to_string(effective_mass_.size()) + "] (the internal dofs)");
  const Scalar total = effective_mass_.sum();
  return total > Scalar(0) ? effective_mass_.tail(effective_mass_.size() - modes).sum() / total
                           : Scalar(0);
}

template <typename Scalar>
int CraigBamptonReductionTpl<Scalar>::modesForNeglectedEffectiveMass(Scalar tolerance) const {
  internal::requireEffectiveMassTolerance(tolerance);
  int modes = 0;
  while (neglectedEffectiveMass(modes) > tolerance) ++modes;
  return modes;
}

template <typename Scalar>
Scalar CraigBamptonReductionTpl<Scalar>::firstNeglectedOmega() const {
  return modes_ < omega_.size() ? omega_(modes_) : std::numeric_limits<Scalar>::infinity();
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_CRAIG_BAMPTON_REDUCTION_HXX_
