// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_GST_MODEL_HPP_
#define KFB_FEM_GST_MODEL_HPP_

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/fem/fwd.hpp"
#include "kfb/fem/gripper-coupling.hpp"
#include "kfb/fem/gst-parameters.hpp"
#include "kfb/fem/q1-element.hpp"
#include "kfb/fem/structured-mesh.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Points of the body an obstacle watches: their reference positions X_i and the state
/// entry dof_i of their x displacement (the y displacement is entry dof_i + 1).
template <typename Scalar>
struct WatchedPointsTpl {
  Eigen::Matrix<Scalar, 2, Eigen::Dynamic> reference_positions;
  std::vector<int> dofs;
};

/// \brief The gripper–soft-tissue benchmark as a first-order linear descriptor system
/// \f[ E\dot x = A x + D u, \quad E = \mathrm{diag}(I, M_{GS}),\quad
///     A = \begin{bmatrix} 0 & I \\ -K_{GS} & -C_{GS} \end{bmatrix},\quad
///     D = \begin{bmatrix} 0 \\ B \end{bmatrix}, \f]
/// with x = [q; q̇] ∈ R^N, N = 2·n_q, and the ball obstacle on its nodes (docs/benchmark.md §1–4,
/// docs/math/gst-model.md): the mechanics. Its optimal control problem — the cost weights, the
/// horizon and the obstacle's penalty — is makeGstOcp() (kfb/ocp/gst-ocp.hpp). The model is
/// immutable after construction.
template <typename Scalar_>
class GstModelTpl {
 public:
  using Scalar = Scalar_;
  using Parameters = GstParametersTpl<Scalar>;
  using Mesh = StructuredMeshTpl<Scalar>;
  using Coupling = GripperCouplingTpl<Scalar>;
  using WatchedPoints = WatchedPointsTpl<Scalar>;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using Matrix2s = Eigen::Matrix<Scalar, 2, 2>;
  using Matrix2Xs = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;

  /// \brief Assembles the model. \throws InvalidArgument naming the config key out of range,
  /// MemoryLimitError if assemblyMemoryEstimate() exceeds the memory limit.
  explicit GstModelTpl(const Parameters& parameters = Parameters());

  /// \brief N of the model these parameters give, without assembling it (nodes off the top edge
  /// Γ_N are free: N = 2·(2·((nx+1)·ny) + 2)). Validates the mesh parameters.
  static long stateDim(const Parameters& parameters);
  /// \brief Peak memory of the constructor, in bytes: the element triplets and the sparse
  /// matrices built from them, 5 kB per element (measured peaks: 73 MB, 0.29 GB and 1.0 GB
  /// for 125², 250² and 500² elements).
  static double assemblyMemoryEstimate(const Parameters& parameters);

  const Parameters& parameters() const { return parameters_; }
  const Mesh& mesh() const { return mesh_; }
  const Coupling& coupling() const { return coupling_; }

  /// State dimension N = 2·n_q.
  int stateDim() const { return 2 * coupling_.numReducedDofs(); }
  /// Number of generalised coordinates n_q = 2·n_free + 2.
  int numReducedDofs() const { return coupling_.numReducedDofs(); }
  int numFreeNodes() const { return coupling_.numFreeNodes(); }
  static constexpr int controlDim() { return 2; }

  /// E (N × N), A (N × N), D (N × 2).
  const SparseMatrixXs& E() const { return e_; }
  const SparseMatrixXs& A() const { return a_; }
  const SparseMatrixXs& D() const { return d_; }

  /// Reduced mass M_GS = TᵀMT + m_s·I₂ (gripper block), stiffness K_GS = TᵀKT, damping
  /// C_GS = α_R M_GS + β_R K_GS (all n_q × n_q).
  const SparseMatrixXs& massGS() const { return m_gs_; }
  const SparseMatrixXs& stiffnessGS() const { return k_gs_; }
  const SparseMatrixXs& dampingGS() const { return c_gs_; }
  /// Uncoupled full-mesh stiffness and mass (2·numNodes square), before elimination.
  const SparseMatrixXs& stiffnessFull() const { return k_full_; }
  const SparseMatrixXs& massFull() const { return m_full_; }

  /// \brief Body plus gripper mass, measured as r_xᵀ M_GS r_x for the rigid x-translation r_x.
  Scalar totalMass() const;

  /// \brief Start state [dx dy vx vy] (docs/benchmark.md §5): every displacement entry of q equal
  /// to (dx, dy), every velocity entry (vx, vy) — a rigid translation. \return x0 (size N)
  VectorXs startState(Scalar dx, Scalar dy, Scalar vx, Scalar vy) const;

  /// \brief The nodes the OCP's obstacle watches: every node not on Γ_N (makeGstObstacle()).
  WatchedPoints obstacleNodes() const { return watchedNodes(false); }
  /// \brief Every node of the body, clamped ones included (they move with the gripper, so their
  /// dof is the gripper's): to reject start states that touch the ball (makeGstBodyObstacle()).
  WatchedPoints bodyNodes() const { return watchedNodes(true); }

 private:
  WatchedPoints watchedNodes(bool with_clamped) const;

  Parameters parameters_;
  Mesh mesh_;
  Coupling coupling_;
  SparseMatrixXs k_full_, m_full_, m_gs_, k_gs_, c_gs_;
  SparseMatrixXs e_, a_, d_;
};

}  // namespace kfb

#include "kfb/fem/gst-model.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::GstModelTpl)

#endif  // KFB_FEM_GST_MODEL_HPP_
