// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_COLLOCATION_JACOBIANS_HXX_
#define KFB_BVP_COLLOCATION_JACOBIANS_HXX_

#include <algorithm>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>
#include <Eigen/SparseLU>

#include "kfb/errors.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

/// f = 𝓜⁻¹G and its Jacobian J = 𝓜⁻¹∂G/∂z at points, through one sparse LU of the mass matrix
/// 𝓜 per solve. For a problem with the split Jacobian ∂G/∂z = G₀ + varying block it also holds
/// the constant parts (docs/math/bvp-collocation.md §2):
///     J(z) = J₀ + W H(z) Cᵀ,  J₀ = 𝓜⁻¹G₀,  W = 𝓜⁻¹[e_rows],  C = [e_cols],
/// with J₀², L = CᵀJ₀, P = J₀W and CᵀW, which the 3-stage formula's Newton blocks need.
template <typename Problem>
class CollocationJacobians {
 public:
  using Scalar = typename Problem::Scalar;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  /// \throws NumericalError for a singular mass matrix, InvalidArgument for a split Jacobian of
  /// the wrong shape
  explicit CollocationJacobians(const Problem& problem) : problem_(problem) {
    mass_lu_.compute(problem_.massMatrix());
    if (mass_lu_.info() != Eigen::Success)
      throw NumericalError("collocation: the mass matrix is singular");
    if constexpr (HasSplitJacobian<Problem>::value) prepareSplit();
  }

  /// 𝓜⁻¹g for the columns of g.
  MatrixXs solveMass(const MatrixXs& g) const { return mass_lu_.solve(g); }
  /// J = 𝓜⁻¹∂G/∂z at (t, y) from the problem's full Jacobian. Like at() and varying(), safe to
  /// call from several threads at once if the problem's methods are.
  MatrixXs dense(Scalar t, const Eigen::Ref<const VectorXs>& y) const {
    SparseMatrixXs jac;
    problem_.jacobian(t, y, jac);
    return mass_lu_.solve(MatrixXs(jac));
  }
  /// J at (t, y): J₀ + W H Cᵀ with the split Jacobian, else dense().
  MatrixXs at(Scalar t, const Eigen::Ref<const VectorXs>& y) const {
    if constexpr (HasSplitJacobian<Problem>::value) {
      if (split_) {
        MatrixXs j = j0;
        if (!rows.empty() && !cols.empty()) {
          MatrixXs h(varyingRows(), varyingCols());
          problem_.varyingJacobian(t, y, h);
          const MatrixXs wh = w_rows * h;
          for (std::size_t b = 0; b < cols.size(); ++b)
            j.col(cols[b]) += wh.col(static_cast<Eigen::Index>(b));
        }
        return j;
      }
    }
    return dense(t, y);
  }
  /// H(t, y), the varying block (|rows| × |cols|), into h.
  void varying(Scalar t, const Eigen::Ref<const VectorXs>& y, MatrixXs& h) const {
    h.resize(varyingRows(), varyingCols());
    if constexpr (HasSplitJacobian<Problem>::value) problem_.varyingJacobian(t, y, h);
  }
  bool split() const { return split_; }
  Eigen::Index varyingRows() const { return static_cast<Eigen::Index>(rows.size()); }
  Eigen::Index varyingCols() const { return static_cast<Eigen::Index>(cols.size()); }

  // The split Jacobian's constant parts (empty without it).
  std::vector<int> rows, cols;  // the varying block's rows and columns
  MatrixXs j0, j0_sq;           // J₀ and J₀²
  MatrixXs w_rows;              // W        (n × r)
  MatrixXs j0_cols;             // L = CᵀJ₀ (c × n)
  MatrixXs j0_w;                // P = J₀W  (n × r)
  MatrixXs w_cols;              // CᵀW      (c × r)

 private:
  void prepareSplit() {
    const int n = problem_.dim();
    const SparseMatrixXs& g0 = problem_.constantJacobian();
    if (g0.rows() != n || g0.cols() != n)
      throw InvalidArgument("collocation: constantJacobian() must be n × n with n = " +
                            std::to_string(n));
    rows = problem_.varyingJacobianRows();
    cols = problem_.varyingJacobianCols();
    for (const auto* indices : {&rows, &cols}) {
      std::vector<int> sorted = *indices;
      std::sort(sorted.begin(), sorted.end());
      if (!sorted.empty() && (sorted.front() < 0 || sorted.back() >= n ||
                              std::adjacent_find(sorted.begin(), sorted.end()) != sorted.end()))
        throw InvalidArgument(
            "collocation: the varying Jacobian rows and columns must be distinct "
            "indices in [0, " +
            std::to_string(n) + ")");
    }
    const Eigen::Index r = varyingRows(), c = varyingCols();
    j0 = mass_lu_.solve(MatrixXs(g0));
    j0_sq.noalias() = j0 * j0;
    MatrixXs unit = MatrixXs::Zero(n, r);
    for (Eigen::Index a = 0; a < r; ++a) unit(rows[static_cast<std::size_t>(a)], a) = Scalar(1);
    // SparseLU cannot take a right-hand side without columns (it indexes column 0).
    w_rows = r > 0 ? MatrixXs(mass_lu_.solve(unit)) : MatrixXs(n, 0);
    j0_cols.resize(c, n);
    w_cols.resize(c, r);
    for (Eigen::Index b = 0; b < c; ++b) {
      j0_cols.row(b) = j0.row(cols[static_cast<std::size_t>(b)]);
      w_cols.row(b) = w_rows.row(cols[static_cast<std::size_t>(b)]);
    }
    j0_w.noalias() = j0 * w_rows;
    split_ = true;
  }

  const Problem& problem_;
  Eigen::SparseLU<SparseMatrixXs, Eigen::COLAMDOrdering<int>> mass_lu_;
  bool split_ = false;
};

}  // namespace internal
}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_COLLOCATION_JACOBIANS_HXX_
