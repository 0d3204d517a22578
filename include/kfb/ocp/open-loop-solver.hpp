// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_OPEN_LOOP_SOLVER_HPP_
#define KFB_OCP_OPEN_LOOP_SOLVER_HPP_

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/bvp/bvp-solution.hpp"
#include "kfb/bvp/collocation-solver.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/macros.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/fwd.hpp"
#include "kfb/ocp/penalized-pmp.hpp"

namespace kfb {

/// \brief Options of the open-loop (PMP) solve. See docs/math/bvp-collocation.md.
template <typename Scalar_>
struct OpenLoopOptionsTpl {
  using Scalar = Scalar_;
  Scalar rel_tol = Scalar(1e-6);           ///< collocation relative tolerance (final β)
  Scalar continuation_tol = Scalar(1e-3);  ///< looser tolerance for the intermediate β steps
  bool with_obstacle = true;               ///< false: the LQ problem without penalty
  /// Accept starts that violate a constraint (the penalised problem is defined there: states a
  /// closed loop visits inside the obstacle, for aggregation); false refuses them as bad input.
  bool allow_infeasible_start = false;
  int initial_nodes = 61;  ///< graded initial mesh
  int max_nodes = 5000;
  Scalar beta_start = Scalar(1);   ///< first β of the continuation (then × growth)
  Scalar beta_growth = Scalar(4);  ///< initial ratio β_{k+1}/β_k; adapted on the way
  int max_continuation_steps = 60;
  /// Newton iterations allowed per mesh in an intermediate β step: a step that needs more was too
  /// large, and failing it early (then halving the growth in log β) is cheaper than damping on.
  int continuation_max_newton = 8;
  /// Elimination of the collocation Newton matrix (block LU with row pivoting, or block QR).
  AbdElimination elimination = AbdElimination::kPivotedLu;
  /// Collocation formula: 3-stage order 4 (default) or 4-stage order 6.
  CollocationFormula formula = CollocationFormula::kOrder4;
  /// Threads of one solve (CollocationOptionsTpl::threads: the Newton matrix's two sweeps at once
  /// with any value but 1; 0: all cores). The result is the same for any value. OpenLoopBatchTpl
  /// runs its solves on one thread each when it runs several at once.
  int threads = 1;
  Scalar output_step = Scalar(0.01);  ///< equidistant output grid (docs/benchmark.md §6)
  /// Start homotopy (solve(x0, anchors)): steps allowed from an anchor to x0.
  int max_homotopy_steps = 40;
  /// Its first step in s ∈ [0, 1] (then doubled after an easy step, halved after a failed one).
  Scalar homotopy_first_step = Scalar(0.25);
  /// Bounded effort: the strategies of one solve stop trying once they have factorised the
  /// collocation Newton matrix this often together.
  int max_factorizations = 4000;
  /// solve(x0, anchors): false stops at the first strategy that converges; true tries them all
  /// and returns the cheapest (the others are reported in Result::attempts).
  bool try_all_strategies = false;

  void validate() const;

  /// \brief Memory of the result on the output grid for N states and horizon T, in bytes:
  /// x, p (N each), u (2) and the interpolated w = [x; λ] (2N) at T/output_step + 1 points. The
  /// solver checks it, and the collocation's initial mesh, against the memory limit before it
  /// starts (kfb/memory-limit.hpp).
  double outputMemoryEstimate(Eigen::Index n, Scalar horizon) const {
    const double points = std::floor(double(horizon) / double(output_step)) + 1;
    return double(sizeof(Scalar)) * points * (4.0 * double(n) + 2.0);
  }
};

/// \brief One strategy's try at an open-loop solve (a local optimum if it converged).
template <typename Scalar>
struct OpenLoopAttemptTpl {
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  std::string strategy;  ///< "beta continuation" or "start homotopy from anchor k"
  BvpStatus status = BvpStatus::kNotConverged;
  std::string message;         ///< why it failed (stalled β or s, Newton damping, mesh cap, …)
  Scalar cost = 0;             ///< of its solution (if converged)
  Scalar max_penetration = 0;  ///< of its solution
  int factorizations = 0;
  double seconds = 0;
  /// A converged attempt's x, p, u on the result's output grid (empty otherwise): the local
  /// optima side by side, for reports and plots.
  MatrixXs x, p, u;
  bool converged() const { return status == BvpStatus::kConverged; }
};

/// \brief An optimal open-loop trajectory with its costate and diagnostics.
template <typename Scalar_>
struct OpenLoopResultTpl {
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;

