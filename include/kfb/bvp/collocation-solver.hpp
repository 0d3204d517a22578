// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_COLLOCATION_SOLVER_HPP_
#define KFB_BVP_COLLOCATION_SOLVER_HPP_

#include <cstddef>
#include <functional>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "kfb/bvp/almost-block-diagonal.hpp"
#include "kfb/bvp/boundary-conditions.hpp"
#include "kfb/bvp/bvp-solution.hpp"
#include "kfb/bvp/fwd.hpp"

namespace kfb {

namespace internal {
template <typename Scalar>
struct CollocationState;
template <typename Scalar>
struct NewtonIterate;
template <typename Problem>
class CollocationJacobians;

/// Whether a BVP problem offers the split Jacobian ∂G/∂z = G₀ + varying block (see
/// CollocationSolver).
template <typename Problem, typename = void>
struct HasSplitJacobian : std::false_type {};
template <typename Problem>
struct HasSplitJacobian<Problem,
                        std::void_t<decltype(std::declval<const Problem&>().constantJacobian()),
                                    decltype(std::declval<const Problem&>().varyingJacobianRows()),
                                    decltype(std::declval<const Problem&>().varyingJacobianCols())>>
    : std::true_type {};
}  // namespace internal

/// \brief The Lobatto IIIA collocation formula of CollocationSolver, named by its order (as the
/// CLI's `--order 4|6`).
enum class CollocationFormula {
  kOrder4,  ///< 3 stages (Hermite–Simpson), the midpoint condensed explicitly (as bvp4c)
  kOrder6   ///< 4 stages, the two interior stages condensed per interval (as bvp5c)
};

/// \brief Options of the collocation BVP solver (docs/math/bvp-collocation.md).
template <typename Scalar_>
struct CollocationOptionsTpl {
  using Scalar = Scalar_;
  /// Relative tolerance: the solve is accepted when on every interval the estimated error
  /// h_i·max_τ |r_k(τ)| / w_k ≤ rel_tol for every component k, r = S' − 𝓜⁻¹G(S) the residual of
  /// the collocation polynomial between its collocation points (3-stage: the two interior 5-point
  /// Lobatto points; 4-stage: ½ and ½ ± √15/10) and w_k = max_i |z_k(t_i)| + abs_floor the
  /// component's magnitude over the trajectory.
  Scalar rel_tol = Scalar(1e-6);
  Scalar abs_floor = Scalar(1e-6);  ///< floor of the component scale w_k (> 0)
  int max_nodes = 5000;             ///< mesh node cap; exceeding it returns kMaxNodes
  int max_mesh_iterations = 40;
  int max_newton_iterations = 25;  ///< per mesh
  bool adapt_mesh = true;          ///< false: solve on the given mesh only (order studies)
  bool remove_nodes = true;        ///< merge over-resolved interval pairs
  /// Newton stops when the scaled correction max_k |Δ_k| / w_k ≤ newton_tol_factor·rel_tol.
  Scalar newton_tol_factor = Scalar(1e-2);
  Scalar min_damping = Scalar(1e-4);  ///< smallest Newton damping factor λ before giving up
  /// The collocation formula: 3-stage order 4 (default) or 4-stage order 6.
  CollocationFormula formula = CollocationFormula::kOrder4;
  /// How the almost-block-diagonal Newton matrix is eliminated (row-pivoted block LU or block QR).
  AbdElimination elimination = AbdElimination::kPivotedLu;
  /// Threads for assembling and eliminating the Newton matrix: its two sweeps (from the left and
  /// from the right) run at once with any value but 1 (0: as many as the hardware has, of which
  /// two are used). The result is the same bit for bit for any value. With threads ≠ 1 the
  /// problem's Jacobian methods (jacobian, varyingJacobian) are called from two threads at once
  /// and must be safe to (const and without shared scratch, as those of PenalizedPmpProblemTpl).
  int threads = 1;
  /// Called after each mesh iteration with (nodes, max error estimate); for progress lines.
  std::function<void(int, Scalar)> progress;

  /// \throws InvalidArgument naming the option.
  void validate() const;

