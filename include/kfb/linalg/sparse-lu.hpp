// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_LINALG_SPARSE_LU_HPP_
#define KFB_LINALG_SPARSE_LU_HPP_

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "kfb/errors.hpp"

namespace kfb {

/// \brief Interface of a sparse LU backend: the BVP solver factorises its Newton matrix through
/// it, so the backend is a runtime choice (Eigen's SparseLU header-only, SuiteSparse KLU compiled).
///
/// Contract: factorize() reuses the previous symbolic analysis when the sparsity pattern is the
/// same; a singular matrix raises NumericalError; solveInPlace() needs a successful factorize().
template <typename Scalar_>
class SparseLuAbstractTpl {
 public:
  using Scalar = Scalar_;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  virtual ~SparseLuAbstractTpl() = default;
  /// \brief Numeric factorisation (analysing the pattern first if it changed).
  virtual void factorize(const SparseMatrixXs& a) = 0;
  /// \brief Solves A X = B in place. \param[in,out] b right-hand sides (n × k)
  virtual void solveInPlace(Eigen::Ref<MatrixXs> b) const = 0;
  /// \brief Backend name for diagnostics ("klu", "eigen-sparselu").
  virtual std::string name() const = 0;
};

/// \brief Eigen's supernodal SparseLU (COLAMD ordering) behind SparseLuAbstractTpl; header-only,
/// any scalar type.
template <typename Scalar_>
class EigenSparseLuTpl final : public SparseLuAbstractTpl<Scalar_> {
 public:
  using Base = SparseLuAbstractTpl<Scalar_>;
  using typename Base::MatrixXs;
  using typename Base::SparseMatrixXs;

  void factorize(const SparseMatrixXs& a) override {
    if (!samePattern(a)) {
      lu_.analyzePattern(a);
      pattern_ = a;
    }
    lu_.factorize(a);
    if (lu_.info() != Eigen::Success)
      throw NumericalError("EigenSparseLU: matrix is singular (" + lu_.lastErrorMessage() + ")");
  }
  void solveInPlace(Eigen::Ref<MatrixXs> b) const override {
    MatrixXs x = lu_.solve(b);
    b = x;
  }
  std::string name() const override { return "eigen-sparselu"; }

 private:
  bool samePattern(const SparseMatrixXs& a) const {
    if (a.rows() != pattern_.rows() || a.cols() != pattern_.cols() ||
        a.nonZeros() != pattern_.nonZeros() || !a.isCompressed())
      return false;
    return std::equal(a.outerIndexPtr(), a.outerIndexPtr() + a.cols() + 1,
                      pattern_.outerIndexPtr()) &&
           std::equal(a.innerIndexPtr(), a.innerIndexPtr() + a.nonZeros(),
                      pattern_.innerIndexPtr());
  }
  mutable Eigen::SparseLU<SparseMatrixXs, Eigen::COLAMDOrdering<int>> lu_;
  SparseMatrixXs pattern_;
};

}  // namespace kfb

#endif  // KFB_LINALG_SPARSE_LU_HPP_