  BvpStatus status = BvpStatus::kNotConverged;
  std::string message;
  BvpSolutionTpl<Scalar> bvp;  ///< w = [x; λ] on the adapted mesh, with its interpolant
  VectorXs t;                  ///< equidistant grid 0, step, …, T
  MatrixXs x, p, u;            ///< on the grid: N × K, N × K (p = ∇ₓv), 2 × K
  Scalar cost = 0;  ///< ∫₀ᵀ r_pen dt (Simpson on the collocation mesh) + the terminal cost, if any
  Scalar max_penetration = 0;  ///< max over grid, mesh and nodes of C_i (≤ 0: never inside)
  std::vector<Scalar> betas;   ///< continuation steps taken (accepted β values)
  int rejected_steps = 0;      ///< continuation steps that failed and were retried smaller
  int newton_iterations = 0, factorizations = 0;
  double seconds = 0;
  /// Of all its collocation solves (every strategy tried); `seconds − times.total` is the rest:
  /// setting up the problems, the continuation's predictions, the output on the grid.
  CollocationTimes times;
  /// solve(x0, anchors): the strategy this solution is from, and every strategy tried in order
  /// (the local optima among them); empty for solve(x0).
  std::string strategy;
  std::vector<OpenLoopAttemptTpl<Scalar>> attempts;

  bool converged() const { return status == BvpStatus::kConverged; }
};

/// \brief Solves the penalised open-loop OCP of the GST model from a start state by collocation
/// and continuation in β: β = 0 is the LQ problem (linear, solved by one Newton step on the
/// initial mesh), then β_k grows geometrically to the configured β with an adaptive ratio: a
/// Newton failure retries from the last accepted solution with the square root of the ratio,
/// fast convergence squares it. Intermediate steps use `continuation_tol`, the final one
/// `rel_tol`. solve() keeps its state (the continuation's β, the meshes) per call, so one solver
/// may serve many threads at once.
template <typename Scalar_>
class OpenLoopSolverTpl {
 public:
  using Scalar = Scalar_;
  using VectorXs = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  using MatrixXs = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;
  using Options = OpenLoopOptionsTpl<Scalar>;
  using Result = OpenLoopResultTpl<Scalar>;
  using Problem = PenalizedPmpProblemTpl<Scalar>;
  /// Storage its collocation solves share (see solve(x0, anchors, workspace)).
  using Workspace = CollocationWorkspaceTpl<Scalar>;

  /// \param[in] ocp the problem (copied: the solver does not refer to it afterwards)
  /// \param[in] options with_obstacle applies to problems with state constraints
  explicit OpenLoopSolverTpl(DescriptorOcpTpl<Scalar> ocp, Options options = Options());
  /// \brief The solver of the GST model's OCP (makeGstOcp()).
  explicit OpenLoopSolverTpl(const GstModelTpl<Scalar>& model, Options options = Options());

  /// \brief Solves from x0 (size N). \throws InvalidArgument for a bad x0, MemoryLimitError if
  /// the output grid or the initial collocation mesh would not fit into the memory limit.
  Result solve(const VectorXs& x0) const;
  /// \brief Solves from x0 warm-started by a neighbouring solution (its mesh and trajectory; the
  /// continuation starts at the neighbour's β if it had the obstacle); where that fails, solve(x0).
  /// \throws InvalidArgument also if the neighbour's horizon differs from the problem's.
  Result solve(const VectorXs& x0, const Result& neighbour) const;
  /// \brief Solves from x0 by several strategies, for starts where the β continuation alone
  /// stalls (a path through the obstacle at small β cannot move around it as β grows): first the
  /// β continuation of solve(x0); then, for each anchor a_k (a start whose optimum is easy, e.g.
  /// x0 at rest), a homotopy in the start state: a_k is solved, and its optimum is continued at
  /// the target β along x0(s) = a_k + s (x0 − a_k), s: 0 → 1 with adaptive steps. It keeps the
  /// homotopy class of a_k's optimum (around the obstacle). Without try_all_strategies it stops
  /// at the first converged strategy; with it, it returns the cheapest. Every strategy tried is
  /// in Result::attempts; the effort is bounded by max_factorizations. Deterministic.
  Result solve(const VectorXs& x0, const std::vector<VectorXs>& anchors) const;
  /// \brief solve(x0, anchors) with one strategy before the others: the warm start from a
  /// neighbouring solution of solve(x0, neighbour), given up after a few rejected β steps. A
  /// receding plan passes the remainder of its last plan (bvp = BvpSolution::tailFrom(t) over the
  /// time that remains), and the solve is then one Newton sequence at the final β if the state
  /// is near that plan's. \throws InvalidArgument also if the neighbour's horizon differs from
  /// the problem's.
  Result solve(const VectorXs& x0,
               const Result& neighbour,
               const std::vector<VectorXs>& anchors) const;

