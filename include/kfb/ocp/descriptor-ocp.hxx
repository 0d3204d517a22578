// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_DESCRIPTOR_OCP_HXX_
#define KFB_OCP_DESCRIPTOR_OCP_HXX_

#include <limits>
#include <string>
#include <utility>

#include <Eigen/Cholesky>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

template <typename Sparse>
void requireShape(const char* name, const Sparse& m, Eigen::Index rows, Eigen::Index cols) {
  if (m.rows() != rows || m.cols() != cols)
    throw InvalidArgument(std::string("descriptor OCP: ") + name + " is " +
                          std::to_string(m.rows()) + " × " + std::to_string(m.cols()) +
                          ", expected " + std::to_string(rows) + " × " + std::to_string(cols));
}

template <typename Scalar>
void requireFiniteEntries(const char* name,
                          const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& m) {
  const Eigen::Map<const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>> values(m.valuePtr(),
                                                                          m.nonZeros());
  requireAllFinite(std::string("descriptor OCP: ") + name, values);
}

// E after the checks that must come before its factorisation: sizes and finite entries.
template <typename Scalar>
const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& checkedE(
    Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& e,
    const Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>& d) {
  if (e.rows() < 1) throw InvalidArgument("descriptor OCP: E is empty; expected N × N with N >= 1");
  if (d.cols() < 1)
    throw InvalidArgument("descriptor OCP: D has no columns; expected N × m, m >= 1");
  requireShape("E", e, e.rows(), e.rows());
  e.makeCompressed();
  requireFiniteEntries("E", e);
  return e;
}

}  // namespace internal

template <typename Scalar>
DescriptorOcpTpl<Scalar>::DescriptorOcpTpl(SparseMatrixXs e,
                                           SparseMatrixXs a,
                                           SparseMatrixXs d,
                                           SparseMatrixXs q,
                                           MatrixXs r,
                                           Scalar horizon,
                                           std::optional<Penalty> penalty)
    : e_(std::move(e)),
      a_(std::move(a)),
      d_(std::move(d)),
      q_(std::move(q)),
      r_(std::move(r)),
      horizon_(horizon),
      penalty_(std::move(penalty)),
      e_lu_(internal::checkedE(e_, d_), "descriptor OCP") {
  const Eigen::Index n = e_.rows(), m = d_.cols();
  internal::requireShape("A", a_, n, n);
  internal::requireShape("D", d_, n, m);
  internal::requireShape("Q", q_, n, n);
  internal::requireShape("R", r_, m, m);
  for (auto* matrix : {&e_, &a_, &d_, &q_}) matrix->makeCompressed();
  internal::requireFiniteEntries("A", a_);
  internal::requireFiniteEntries("D", d_);
  internal::requireFiniteEntries("Q", q_);
  requireAllFinite("descriptor OCP: R", r_);
  internal::requireSymmetric("descriptor OCP: R", r_);
  if (r_.llt().info() != Eigen::Success)
    throw InvalidArgument("descriptor OCP: R must be symmetric positive definite");
  requirePositive("horizon", horizon_);
  if (penalty_ && penalty_->constraints().stateDim() != n)
    throw InvalidArgument("descriptor OCP: the constraints watch a state of size " +
                          std::to_string(penalty_->constraints().stateDim()) +
                          ", expected N = " + std::to_string(n));
}

template <typename Scalar>
const typename DescriptorOcpTpl<Scalar>::Penalty& DescriptorOcpTpl<Scalar>::penalty() const {
  if (!penalty_) throw InvalidArgument("descriptor OCP: the problem has no state constraints");
  return *penalty_;
}

template <typename Scalar>
Scalar DescriptorOcpTpl<Scalar>::maxConstraint(const Eigen::Ref<const VectorXs>& x) const {
  return penalty_ ? penalty_->constraints().maxConstraint(x)
                  : -std::numeric_limits<Scalar>::infinity();
}

template <typename Scalar>
void DescriptorOcpTpl<Scalar>::requireFeasible(const std::string& name,
                                               const Eigen::Ref<const VectorXs>& x) const {
  requireSize(name, x, stateDim());
  requireAllFinite(name, x);
  if (penalty_) penalty_->constraints().requireFeasible(name, x);
}

template <typename Scalar>
DescriptorOcpTpl<Scalar> DescriptorOcpTpl<Scalar>::withTerminalCost(MatrixXs s) const {
  const Eigen::Index n = stateDim();
  if (s.rows() != n || s.cols() != n)
    throw InvalidArgument("terminal cost S is " + std::to_string(s.rows()) + " x " +
                          std::to_string(s.cols()) +
                          ", expected N x N with N = " + std::to_string(n));
  requireAllFinite("terminal cost S", s);
  const Scalar scale = s.cwiseAbs().maxCoeff();
  if ((s - s.transpose()).cwiseAbs().maxCoeff() > Scalar(1e-12) * scale)
    throw InvalidArgument("terminal cost S must be symmetric");
  const Eigen::LDLT<MatrixXs> ldlt(s);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive())
    throw InvalidArgument("terminal cost S must be positive semidefinite");
  DescriptorOcpTpl out = *this;
  out.terminal_cost_ = std::move(s);
  return out;
}

template <typename Scalar>
DescriptorOcpTpl<Scalar> DescriptorOcpTpl<Scalar>::withHorizon(Scalar horizon) const {
  requirePositive("horizon", horizon);
  DescriptorOcpTpl out = *this;
  out.horizon_ = horizon;
  return out;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_DESCRIPTOR_OCP_HXX_
