// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEEDBACK_CLOSED_LOOP_HPP_
#define KFB_FEEDBACK_CLOSED_LOOP_HPP_

#include <cmath>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/feedback/feedback-law.hpp"
#include "kfb/feedback/fwd.hpp"

namespace kfb {

/// \brief Options of the closed-loop simulation (defaults: the spec's grid, tight tolerances).
struct ClosedLoopOptions {
  enum class Method { kBdf, kAdams };
  /// Final time T (> 0); the simulator uses its OCP's horizon when this is ≤ 0.
  double horizon = 0;
  /// Step of the equidistant output grid (> 0; the spec's 0.01). T must be a multiple of it.
  double output_step = 0.01;
  /// CVODE's relative and absolute tolerances (> 0). The defaults keep the integration error
  /// (~1e-6) far below the surrogate errors the metrics measure (≥ 1e-4).
  double rel_tol = 1e-6;
  double abs_tol = 1e-8;
  /// Step budget over [0, T] (≥ 1): more steps are a NumericalError.
  long max_steps = 100000;
  /// BDF with Newton iteration (the system is mildly stiff), or Adams with fixed-point iteration.
  Method method = Method::kBdf;
  /// How BDF solves its Newton systems (I − γJ) δ = r:
  /// - kDense: a dense LU of the (N + 1)² matrix (O(N³) per setup);
  /// - kKrylov: GMRES preconditioned by the exact inverse of the Newton matrix at the last
  ///   Jacobian, E − γA by a sparse LU (KLU) and the law's rank-m term D ∂u/∂x by the Woodbury
  ///   formula (O(nnz) per setup), so GMRES needs one or two iterations;
  /// - kAuto: kDense up to kDenseNewtonMaxStates states, kKrylov above.
  enum class NewtonSolver { kAuto, kDense, kKrylov };
  NewtonSolver newton_solver = NewtonSolver::kAuto;
  /// kAuto's switch. Measured (docs/math/model-reduction.md): the two cost the same at N = 36,
  /// the Krylov solver is 2.6× faster at N = 116 and 170× at N = 1604.
  static constexpr long kDenseNewtonMaxStates = 64;
  /// \brief The solver kAuto picks for N states (the others are returned as they are).
  NewtonSolver newtonSolverFor(long n) const {
    if (newton_solver != NewtonSolver::kAuto) return newton_solver;
    return n <= kDenseNewtonMaxStates ? NewtonSolver::kDense : NewtonSolver::kKrylov;
  }
  /// Cost with the obstacle penalty and report penetration (false: the LQ cost only).
  bool with_obstacle = true;
  /// A start inside the obstacle is refused (a user's start must be outside) unless this is set:
  /// a loop that continues from where another one already is (ReplanningClosedLoop).
  bool allow_infeasible_start = false;
  /// Times where the disturbance or the measurement jumps (pulse edges: pulseEdges()). The
  /// integration stops exactly there and restarts, so no jump falls inside a step — otherwise
  /// the error control can smear a jump or step right over a short pulse that starts while the
  /// state is at rest. Entries outside (0, T) are ignored; must be finite.
  std::vector<double> breakpoints;

  /// \throws InvalidArgument naming the option.
  void validate() const;

