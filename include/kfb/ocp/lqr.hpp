// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_LQR_HPP_
#define KFB_OCP_LQR_HPP_

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/fem/gst-model.hpp"
#include "kfb/macros.hpp"
#include "kfb/ocp/descriptor-lu.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/ocp/riccati.hpp"

namespace kfb {

/// \brief Infinite-horizon LQR of the descriptor system E ẋ = A x + D u with cost
/// ∫₀^∞ xᵀQx + uᵀRu dt.
///
/// With Ã = E⁻¹A and B̃ = E⁻¹D (E factorised sparse, never inverted), P solves the CARE
/// ÃᵀP + PÃ − P B̃R⁻¹B̃ᵀ P + Q = 0. Then v(x) = xᵀPx, ∇v(x) = 2Px, and the optimal feedback
/// u = −R⁻¹B̃ᵀP x = −½ R⁻¹ Dᵀ E⁻ᵀ ∇v(x) — the paper's feedback law for the exact ∇v.
template <typename Scalar_>
class LqrTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Solution = CareSolutionTpl<Scalar>;
  using CareOptions = typename CareSolverTpl<Scalar>::Options;

  /// \brief Peak memory of the constructor for N states, in bytes: the CARE's (see
  /// CareSolverTpl::memoryEstimate) and the dense Ã, A, Q and P beside it (measured peaks of the
  /// whole constructor: 37 n² at N = 420, 33 n² at N = 1264).
  static double memoryEstimate(Eigen::Index n) {
    return CareSolverTpl<Scalar>::memoryEstimate(n) +
           6.0 * double(sizeof(Scalar)) * double(n) * double(n);
  }

  /// \param[in] e E (N × N, nonsingular)  \param[in] a A (N × N)  \param[in] d D (N × m)
  /// \param[in] q Q (N × N, symmetric PSD)  \param[in] r R (m × m, SPD)
  /// \param[in] options of the CARE solve (iteration limits, a progress callback)
  /// \throws InvalidArgument for bad input (including a singular E), MemoryLimitError if
  /// memoryEstimate(N) exceeds the memory limit, NumericalError for a failed CARE.
  LqrTpl(const SparseMatrixXs& e,
         const SparseMatrixXs& a,
         const SparseMatrixXs& d,
         const SparseMatrixXs& q,
         const MatrixXs& r,
         const CareOptions& options = CareOptions());
  /// \brief The LQR of an OCP: its E (through its eLu()), A, D, Q, R (the constraints and the
  /// horizon play no part).
  explicit LqrTpl(const DescriptorOcpTpl<Scalar>& ocp, const CareOptions& options = CareOptions());
  /// \brief The LQR of the GST model's OCP (makeGstOcp()).
  explicit LqrTpl(const GstModelTpl<Scalar>& model, const CareOptions& options = CareOptions());

  int stateDim() const { return static_cast<int>(p().rows()); }
  /// Riccati solution P (N × N) with its diagnostics.
  const MatrixXs& p() const { return solution_.P; }
  const Solution& solution() const { return solution_; }
  /// Ã = E⁻¹A (N × N) and B̃ = E⁻¹D (N × m).
  const MatrixXs& aTilde() const { return a_tilde_; }
  const MatrixXs& bTilde() const { return b_tilde_; }
  /// Optimal gain K = R⁻¹B̃ᵀP (m × N); u = −K x.
  const MatrixXs& gain() const { return gain_; }

  /// \brief v(x) = xᵀPx. \param[in] x state (size N)
  Scalar value(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief ∇v(x) = 2Px (size N).
  VectorXs valueGradient(const Eigen::Ref<const VectorXs>& x) const;
  /// \brief u = −K x (size m).
  VectorXs control(const Eigen::Ref<const VectorXs>& x) const;

 private:
  LqrTpl(const DescriptorLuTpl<Scalar>& e_lu,
         const SparseMatrixXs& a,
         const SparseMatrixXs& d,
         const SparseMatrixXs& q,
         const MatrixXs& r,
         const CareOptions& options);

  MatrixXs a_tilde_, b_tilde_, gain_;
  Solution solution_;
};

}  // namespace kfb

#include "kfb/ocp/lqr.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::LqrTpl)

#endif  // KFB_OCP_LQR_HPP_
