// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_DESCRIPTOR_LU_HXX_
#define KFB_OCP_DESCRIPTOR_LU_HXX_

#include <utility>

#include "kfb/errors.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
DescriptorLuTpl<Scalar>::DescriptorLuTpl(const SparseMatrixXs& e, std::string owner)
    : size_(e.rows()), owner_(std::move(owner)) {
  if (e.rows() != e.cols() || e.rows() < 1)
    throw InvalidArgument(owner_ + ": E is " + std::to_string(e.rows()) + " x " +
                          std::to_string(e.cols()) + ", expected N x N");
  auto lu = std::make_shared<Eigen::SparseLU<SparseMatrixXs, Eigen::COLAMDOrdering<int>>>();
  lu->compute(e);
  if (lu->info() != Eigen::Success)
    throw InvalidArgument(owner_ +
                          ": E is singular: expected an invertible N x N matrix (sparse LU: " +
                          lu->lastErrorMessage() + ")");
  lu_ = std::move(lu);
}

template <typename Scalar>
typename DescriptorLuTpl<Scalar>::MatrixXs DescriptorLuTpl<Scalar>::solve(const MatrixXs& b) const {
  if (b.rows() != size_)
    throw InvalidArgument(owner_ + ": E^-1 B needs B with N = " + std::to_string(size_) +
                          " rows, got " + std::to_string(b.rows()));
  MatrixXs x = lu_->solve(b);
  if (!x.allFinite())
    throw InvalidArgument(owner_ +
                          ": E is numerically singular: E^-1 B has non-finite entries; expected "
                          "an invertible E");
  return x;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_DESCRIPTOR_LU_HXX_