  /// \brief Peak memory of a Newton iteration on a mesh of `nodes` nodes for an ODE of dimension
  /// n, in bytes: the factorised block rows (2.5 n² per interval, with 0.5 n² for what lives
  /// beside them: 3 n²; the 4-stage formula adds its condensed stage blocks, 10 n²), the
  /// elimination window and the split Jacobian's dense blocks (about 7 n²), and the node
  /// vectors. The solver checks it against the memory limit
  /// (kfb/memory-limit.hpp) for every mesh: the initial mesh must fit (else MemoryLimitError), a
  /// refinement that would not fit ends the solve like max_nodes (status kMaxNodes).
  double memoryEstimate(Eigen::Index n, Eigen::Index nodes) const {
    const double nn = double(n) * double(n);
    const double per_interval =
        3.0 * nn + 10.0 * double(n) + (formula == CollocationFormula::kOrder6 ? 10.0 * nn : 0.0);
    return double(sizeof(Scalar)) * (double(nodes - 1) * per_interval + 7.0 * nn);
  }
};

/// \brief Storage that consecutive collocation solves reuse: the factors of the Newton matrix's
/// elimination, the largest buffers of a solve (about 3 n² numbers per interval). A sequence of
/// neighbouring solves — a continuation's steps — that passes one workspace to every solve
/// allocates that storage, and faults its pages in, once instead of once per solve (the storage
/// only grows; a solve on a smaller mesh uses part of it). Holds no results: any solve may use
/// any workspace, but one at a time (one workspace per thread).
template <typename Scalar>
class CollocationWorkspaceTpl {
 public:
  CollocationWorkspaceTpl() = default;
  /// \brief The bytes of factor storage held: the largest a solve with it has needed.
  std::size_t bytes() const { return elimination_.storageBytes(); }

 private:
  template <typename Problem>
  friend class CollocationSolver;
  AlmostBlockDiagonalSolverTpl<Scalar> elimination_;
};

/// \brief Global collocation solver for two-point BVPs with a constant mass matrix,
/// \f[ \mathcal M z'(t) = G(t, z), \quad t \in [0, T], \qquad B_a z(0) = g_a,\; B_b z(T) = g_b, \f]
/// by Lobatto IIIA collocation: the 3-stage formula (Hermite–Simpson, order 4 at the mesh points,
/// default) or the 4-stage formula (order 6, CollocationFormula::kOrder6).
///
/// f = 𝓜⁻¹G and its Jacobian 𝓜⁻¹∂G/∂z are applied through a sparse LU of 𝓜 (never an inverse).
/// The midpoint stage is condensed as in bvp4c: per interval [t_i, t_{i+1}], h = t_{i+1} − t_i,
///
///     y_{i+½} = (y_i + y_{i+1})/2 − (h/8)(f_{i+1} − f_i)
///     Φ_i = y_{i+1} − y_i − (h/6)(f_i + 4 f_{i+½} + f_{i+1}) = 0,
///
/// The 4-stage formula keeps its interior stages Y_{i,2}, Y_{i,3} as Newton unknowns and eliminates
/// them per interval (a local 2n × 2n LU), which leaves the same structure on the mesh values.
/// So the Newton matrix is almost block diagonal with dense n × n blocks, solved by the
/// structured elimination of AlmostBlockDiagonalSolverTpl (row-pivoted block LU by default, block
/// QR as an option), each block row streamed into it as it is assembled. Newton with an
/// affine-invariant damped step (natural monotonicity test on the simplified correction) and
/// Jacobian reuse while it contracts fast. Mesh control: error estimate per interval, 1–3 nodes
/// inserted where it is too large, over-resolved pairs merged, a node cap. A Newton failure is
/// returned as kNotConverged — it is the caller's continuation that must take a smaller step,
/// never blind refinement.
///
/// \tparam Problem provides `Scalar`, `int dim() const`, `const SparseMatrix& massMatrix() const`
/// (constant, nonsingular, n × n), `void rhs(Scalar t, const Eigen::Ref<const VectorXs>& z,
/// Eigen::Ref<VectorXs> g) const` and `void jacobian(Scalar t, const Eigen::Ref<const VectorXs>& z,
/// SparseMatrix& j) const` (∂G/∂z; its sparsity pattern must not depend on t or z), with
/// `SparseMatrix = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>`.
///
/// **Split Jacobian (optional).** A problem whose Jacobian is a constant matrix plus a small
/// varying block, ∂G/∂z = G₀ + Σ_{a,b} H_ab(t, z) e_{rows[a]} e_{cols[b]}ᵀ, may say so with
/// `const SparseMatrix& constantJacobian() const` (G₀), `const std::vector<int>&
/// varyingJacobianRows() const`, `const std::vector<int>& varyingJacobianCols() const` (distinct
/// indices each) and `void varyingJacobian(Scalar t, const Eigen::Ref<const VectorXs>& z,
/// Eigen::Ref<MatrixXs> h) const` (the |rows| × |cols| block H). The solver then forms
/// J₀ = 𝓜⁻¹G₀, J₀² and W = 𝓜⁻¹[e_rows] once per solve, and the Newton blocks with rank-|rows|
/// updates: O(n²·|rows|) per interval instead of O(n³) and no mass-matrix solve per point
/// (docs/math/bvp-collocation.md §2). `jacobian()` must still be the full ∂G/∂z (it is the
/// fallback and the tests compare the two).
template <typename Problem>
class CollocationSolver {
 public:
  using Scalar = typename Problem::Scalar;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using SparseMatrixXs = Eigen::SparseMatrix<Scalar, Eigen::ColMajor, int>;
  using Options = CollocationOptionsTpl<Scalar>;
  using Solution = BvpSolutionTpl<Scalar>;
  using Conditions = SeparatedBoundaryConditionsTpl<Scalar>;
  using Workspace = CollocationWorkspaceTpl<Scalar>;