  /// \brief solve(x0, anchors) with the collocation's factor storage in `workspace`, for a
  /// sequence of solves (a receding-horizon loop's replans): the storage, the largest buffer of
  /// a solve, is then allocated and faulted in once for the sequence (CollocationWorkspaceTpl).
  /// Without one, each solve uses one of its own for all its β steps and strategies. One solve
  /// at a time per workspace; the result does not depend on it.
  Result solve(const VectorXs& x0,
               const std::vector<VectorXs>& anchors,
               Workspace& workspace) const;
  /// \brief solve(x0, neighbour, anchors) with the collocation's factor storage in `workspace`.
  Result solve(const VectorXs& x0,
               const Result& neighbour,
               const std::vector<VectorXs>& anchors,
               Workspace& workspace) const;

  /// Result::strategy of a solve that converged from its warm start (solve(x0, neighbour,
  /// anchors)).
  static constexpr const char* kWarmStartStrategy = "warm start from the neighbour";

  const Options& options() const { return options_; }
  const DescriptorOcpTpl<Scalar>& ocp() const { return ocp_; }

 private:
  /// x0's size, finiteness, position outside the obstacle and the output grid's memory.
  void requireStart(const VectorXs& x0) const;
  Result finish(const Problem& problem, BvpSolutionTpl<Scalar> bvp, Result result) const;
  /// The secant predictor in log β (step = log(β_try/β_k), last_step = log(β_k/β_{k−1}) or 0).
  static BvpSolutionTpl<Scalar> predict(const BvpSolutionTpl<Scalar>& current,
                                        const BvpSolutionTpl<Scalar>& previous,
                                        Scalar step,
                                        Scalar last_step);
  /// One collocation solve from `start` (mesh, values and interpolant); max_newton 0: default.
  BvpSolutionTpl<Scalar> collocate(const Problem& problem,
                                   const VectorXs& x0,
                                   Scalar tol,
                                   const BvpSolutionTpl<Scalar>& start,
                                   Workspace& workspace,
                                   int max_newton = 0) const;
  /// Rejected β steps after which solve(x0, anchors) gives up the β continuation for the next
  /// strategy: on the hard-start box every β continuation that converged needed at most 2, and a
  /// stalling one goes on for 8 more (about 1 s).
  static constexpr int kRejectionsBeforeAnotherStrategy = 3;
  /// Whether `neighbour` can warm-start this problem (converged, of its size); throws for another
  /// horizon.
  bool usableNeighbour(const Result& neighbour) const;
  /// The continuation from the neighbour's solution and β, with at most `max_rejections` rejected
  /// β steps; no fallback.
  Result warmStart(const VectorXs& x0,
                   const Result& neighbour,
                   int max_rejections,
                   Workspace& workspace) const;
  /// The strategies of solve(x0, anchors), after the warm start from `neighbour` if not null.
  Result solveByStrategies(const VectorXs& x0,
                           const Result* neighbour,
                           const std::vector<VectorXs>& anchors,
                           Workspace& workspace) const;
  /// The homotopy from `anchor` to x0 at the target β (see solve(x0, anchors)).
  Result startHomotopy(const VectorXs& x0,
                       const VectorXs& anchor,
                       int budget,
                       Workspace& workspace) const;
  /// solve(x0) with at most `max_rejections` rejected β steps, to `final_tol` at the target β.
  Result solveByBeta(const VectorXs& x0,
                     int max_rejections,
                     Scalar final_tol,
                     Workspace& workspace) const;
  Result continuation(Problem& penalised,
                      const VectorXs& x0,
                      BvpSolutionTpl<Scalar> start,
                      Scalar beta_start,
                      Result result,
                      int max_rejections,
                      Scalar final_tol,
                      Workspace& workspace) const;

  DescriptorOcpTpl<Scalar> ocp_;
  Options options_;
  Problem free_problem_;  // β-independent; the penalised problem is per solve (its β changes)
};

}  // namespace kfb

#include "kfb/ocp/open-loop-solver.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::OpenLoopOptionsTpl)
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::OpenLoopAttemptTpl)
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::OpenLoopResultTpl)
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::OpenLoopSolverTpl)

#endif  // KFB_OCP_OPEN_LOOP_SOLVER_HPP_
