// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_
#define KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_

#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>
#include <Eigen/QR>

#include "kfb/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Structured solver of the almost-block-diagonal (ABD) Newton system of a collocation
/// method with separated boundary conditions,
///
///     [ B_a                    ] [y_0]   [r_a]
///     [ S_0  R_0               ] [y_1]   [r_0]
///     [      S_1  R_1          ] [ ⋮ ] = [ ⋮ ]
///     [           ⋱    ⋱       ] [   ]   [   ]
///     [          S_{M−1} R_{M−1}] [   ]   [r_{M−1}]
///     [                   B_b  ] [y_M]   [r_b]
///
/// with B_a n_a × n, S_i, R_i n × n, B_b n_b × n, n_a + n_b = n. Block elimination with
/// orthogonal transformations confined to a sliding window: at step i the n_a rows carried over
/// from step i−1 and the n rows of block row i are reduced by a Householder QR on the y_i columns;
/// n rows become final, n_a rows (now only in the y_{i+1} columns) move on. No fill outside the
/// blocks, backward stable, O(M n³) flops and O(M n²) memory (docs/math/bvp-collocation.md).
template <typename Scalar_>
class AlmostBlockDiagonalSolverTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  /// \brief Factorises. \param[in] s S_i and \param[in] r R_i (M each, n × n)
  /// \throws InvalidArgument for inconsistent sizes; NumericalError if the system is singular
  /// (with the block and the ratio of pivots that revealed it).
  void factorize(const MatrixXs& left,
                 const std::vector<MatrixXs>& s,
                 const std::vector<MatrixXs>& r,
                 const MatrixXs& right);
  /// \brief Solves in place; rows ordered [r_a; r_0; …; r_{M−1}; r_b], unknowns [y_0; …; y_M].
  void solveInPlace(Eigen::Ref<VectorXs> b) const;

 private:
  int n_ = 0, na_ = 0, m_ = 0;
  std::vector<Eigen::HouseholderQR<MatrixXs>> qr_;
  std::vector<MatrixXs> coupling_;  // top n rows of Qᵀ[0; R_i]
  Eigen::PartialPivLU<MatrixXs> last_;
};

}  // namespace kfb

#include "kfb/bvp/almost-block-diagonal.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::AlmostBlockDiagonalSolverTpl)

#endif  // KFB_BVP_ALMOST_BLOCK_DIAGONAL_HPP_
