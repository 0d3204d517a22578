// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_DESCRIPTOR_LU_HPP_
#define KFB_OCP_DESCRIPTOR_LU_HPP_

#include <memory>
#include <string>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "kfb/macros.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief The sparse LU of a descriptor system's E, factorised once and shared by copies: the
/// dense products E⁻¹B that the LQR (E⁻¹A, E⁻¹D) and the surrogate law (E⁻¹D) need. A
/// DescriptorOcpTpl holds one (its eLu()), so every solver built on the same problem reuses it.
/// (The closed loop factorises E once more, with KLU in the compiled library, for its per-step
/// solves E⁻¹(Ax + Du).)
template <typename Scalar_>
class DescriptorLuTpl {
 public:
  using Scalar = Scalar_;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  /// \param[in] e E (N × N, invertible) \param[in] owner who needs it, for messages
  /// \throws InvalidArgument naming `owner` if E is not square or is singular
  DescriptorLuTpl(const SparseMatrixXs& e, std::string owner);

  Eigen::Index size() const { return size_; }
  /// \brief E⁻¹B. \throws InvalidArgument if B has not N rows, or E⁻¹B is not finite (E
  /// numerically singular)
  MatrixXs solve(const MatrixXs& b) const;

 private:
  std::shared_ptr<const Eigen::SparseLU<SparseMatrixXs, Eigen::COLAMDOrdering<int>>> lu_;
  Eigen::Index size_;
  std::string owner_;
};

}  // namespace kfb

#include "kfb/ocp/descriptor-lu.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::DescriptorLuTpl)

#endif  // KFB_OCP_DESCRIPTOR_LU_HPP_
