// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/linalg/klu-solver.hpp"

#include <klu.h>

#include <string>
#include <vector>

#include "kfb/errors.hpp"

namespace kfb {

struct KluSolver::Impl {
  klu_common common;
  klu_symbolic* symbolic = nullptr;
  klu_numeric* numeric = nullptr;
  int n = 0;
  std::vector<int> outer, inner;  // pattern of the analysed matrix
  int reused = 0;

  Impl() { klu_defaults(&common); }
  ~Impl() { release(); }
  void releaseNumeric() {
    if (numeric) klu_free_numeric(&numeric, &common);
  }
  void release() {
    releaseNumeric();
    if (symbolic) klu_free_symbolic(&symbolic, &common);
  }
  bool samePattern(const SparseMatrix& a) const {
    return symbolic && a.rows() == n && std::equal(outer.begin(), outer.end(), a.outerIndexPtr()) &&
           static_cast<std::size_t>(a.nonZeros()) == inner.size() &&
           std::equal(inner.begin(), inner.end(), a.innerIndexPtr());
  }
};

namespace {

KluSolver::SparseMatrix compressed(const KluSolver::SparseMatrix& a) {
  if (a.rows() != a.cols() || a.rows() < 1)
    throw InvalidArgument("KluSolver: matrix must be square and non-empty, got " +
                          std::to_string(a.rows()) + " × " + std::to_string(a.cols()));
  KluSolver::SparseMatrix c = a;
  c.makeCompressed();
  for (Eigen::Index k = 0; k < c.nonZeros(); ++k)
    if (!std::isfinite(c.valuePtr()[k]))
      throw InvalidArgument("KluSolver: matrix contains NaN or Inf entries");
  return c;
}

}  // namespace

KluSolver::KluSolver() : impl_(std::make_unique<Impl>()) {}
KluSolver::~KluSolver() = default;
KluSolver::KluSolver(KluSolver&&) noexcept = default;
KluSolver& KluSolver::operator=(KluSolver&&) noexcept = default;

void KluSolver::analyzePattern(const SparseMatrix& a_in) {
  const SparseMatrix a = compressed(a_in);
  impl_->release();
  impl_->n = static_cast<int>(a.rows());
  impl_->outer.assign(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1);
  impl_->inner.assign(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros());
  impl_->symbolic = klu_analyze(impl_->n, impl_->outer.data(), impl_->inner.data(), &impl_->common);
  impl_->reused = 0;
  if (!impl_->symbolic)
    throw NumericalError("KluSolver: symbolic analysis failed (KLU status " +
                         std::to_string(impl_->common.status) + ")");
}

void KluSolver::factorize(const SparseMatrix& a_in) {
  const SparseMatrix a = compressed(a_in);
  if (!impl_->samePattern(a))
    analyzePattern(a);
  else
    ++impl_->reused;
  impl_->releaseNumeric();
  impl_->numeric =
      klu_factor(const_cast<int*>(a.outerIndexPtr()), const_cast<int*>(a.innerIndexPtr()),
                 const_cast<double*>(a.valuePtr()), impl_->symbolic, &impl_->common);
  if (!impl_->numeric || impl_->common.status == KLU_SINGULAR) {
    const long column = impl_->common.singular_col;
    impl_->releaseNumeric();
    throw NumericalError("KluSolver: matrix is singular (" + std::to_string(impl_->n) + " × " +
                         std::to_string(impl_->n) + ", zero pivot in column " +
                         std::to_string(column) + ")");
  }
}

void KluSolver::solveInPlace(Eigen::Ref<Eigen::MatrixXd> b) const {
  if (!impl_->numeric) throw NumericalError("KluSolver: solve called before a factorisation");
  if (b.rows() != impl_->n)
    throw InvalidArgument("KluSolver: right-hand side has " + std::to_string(b.rows()) +
                          " rows, expected " + std::to_string(impl_->n));
  // klu_solve wants a contiguous column-major block with leading dimension n.
  Eigen::MatrixXd work = b;
  if (!klu_solve(impl_->symbolic, impl_->numeric, impl_->n, static_cast<int>(work.cols()),
                 work.data(), &impl_->common))
    throw NumericalError("KluSolver: solve failed (KLU status " +
                         std::to_string(impl_->common.status) + ")");
  b = work;
}

Eigen::VectorXd KluSolver::solve(const Eigen::Ref<const Eigen::VectorXd>& b) const {
  Eigen::VectorXd x = b;
  solveInPlace(x);
  return x;
}

double KluSolver::reciprocalPivotRatio() const {
  if (!impl_->numeric) throw NumericalError("KluSolver: no factorisation");
  klu_rcond(impl_->symbolic, impl_->numeric, &impl_->common);
  return impl_->common.rcond;
}

int KluSolver::reusedAnalyses() const { return impl_->reused; }
int KluSolver::rows() const { return impl_->n; }

}  // namespace kfb
