// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_CRAIG_BAMPTON_REDUCTION_HPP_
#define KFB_FEM_CRAIG_BAMPTON_REDUCTION_HPP_

#include <optional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/fem/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Craig–Bampton reduction of a second-order system M q̈ + C q̇ + K q = B u whose inputs
/// act on a few *interface* dofs (the GST model's gripper): the interface dofs are kept as they
/// are, the other (internal) dofs become r fixed-interface modes plus their static response to
/// the interface,
/// \f[ q \approx T q_r,\quad q_r = (\eta, q_i),\quad
///     q_b = \Phi_r \eta + \Psi q_i,\quad \Psi = -K_{bb}^{-1} K_{bi}, \f]
/// with Φ_r the r lowest eigenvectors of K_bb φ = ω² M_bb φ (M_bb-orthonormal). The reduced
/// operators Tᵀ M T, Tᵀ C T, Tᵀ K T are again symmetric, positive (semi)definite and of the same
/// structure, so the reduced system is a descriptor system of the same form; an input on the
/// interface stays an input on the interface (Tᵀ B = B restricted to it).
///
/// Why this method for the GST model: a rigid translation of the body with the gripper (every
/// training start at rest, and the LQR stage's superposition basis) lies in the range of Ψ, so
/// it is represented exactly for every r; only the body's elastic deformation is truncated, and
/// ω_{r+1} — the first fixed-interface frequency left out — says how fast the neglected dynamics
/// are (docs/math/model-reduction.md).
template <typename Scalar_>
class CraigBamptonReductionTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  /// Largest number of internal dofs the dense fixed-interface eigenproblem accepts.
  static constexpr int kMaxInternalDofs = 4000;

  /// \param[in] mass M (n × n, symmetric positive definite)
  /// \param[in] stiffness K (n × n, symmetric; K_bb positive definite: the interface holds the
  ///   body)
  /// \param[in] interface_dofs the kept dofs (distinct, in [0, n), at least one)
  /// \param[in] modes r, the fixed-interface modes kept (0 ≤ r ≤ n − interface dofs)
  /// \throws InvalidArgument for sizes, dofs or r out of range; MemoryLimitError if the dense
  ///   eigenproblem would not fit; NumericalError if M_bb or K_bb is not positive definite
  CraigBamptonReductionTpl(const SparseMatrixXs& mass,
                           const SparseMatrixXs& stiffness,
                           const std::vector<int>& interface_dofs,
                           int modes);

  /// \brief The same with r chosen from the spectrum: the fewest modes that leave at most
  /// `tolerance` of the effective mass out (modesForNeglectedEffectiveMass(), the config's
  /// `reduction.tol`) — one eigenproblem, where a reduction with no modes to read r off and a
  /// second one with r modes would solve two.
  /// \throws as the constructor; InvalidArgument unless 0 < tolerance < 1
  static CraigBamptonReductionTpl withNeglectedEffectiveMass(const SparseMatrixXs& mass,
                                                             const SparseMatrixXs& stiffness,
                                                             const std::vector<int>& interface_dofs,
                                                             Scalar tolerance);

  /// Peak memory of the constructor for n_b internal dofs, in bytes (dense K_bb, M_bb, the
  /// eigenvectors and the solver's work space: about 5 n_b²).
  static double memoryEstimate(Eigen::Index internal_dofs) {
    return 5.0 * double(sizeof(Scalar)) * double(internal_dofs) * double(internal_dofs);
  }

  Eigen::Index fullDim() const { return basis_.rows(); }
  /// r + the number of interface dofs.
  Eigen::Index reducedDim() const { return basis_.cols(); }
  int numModes() const { return modes_; }
  const std::vector<int>& interfaceDofs() const { return interface_; }
  /// Position of interface dof k in q_r: r + k. \throws InvalidArgument for the coordinates of
  /// orthonormalized(), where no coordinate is an interface dof
  int reducedInterfaceDof(int k) const;

  /// \brief The same subspace in coordinates orthonormal in the mass inner product:
  /// T' = T U⁻¹ with T'ᵀ M T' = I (TᵀMT = UᵀU, U upper triangular, the interface columns
  /// first). Then ‖z‖² = qᵀ M q for q = T' z, and for velocities twice the kinetic energy: reduced
  /// states lie as far apart as the motions they lift to, in a metric that does not depend on the
  /// mesh (a rigid translation by d has ‖z‖ = √(total mass)·d on every mesh). This is what a
  /// kernel surrogate trained on reduced states needs: the Gaussian widths γ tuned on one mesh
  /// carry over to the others. The first coordinates are the interface dofs' static modes
  /// normalised (for the GST model the rigid translations times √(total mass)), then the
  /// fixed-interface modes M-orthogonalised against them. Same subspace, projection and
  /// frequencies.
  CraigBamptonReductionTpl orthonormalized() const;
  /// Whether these are the coordinates of orthonormalized().
  bool orthonormal() const { return orthonormal_; }

  /// T (n × (r + n_i)): the r modes' columns, then one static constraint mode per interface dof
  /// (in the coordinates of orthonormalized(): T').
  const MatrixXs& basis() const { return basis_; }
  /// Tᵀ A T for an operator A of the full system (M, C, K).
  MatrixXs reduce(const SparseMatrixXs& a) const;
  /// q = T q_r.
  VectorXs lift(const Eigen::Ref<const VectorXs>& reduced) const;
  /// The M-orthogonal projection q_r = (Tᵀ M T)⁻¹ Tᵀ M q: exact for q in the range of T.
  VectorXs project(const Eigen::Ref<const VectorXs>& q) const;
  /// The same on first-order states x = [q; q̇] (size 2n ↔ 2(r + n_i)), half by half.
  VectorXs liftState(const Eigen::Ref<const VectorXs>& reduced) const;
  VectorXs projectState(const Eigen::Ref<const VectorXs>& x) const;
  /// P = (Tᵀ M T)⁻¹ Tᵀ M ((r + n_i) × n), the matrix of project(); projectState() applies it to
  /// both halves — as ProjectedFeedbackLawTpl(law, projector(), 2) does on the full plant.
  const MatrixXs& projector() const { return projector_; }

  /// Every fixed-interface frequency ω (ascending, size n − n_i): the first r are kept.
  const VectorXs& fixedInterfaceOmega() const { return omega_; }
  /// ω_{r+1}, the lowest frequency left out (+∞ if every mode is kept): the error indicator.
  Scalar firstNeglectedOmega() const;
  /// \brief Each fixed-interface mode's effective mass (ascending ω, size n − n_i): m_j = ‖L_j‖²
  /// with the participation L_j = φ_jᵀ(M_bb Ψ + M_bi) of mode j in the inertial load that an
  /// acceleration of the interface puts on the body.
  const VectorXs& effectiveMasses() const { return effective_mass_; }
  /// \brief ε(r) = Σ_{j>r} m_j / Σ_j m_j, the fraction of the effective mass that `modes` = r
  /// modes leave out (0 with every mode). Together with ω_{r+1} it bounds the error of the
  /// reduced body's response to an interface motion of frequency ω < ω_{r+1} (summed over the
  /// interface directions, each of unit amplitude):
  /// ‖q_b − q_b,r‖²_{M_bb} ≤ (ω² / (ω_{r+1}² − ω²))² · ε(r) · Σ_j m_j.
  /// \throws InvalidArgument unless 0 ≤ modes ≤ n − n_i
  Scalar neglectedEffectiveMass(int modes) const;
  /// \brief The smallest r with ε(r) ≤ tolerance (the config's `reduction.tol`).
  /// \throws InvalidArgument unless 0 < tolerance < 1
  int modesForNeglectedEffectiveMass(Scalar tolerance) const;

 private:
  // modes fixed, or (with a tolerance) chosen once the spectrum is known.
  CraigBamptonReductionTpl(const SparseMatrixXs& mass,
                           const SparseMatrixXs& stiffness,
                           const std::vector<int>& interface_dofs,
                           int modes,
                           std::optional<Scalar> tolerance);

  MatrixXs basis_, projector_, reduced_mass_;  // T, (TᵀMT)⁻¹TᵀM and TᵀMT
  VectorXs omega_, effective_mass_;            // of every fixed-interface mode
  std::vector<int> interface_;
  int modes_;
  bool orthonormal_ = false;
};

}  // namespace kfb

#include "kfb/fem/craig-bampton-reduction.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::CraigBamptonReductionTpl)

#endif  // KFB_FEM_CRAIG_BAMPTON_REDUCTION_HPP_