  /// \brief Peak memory of a simulation of N states, in bytes: x, u on the output grid and,
  /// with the dense Newton solver, the dense E⁻¹A and E⁻¹D, CVODE's dense Newton matrix, its
  /// saved copy and the Jacobian probe (about 5 N²). The Krylov solver's sparse factors and
  /// vectors are O(N) (the GST matrices have a bounded number of entries per row).
  /// ClosedLoopSimulator checks it against the memory limit (kfb/memory-limit.hpp) on
  /// construction.
  double memoryEstimate(long n, double horizon) const {
    const double points = std::floor(horizon / output_step) + 1;
    const double newton = method == Method::kBdf && newtonSolverFor(n) == NewtonSolver::kDense
                              ? 5.0 * double(n + 1) * double(n + 1)
                              : 400.0 * double(n + 1);
    return 8.0 * (newton + points * double(n + 3));
  }
};

/// \brief The simulated trajectory on the output grid and its metrics (spec section 6).
struct ClosedLoopResult {
  Eigen::VectorXd t;       ///< the grid 0, h, …, T
  Eigen::MatrixXd x;       ///< N × K states
  Eigen::MatrixXd u;       ///< m × K applied controls
  double cost = 0;         ///< ∫₀ᵀ r_pen(x, u) dt (integrated by CVODE as an extra state)
  double max_penetration;  ///< max over the grid and the nodes of C_i (≤ 0: no contact)
  long steps = 0, rhs_evaluations = 0, jacobian_evaluations = 0, linear_solver_setups = 0;
  long nonlinear_iterations = 0;  ///< Newton (BDF) or fixed-point (Adams) iterations
  long linear_iterations = 0;     ///< GMRES iterations (the Krylov Newton solver; 0 otherwise)
  double seconds = 0;             ///< wall time of the ODE solve (the paper's ExTimeSR)
  double total_seconds = 0;       ///< including setup and the post-processing on the grid
};

/// \brief An external disturbance d(t) ∈ R^N added to the right-hand side:
/// E ẋ = A x + D u + d(t). A force w(t) on the gripper is d = D w(t). `d` arrives zeroed.
using Disturbance = std::function<void(double t, Eigen::Ref<Eigen::VectorXd> d)>;
/// \brief What the controller measures: `measured` (arrives as x) may be changed, e.g. by
/// noise. For an adaptive integrator it must be a deterministic function of (t, x) — hold
/// sampled noise piecewise constant in t rather than drawing anew on every call.
using Measurement = std::function<void(
    double t, const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> measured)>;

/// \brief Closed loop E ẋ = A x + D K(x̃) + d(t) of the GST model under a feedback law, with
/// SUNDIALS CVODE; E is applied through a sparse LU (SuiteSparse KLU), never inverted.
///
/// SUNDIALS failures become NumericalError with the flag's name, the time and the step size;
/// an exception thrown by the law or a hook stops the integration and is rethrown as is.
class ClosedLoopSimulator {
 public:
  /// \param[in] ocp the plant E ẋ = A x + D u, the running cost (Q, R and, with
  /// options.with_obstacle, the constraints' penalty) and the default horizon
  /// \param[in] options tolerances, output grid, horizon (0: the OCP's)
  explicit ClosedLoopSimulator(const DescriptorOcpTpl<double>& ocp,
                               ClosedLoopOptions options = ClosedLoopOptions());
  /// \brief The closed loop of the GST model's OCP (makeGstOcp()).
  explicit ClosedLoopSimulator(const GstModelTpl<double>& model,
                               ClosedLoopOptions options = ClosedLoopOptions());
  ~ClosedLoopSimulator();
  ClosedLoopSimulator(ClosedLoopSimulator&&) noexcept;
  ClosedLoopSimulator& operator=(ClosedLoopSimulator&&) noexcept;

  const ClosedLoopOptions& options() const;
  int stateDim() const;

  /// \throws InvalidArgument if the law's or x0's dimensions do not fit or x0 is not finite;
  /// NumericalError when CVODE fails.
  ClosedLoopResult simulate(const FeedbackLawTpl<double>& law,
                            const Eigen::Ref<const Eigen::VectorXd>& x0,
                            const Disturbance& disturbance = {},
                            const Measurement& measurement = {}) const;

  /// \brief The right-hand side CVODE integrates, ẏ for y = [x; c] (size N + 1, c the cost
  /// accumulated so far), without disturbance and with the exact state measured.
  Eigen::VectorXd rightHandSide(const FeedbackLawTpl<double>& law,
                                double t,
                                const Eigen::Ref<const Eigen::VectorXd>& y) const;
  /// \brief Its Jacobian ∂ẏ/∂y ((N + 1) × (N + 1)), the matrix handed to CVODE's Newton
  /// iteration (BDF). \throws InvalidArgument if the law has no analytic Jacobian (CVODE then
  /// uses difference quotients).
  Eigen::MatrixXd rightHandSideJacobian(const FeedbackLawTpl<double>& law,
                                        double t,
                                        const Eigen::Ref<const Eigen::VectorXd>& y) const;

  struct Impl;  ///< implementation (SUNDIALS, KLU): defined in the library only

 private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace kfb

#endif  // KFB_FEEDBACK_CLOSED_LOOP_HPP_