  /// \param[in] problem the ODE (kept by reference: it must outlive the solver)
  /// \param[in] conditions separated boundary conditions
  /// \param[in] options tolerances and limits
  CollocationSolver(const Problem& problem, Conditions conditions, Options options = Options());

  /// \brief Solves from an initial mesh and guess.
  /// \param[in] mesh t_0 = 0 < … < t_M = T (size M+1 ≥ 2), strictly increasing
  /// \param[in] guess z at the mesh nodes (n × (M+1))
  Solution solve(const VectorXs& mesh, const MatrixXs& guess) const;
  /// \brief Warm start from a previous solution (its mesh, values and interpolant, which also
  /// gives the 4-stage formula's interior stages), e.g. of a neighbouring problem in a
  /// continuation.
  Solution solve(const Solution& previous) const;
  /// \brief solve(mesh, guess) with the factor storage of `workspace` (see
  /// CollocationWorkspaceTpl), which it leaves large enough for this mesh's solve.
  Solution solve(const VectorXs& mesh, const MatrixXs& guess, Workspace& workspace) const;
  /// \brief solve(previous) with the factor storage of `workspace`.
  Solution solve(const Solution& previous, Workspace& workspace) const;

  const Options& options() const { return options_; }

 private:
  using State = internal::CollocationState<Scalar>;
  using Iterate = internal::NewtonIterate<Scalar>;
  enum class DampedStep { kAccepted, kFullStepAtFloor, kFailed };

  bool fourStage() const { return options_.formula == CollocationFormula::kOrder6; }
  Scalar newtonTolerance() const { return options_.newton_tol_factor * options_.rel_tol; }
  void requireValidStart(const VectorXs& mesh, const MatrixXs& guess) const;
  Solution solveFrom(const VectorXs& mesh,
                     const MatrixXs& guess,
                     const Solution* shape,
                     Workspace& workspace) const;
  // The driver, for one formula (internal::LobattoThreeStage or internal::LobattoFourStage):
  // Newton on each mesh, the error estimate, the next mesh.
  template <typename Formula>
  Solution solveWith(const VectorXs& mesh,
                     const MatrixXs& guess,
                     const Solution* shape,
                     Workspace& workspace) const;
  template <typename Formula>
  Solution adaptMeshAndSolve(Formula& formula,
                             State& w,
                             internal::CollocationJacobians<Problem>& jacobians,
                             const VectorXs& mesh,
                             VectorXs z) const;
  template <typename Formula>
  bool newton(Formula& formula, State& w, VectorXs& z, Solution& out) const;
  /// Factorises the Newton matrix at z; false (with the status) if it is singular.
  template <typename Formula>
  bool factorizeNewtonMatrix(Formula& formula, State& w, const VectorXs& z, Solution& out) const;
  /// The damped step from z along it.delta: it.lambda halved until the monotonicity test holds.
  template <typename Formula>
  DampedStep dampedStep(
      Formula& formula, State& w, const VectorXs& z, Scalar norm_delta, Iterate& it) const;
  template <typename Formula>
  void estimateError(Formula& formula,
                     State& w,
                     internal::CollocationJacobians<Problem>& jacobians,
                     const VectorXs& z,
                     Solution& out) const;
  template <typename Formula>
  void fillSolution(Formula& formula, State& w, const VectorXs& z, Solution& out) const;
  template <typename Formula>
  VectorXs unknownsOn(const VectorXs& mesh, const Solution& interpolant) const;
  /// The next mesh from the error estimates, for an interpolant of the given order.
  VectorXs adaptMesh(const Solution& current, bool allow_removal, Scalar order) const;
  /// Why a mesh of `nodes` nodes may not be solved on (over max_nodes, or over the memory
  /// limit), or "" if it may.
  std::string meshCapExceeded(int n, Eigen::Index nodes) const;
  VectorXs scales(const VectorXs& z, int n) const;
  /// max_k |v_k| / scale_k over the points of v.
  static Scalar scaledNorm(const VectorXs& v, const VectorXs& scale);

  const Problem& problem_;
  Conditions conditions_;
  Options options_;
};

/// \brief A mesh on [0, T] with `nodes` points, graded towards both ends (where the boundary
/// layers of Hamiltonian BVPs sit): t(s) = T·((1 − g)s + g(1 − cos πs)/2), g ∈ [0, 1).
template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> gradedMesh(Scalar horizon,
                                                    int nodes,
                                                    Scalar grading = Scalar(0.5));

}  // namespace kfb

#include "kfb/bvp/collocation-solver.hxx"

#endif  // KFB_BVP_COLLOCATION_SOLVER_HPP_
