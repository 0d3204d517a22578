// SPDX-License-Identifier: BSD-3-Clause
// The closed loop over SUNDIALS CVODE (all SUNDIALS glue lives here, not in public headers).
#include "kfb/feedback/closed-loop.hpp"

#include <cvode/cvode.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_spgmr.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunnonlinsol/sunnonlinsol_fixedpoint.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <exception>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>

#include <Eigen/LU>

#include "kfb/errors.hpp"
#include "kfb/linalg/klu-solver.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/validation.hpp"

namespace kfb {
namespace {

// Owners of the SUNDIALS objects, so that every exit path frees them.
struct SundialsContext {
  SUNContext ctx = nullptr;
  SundialsContext() {
    if (SUNContext_Create(nullptr, &ctx) != 0) throw NumericalError("SUNContext_Create failed");
  }
  ~SundialsContext() { SUNContext_Free(&ctx); }
};
struct Vector {
  N_Vector v;
  Vector(sunindextype n, SUNContext ctx) : v(N_VNew_Serial(n, ctx)) {
    if (!v) throw NumericalError("N_VNew_Serial failed");
  }
  ~Vector() { N_VDestroy(v); }
  Eigen::Map<Eigen::VectorXd> map() { return {N_VGetArrayPointer(v), N_VGetLength(v)}; }
};
struct CvodeMemory {
  void* mem;
  CvodeMemory(int method, SUNContext ctx) : mem(CVodeCreate(method, ctx)) {
    if (!mem) throw NumericalError("CVodeCreate failed");
  }
  ~CvodeMemory() { CVodeFree(&mem); }
};
struct Matrix {
  SUNMatrix m = nullptr;
  ~Matrix() {
    if (m) SUNMatDestroy(m);
  }
};
struct LinearSolver {
  SUNLinearSolver s = nullptr;
  ~LinearSolver() {
    if (s) SUNLinSolFree(s);
  }
};
struct NonlinearSolver {
  SUNNonlinearSolver s = nullptr;
  ~NonlinearSolver() {
    if (s) SUNNonlinSolFree(s);
  }
};

// CVODE's own error text goes into the exception instead of stderr.
void collectError(int, const char*, const char* function, char* message, void* sink) {
  auto* text = static_cast<std::string*>(sink);
  *text = std::string(function) + ": " + message;
}

[[noreturn]] void throwCvode(void* mem,
                             const char* call,
                             int flag,
                             const std::string& detail = {}) {
  std::ostringstream os;
  os.precision(10);
  char* name = CVodeGetReturnFlagName(flag);  // malloc'ed by SUNDIALS: the caller frees it
  os << "CVODE: " << call << " returned " << (name ? name : "?") << " (" << flag << ")";
  std::free(name);
  if (mem) {
    sunrealtype t = 0, h = 0;
    long steps = 0;
    CVodeGetCurrentTime(mem, &t);
    CVodeGetLastStep(mem, &h);
    CVodeGetNumSteps(mem, &steps);
    os << " at t = " << t << ", last step " << h << ", after " << steps << " steps";
  }
  if (!detail.empty()) os << " [" << detail << "]";
  if (flag == CV_REPTD_RHSFUNC_ERR || flag == CV_FIRST_RHSFUNC_ERR)
    os << ": the right-hand side was not finite at the states CVODE tried — the obstacle's "
          "penalty exp(beta C) overflows deep inside the ball, or the law's control is not "
          "finite; the law drove the plant where the problem is not defined";
  throw NumericalError(os.str());
}

void check(void* mem, const char* call, int flag) {
  if (flag < 0) throwCvode(mem, call, flag);
}

}  // namespace

void ClosedLoopOptions::validate() const {
  requireNonNegative("closed_loop.horizon", horizon);
  requirePositive("closed_loop.output_step", output_step);
  requirePositive("closed_loop.rel_tol", rel_tol);
  requirePositive("closed_loop.abs_tol", abs_tol);
  if (max_steps < 1)
    internal::throwOutOfRange("closed_loop.max_steps", max_steps, "an integer >= 1");
  for (double b : breakpoints) requireFinite("closed_loop.breakpoints entry", b);
  if (horizon > 0) {
    const double intervals = horizon / output_step;
    if (std::abs(intervals - std::round(intervals)) > 1e-9 * intervals)
      throw InvalidArgument(
          "closed_loop.horizon = " + internal::formatValue(horizon) +
          " is not a multiple of closed_loop.output_step = " + internal::formatValue(output_step));
  }
}

struct ClosedLoopSimulator::Impl {
  ClosedLoopOptions options;
  DescriptorOcpTpl<double>::SparseMatrixXs e, a, d, q;
  Eigen::MatrixXd r;
  KluSolver e_lu;
  std::optional<ExponentialPenaltyTpl<double>> penalty;  // of the constraints, if any
  int n;
  ClosedLoopOptions::NewtonSolver newton;  // kDense or kKrylov (BDF only)

  double maxConstraint(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return penalty ? penalty->constraints().maxConstraint(x) : -HUGE_VAL;
  }

  explicit Impl(const DescriptorOcpTpl<double>& ocp, ClosedLoopOptions opts)
      : options(std::move(opts)),
        e(ocp.E()),
        a(ocp.A()),
        d(ocp.D()),
        q(ocp.Q()),
        r(ocp.R()),
        penalty(ocp.hasConstraints() ? std::optional(ocp.penalty()) : std::nullopt),
        n(static_cast<int>(ocp.stateDim())),
        newton(options.newtonSolverFor(n)) {
    options.with_obstacle = options.with_obstacle && penalty.has_value();
    if (options.horizon <= 0) options.horizon = ocp.horizon();
    options.validate();
    const bool dense = options.method == ClosedLoopOptions::Method::kBdf &&
                       newton == ClosedLoopOptions::NewtonSolver::kDense;
    requireMemory("the closed-loop simulation of N = " + std::to_string(n) + " states (" +
                      (dense ? "dense CVODE Newton matrices" : "sparse CVODE Newton solves") +
                      ", output grid of horizon " + internal::formatValue(options.horizon) +
                      " / output_step " + internal::formatValue(options.output_step) + ")",
                  options.memoryEstimate(n, options.horizon));
    e_lu.compute(e);
  }

  // E⁻¹A and E⁻¹D, dense: the dense Newton Jacobian's blocks, formed on first use (the Krylov
  // solver never needs them).
  const Eigen::MatrixXd& aTilde() const {
    formTildes();
    return a_tilde_;
  }
  const Eigen::MatrixXd& bTilde() const {
    formTildes();
    return b_tilde_;
  }

 private:
  void formTildes() const {
    std::call_once(tildes_formed_, [this] {
      a_tilde_ = Eigen::MatrixXd(a);
      e_lu.solveInPlace(a_tilde_);
      b_tilde_ = Eigen::MatrixXd(d);
      e_lu.solveInPlace(b_tilde_);
    });
  }
  mutable std::once_flag tildes_formed_;
  mutable Eigen::MatrixXd a_tilde_, b_tilde_;
};

namespace {

// What the right-hand side needs during one simulate() call.
// CVODE's work counters (they restart at every CVodeReInit).
struct SolverCounters {
  long steps = 0, rhs = 0, jacobians = 0, linear_rhs = 0, setups = 0, linear_iterations = 0,
       nonlinear_iterations = 0;
  static SolverCounters of(void* mem, const ClosedLoopSimulator::Impl& m) {
    SolverCounters c;
    CVodeGetNumSteps(mem, &c.steps);
    CVodeGetNumRhsEvals(mem, &c.rhs);
    CVodeGetNumNonlinSolvIters(mem, &c.nonlinear_iterations);
    if (m.options.method == ClosedLoopOptions::Method::kBdf) {
      // The Krylov solver's Jacobians are the preconditioner's (psetup with jok false).
      if (m.newton == ClosedLoopOptions::NewtonSolver::kDense)
        CVodeGetNumJacEvals(mem, &c.jacobians);
      else
        CVodeGetNumPrecEvals(mem, &c.jacobians);
      CVodeGetNumLinRhsEvals(mem, &c.linear_rhs);
      CVodeGetNumLinSolvSetups(mem, &c.setups);
      CVodeGetNumLinIters(mem, &c.linear_iterations);
    }
    return c;
  }
  SolverCounters& operator+=(const SolverCounters& o) {
    steps += o.steps, rhs += o.rhs, jacobians += o.jacobians;
    linear_rhs += o.linear_rhs, setups += o.setups, linear_iterations += o.linear_iterations;
    nonlinear_iterations += o.nonlinear_iterations;
    return *this;
  }
};

struct NewtonPreconditioner;

struct RhsData {
  const ClosedLoopSimulator::Impl* model;
  const FeedbackLawTpl<double>* law;
  FeedbackWorkspaceTpl<double> workspace;
  const Disturbance* disturbance;
  const Measurement* measurement;
  Eigen::VectorXd measured, u, rhs, d;
  std::exception_ptr error;

  // ẋ = E⁻¹(A x + D u + d(t)) with u = K(measured x), and ċ = r_pen(x, u).
  void evaluate(double t,
                const Eigen::Ref<const Eigen::VectorXd>& y,
                Eigen::Ref<Eigen::VectorXd> ydot) {
    const int n = model->n;
    const auto x = y.head(n);
    control(t, x);
    rhs.noalias() = model->a * x;
    rhs.noalias() += model->d * u;
    if (*disturbance) {
      d.setZero();
      (*disturbance)(t, d);
      rhs += d;
    }
    model->e_lu.solveInPlace(rhs);
    ydot.head(n) = rhs;
    double cost = x.dot(model->q * x) + u.dot(model->r * u);
    if (model->options.with_obstacle) cost += model->penalty->value(x);
    ydot(n) = cost;
  }

  void control(double t, const Eigen::Ref<const Eigen::VectorXd>& x) {
    law->evaluateAt(t, measure(t, x), u, workspace);
  }

  const Eigen::Ref<const Eigen::VectorXd> measure(double t,
                                                  const Eigen::Ref<const Eigen::VectorXd>& x) {
    if (!*measurement) return x;
    measured = x;
    (*measurement)(t, x, measured);
    return measured;
  }

  // The Jacobian J = [[E⁻¹(A + D ∂u/∂x), 0], [gᵀ, 0]] with the cost gradient
  // g = 2Qx + 2(∂u/∂x)ᵀRu + ∇Π(x): this sets du_dx and cost_gradient at y. With a measurement
  // hook, ∂u/∂x is taken at the measured state (exact for additive noise; Newton tolerates the
  // rest). A law without a Jacobian gets ∂u/∂x = 0 if `zero_without` (a preconditioner only
  // needs to be close), else this returns false.
  bool linearize(double t, const Eigen::Ref<const Eigen::VectorXd>& y, bool zero_without = false) {
    const int n = model->n;
    const auto x = y.head(n);
    const auto xm = measure(t, x);
    if (!law->hasJacobian() || !law->jacobian(xm, du_dx, workspace)) {
      if (!zero_without) return false;
      du_dx.setZero();
    }
    law->evaluateAt(t, xm, u, workspace);
    cost_gradient.noalias() = 2.0 * (model->q * x);
    cost_gradient.noalias() += 2.0 * du_dx.transpose() * (model->r * u);
    if (model->options.with_obstacle) {
      model->penalty->gradient(x, penalty_gradient);
      cost_gradient += penalty_gradient;
    }
    return true;
  }

  // J as a dense matrix: [[Ã + B̃ ∂u/∂x, 0], [gᵀ, 0]].
  bool jacobian(double t,
                const Eigen::Ref<const Eigen::VectorXd>& y,
                Eigen::Ref<Eigen::MatrixXd> j) {
    if (!linearize(t, y)) return false;
    const int n = model->n;
    j.setZero();
    j.topLeftCorner(n, n) = model->aTilde();
    j.topLeftCorner(n, n).noalias() += model->bTilde() * du_dx;
    j.block(n, 0, 1, n) = cost_gradient.transpose();
    return true;
  }

  Eigen::MatrixXd du_dx;
  Eigen::VectorXd cost_gradient, penalty_gradient;
  NewtonPreconditioner* preconditioner;  // the Krylov Newton solver's (owned by the session)
};

// The Krylov Newton solver's preconditioner: the exact inverse of the Newton matrix I − γJ at
// the Jacobian J = [[E⁻¹(A + DK), 0], [gᵀ, 0]] of its last setup (K = ∂u/∂x, g the cost
// gradient). (I − γJ)[z; ζ] = [r; ρ] means (E − γA − γDK) z = E r and ζ = ρ + γ gᵀz; with
// F = E − γA (KLU: its pattern is analysed once, only the values change with γ) and Y = F⁻¹D,
// the Woodbury formula gives z = v + γ Y (I − γKY)⁻¹ K v with v = F⁻¹E r. So GMRES meets an
// operator that differs from the identity only by how far J moved since the setup.
struct NewtonPreconditioner {
  KluSolver f_lu;
  Eigen::MatrixXd k, y;  // K (m × N), F⁻¹D (N × m)
  Eigen::VectorXd g, v;
  Eigen::PartialPivLU<Eigen::MatrixXd> capacitance;  // I − γKY (m × m)
  double gamma = 0;

  // Takes a new Jacobian unless CVODE says the saved one will do (jok).
  void setup(RhsData& data,
             double t,
             const Eigen::Ref<const Eigen::VectorXd>& state,
             bool jok,
             double new_gamma) {
    const ClosedLoopSimulator::Impl& m = *data.model;
    if (!jok || k.size() == 0) {
      data.linearize(t, state, /*zero_without=*/true);
      k = data.du_dx;
      g = data.cost_gradient;
    }
    gamma = new_gamma;
    const DescriptorOcpTpl<double>::SparseMatrixXs f = m.e - gamma * m.a;
    f_lu.factorize(f);
    y = Eigen::MatrixXd(m.d);
    f_lu.solveInPlace(y);
    capacitance.compute(Eigen::MatrixXd::Identity(k.rows(), k.rows()) - gamma * (k * y));
  }

  void solve(const ClosedLoopSimulator::Impl& m,
             const Eigen::Ref<const Eigen::VectorXd>& r,
             Eigen::Ref<Eigen::VectorXd> z) {
    const int n = m.n;
    v.noalias() = m.e * r.head(n);
    f_lu.solveInPlace(v);
    z.head(n) = v;
    z.head(n).noalias() += gamma * (y * capacitance.solve(k * v));
    z(n) = r(n) + gamma * g.dot(z.head(n));
  }
};

int rhsCallback(sunrealtype t, N_Vector y, N_Vector ydot, void* user_data) {
  auto* data = static_cast<RhsData*>(user_data);
  const Eigen::Map<const Eigen::VectorXd> yv(N_VGetArrayPointer(y), N_VGetLength(y));
  Eigen::Map<Eigen::VectorXd> ydotv(N_VGetArrayPointer(ydot), N_VGetLength(ydot));
  try {
    data->evaluate(t, yv, ydotv);
  } catch (...) {
    data->error = std::current_exception();
    return -1;  // unrecoverable: CVODE stops, simulate() rethrows
  }
  // A non-finite derivative (e.g. a penalty overflow at a trial state) is recoverable: CVODE
  // retries with a smaller step.
  return ydotv.allFinite() ? 0 : 1;
}

int jacobianCallback(sunrealtype t,
                     N_Vector y,
                     N_Vector,
                     SUNMatrix j,
                     void* user_data,
                     N_Vector,
                     N_Vector,
                     N_Vector) {
  auto* data = static_cast<RhsData*>(user_data);
  const Eigen::Map<const Eigen::VectorXd> yv(N_VGetArrayPointer(y), N_VGetLength(y));
  Eigen::Map<Eigen::MatrixXd> jm(SUNDenseMatrix_Data(j), SUNDenseMatrix_Rows(j),
                                 SUNDenseMatrix_Columns(j));
  try {
    if (!data->jacobian(t, yv, jm))
      throw InvalidArgument(
          "closed loop: the feedback law says it has a Jacobian (hasJacobian()) but jacobian() "
          "gave none");
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
  return jm.allFinite() ? 0 : 1;
}

int preconditionerSetup(sunrealtype t,
                        N_Vector y,
                        N_Vector,
                        sunbooleantype jok,
                        sunbooleantype* jacobian_current,
                        sunrealtype gamma,
                        void* user_data) {
  auto* data = static_cast<RhsData*>(user_data);
  const Eigen::Map<const Eigen::VectorXd> yv(N_VGetArrayPointer(y), N_VGetLength(y));
  try {
    data->preconditioner->setup(*data, t, yv, jok, gamma);
  } catch (...) {
    data->error = std::current_exception();
    return -1;
  }
  *jacobian_current = jok ? SUNFALSE : SUNTRUE;
  return 0;
}

int preconditionerSolve(sunrealtype,
                        N_Vector,
                        N_Vector,
                        N_Vector r,
                        N_Vector z,
                        sunrealtype,
                        sunrealtype,
                        int,
                        void* user_data) {
  auto* data = static_cast<RhsData*>(user_data);
  const Eigen::Map<const Eigen::VectorXd> rv(N_VGetArrayPointer(r), N_VGetLength(r));
  Eigen::Map<Eigen::VectorXd> zv(N_VGetArrayPointer(z), N_VGetLength(z));
  data->preconditioner->solve(*data->model, rv, zv);
  return zv.allFinite() ? 0 : 1;
}

// The right-hand side's data for one law, with the hooks given (empty ones: none).
RhsData rhsData(const ClosedLoopSimulator::Impl& m,
                const FeedbackLawTpl<double>& law,
                const Disturbance& disturbance,
                const Measurement& measurement) {
  return RhsData{&m,
                 &law,
                 law.makeWorkspace(),
                 &disturbance,
                 &measurement,
                 Eigen::VectorXd(m.n),
                 Eigen::VectorXd(m.d.cols()),
                 Eigen::VectorXd(m.n),
                 Eigen::VectorXd(m.n),
                 nullptr,
                 Eigen::MatrixXd(m.d.cols(), m.n),
                 Eigen::VectorXd(m.n),
                 Eigen::VectorXd(m.n),
                 nullptr};
}

void requireLawFits(const ClosedLoopSimulator::Impl& m, const FeedbackLawTpl<double>& law) {
  if (law.stateDim() != m.n || law.controlDim() != m.d.cols())
    throw InvalidArgument("closed loop: the feedback law maps R^" + std::to_string(law.stateDim()) +
                          " -> R^" + std::to_string(law.controlDim()) + ", the model needs R^" +
                          std::to_string(m.n) + " -> R^" + std::to_string(m.d.cols()));
}

// The right-hand side's data at a probe point y: no disturbance, the exact state measured.
RhsData probeData(const ClosedLoopSimulator::Impl& m,
                  const FeedbackLawTpl<double>& law,
                  const Eigen::Ref<const Eigen::VectorXd>& y) {
  requireLawFits(m, law);
  requireSize("closed loop: y", y, m.n + 1);
  static const Disturbance none;
  static const Measurement exact;
  return rhsData(m, law, none, exact);
}

// GMRES's Krylov dimension: the preconditioned Newton operator is the identity plus the rank-m
// (+ 1 for the cost row) change of J since the last setup, so a few iterations are exact.
constexpr int kKrylovDimension = 10;

// One CVODE integration of y = [x; cost] from (x0, 0): the context, the state, the integrator
// and its solvers, freed together: BDF with Newton on a dense matrix (the law's analytic
// Jacobian if it has one, CVODE's difference quotients otherwise) or by GMRES with the
// NewtonPreconditioner (Jacobian-vector products by CVODE's difference quotients), or Adams with
// fixed-point iteration.
struct CvodeSession {
  SundialsContext context;
  Vector y;
  CvodeMemory cvode;
  Matrix jacobian;
  LinearSolver linear;
  NonlinearSolver fixed_point;
  std::optional<NewtonPreconditioner> preconditioner;  // of the Krylov Newton solver
  std::string message;                                 // CVODE's last error text

  CvodeSession(const ClosedLoopSimulator::Impl& m,
               RhsData& data,
               const Eigen::Ref<const Eigen::VectorXd>& x0)
      : y(m.n + 1, context.ctx),
        cvode(m.options.method == ClosedLoopOptions::Method::kBdf ? CV_BDF : CV_ADAMS,
              context.ctx) {
    const ClosedLoopOptions& o = m.options;
    y.map().head(m.n) = x0;
    y.map()(m.n) = 0;  // the accumulated cost
    void* mem = cvode.mem;
    check(mem, "CVodeSetErrHandlerFn", CVodeSetErrHandlerFn(mem, collectError, &message));
    check(mem, "CVodeInit", CVodeInit(mem, rhsCallback, 0.0, y.v));
    check(mem, "CVodeSStolerances", CVodeSStolerances(mem, o.rel_tol, o.abs_tol));
    check(mem, "CVodeSetUserData", CVodeSetUserData(mem, &data));
    if (o.method == ClosedLoopOptions::Method::kBdf &&
        m.newton == ClosedLoopOptions::NewtonSolver::kKrylov) {
      preconditioner.emplace();
      data.preconditioner = &*preconditioner;
      linear.s = SUNLinSol_SPGMR(y.v, SUN_PREC_LEFT, kKrylovDimension, context.ctx);
      if (!linear.s) throw NumericalError("CVODE: cannot create the GMRES solver");
      check(mem, "CVodeSetLinearSolver", CVodeSetLinearSolver(mem, linear.s, nullptr));
      check(mem, "CVodeSetPreconditioner",
            CVodeSetPreconditioner(mem, preconditionerSetup, preconditionerSolve));
    } else if (o.method == ClosedLoopOptions::Method::kBdf) {
      jacobian.m = SUNDenseMatrix(m.n + 1, m.n + 1, context.ctx);
      linear.s = SUNLinSol_Dense(y.v, jacobian.m, context.ctx);
      if (!jacobian.m || !linear.s) throw NumericalError("CVODE: cannot create the dense solver");
      check(mem, "CVodeSetLinearSolver", CVodeSetLinearSolver(mem, linear.s, jacobian.m));
      if (data.law->hasJacobian())
        check(mem, "CVodeSetJacFn", CVodeSetJacFn(mem, jacobianCallback));
    } else {
      fixed_point.s = SUNNonlinSol_FixedPoint(y.v, 0, context.ctx);
      if (!fixed_point.s) throw NumericalError("CVODE: cannot create the fixed-point solver");
      check(mem, "CVodeSetNonlinearSolver", CVodeSetNonlinearSolver(mem, fixed_point.s));
    }
  }
};

// Where the integration stops and restarts: the breakpoints inside (0, T), sorted, then T.
std::vector<double> stopTimes(const ClosedLoopOptions& o) {
  std::vector<double> stops;
  for (double b : o.breakpoints)
    if (b > 0 && b < o.horizon) stops.push_back(b);
  std::sort(stops.begin(), stops.end());
  stops.erase(std::unique(stops.begin(), stops.end()), stops.end());
  stops.push_back(o.horizon);
  return stops;
}

// The states on the output grid and CVODE's work. One internal step at a time; the grid points
// it passes are interpolated by CVODE's own dense output (CVodeGetDky), which costs no
// right-hand side evaluations. At a breakpoint the integration stops exactly there and restarts
// (CVodeReInit keeps the solvers), so no jump of d(t) or of the measurement falls inside a step.
ClosedLoopResult integrateOnGrid(CvodeSession& session,
                                 const RhsData& data,
                                 const ClosedLoopOptions& o,
                                 const Eigen::Ref<const Eigen::VectorXd>& x0) {
  const Eigen::Index n = x0.size();
  const auto intervals = static_cast<Eigen::Index>(std::llround(o.horizon / o.output_step));
  ClosedLoopResult result;
  result.t = Eigen::VectorXd::LinSpaced(intervals + 1, 0.0, o.horizon);
  result.x.resize(n, intervals + 1);
  result.x.col(0) = x0;
  void* mem = session.cvode.mem;
  const std::vector<double> stops = stopTimes(o);
  std::size_t stop = 0;
  check(mem, "CVodeSetStopTime", CVodeSetStopTime(mem, stops[stop]));
  SolverCounters before;  // CVodeReInit zeroes CVODE's counters: they are summed over the pieces
  Vector grid_state(n + 1, session.context.ctx);
  Eigen::Index next = 1;
  sunrealtype reached = 0;
  while (next <= intervals) {
    const int flag = CVode(mem, o.horizon, session.y.v, &reached, CV_ONE_STEP);
    if (data.error) std::rethrow_exception(data.error);
    if (flag < 0) throwCvode(mem, "CVode", flag, session.message);
    long steps = 0;
    CVodeGetNumSteps(mem, &steps);
    if (before.steps + steps >= o.max_steps)
      throw NumericalError("CVODE: closed_loop.max_steps = " + std::to_string(o.max_steps) +
                           " steps taken before t = " + internal::formatValue(o.horizon) +
                           " (reached t = " + internal::formatValue(double(reached)) +
                           "); the closed loop is too stiff or unstable for these tolerances");
    const bool at_stop = flag == CV_TSTOP_RETURN;
    const bool at_end = at_stop && stop + 1 == stops.size();
    for (; next <= intervals && (result.t(next) <= reached || (next == intervals && at_end));
         ++next) {
      check(mem, "CVodeGetDky",
            CVodeGetDky(mem, std::min<double>(result.t(next), reached), 0, grid_state.v));
      result.x.col(next) = grid_state.map().head(n);
    }
    if (at_stop && !at_end) {
      before += SolverCounters::of(mem, *data.model);
      check(mem, "CVodeReInit", CVodeReInit(mem, reached, session.y.v));
      check(mem, "CVodeSetStopTime", CVodeSetStopTime(mem, stops[++stop]));
    }
  }
  SolverCounters total = before;
  total += SolverCounters::of(mem, *data.model);
  result.steps = total.steps;
  // The difference-quotient Jacobian's evaluations count too.
  result.rhs_evaluations = total.rhs + total.linear_rhs;
  result.jacobian_evaluations = total.jacobians;
  result.linear_solver_setups = total.setups;
  result.linear_iterations = total.linear_iterations;
  result.nonlinear_iterations = total.nonlinear_iterations;
  return result;
}

}  // namespace

Eigen::VectorXd ClosedLoopSimulator::rightHandSide(
    const FeedbackLawTpl<double>& law, double t, const Eigen::Ref<const Eigen::VectorXd>& y) const {
  RhsData data = probeData(*impl_, law, y);
  Eigen::VectorXd ydot(impl_->n + 1);
  data.evaluate(t, y, ydot);
  return ydot;
}

Eigen::MatrixXd ClosedLoopSimulator::rightHandSideJacobian(
    const FeedbackLawTpl<double>& law, double t, const Eigen::Ref<const Eigen::VectorXd>& y) const {
  RhsData data = probeData(*impl_, law, y);
  Eigen::MatrixXd j(impl_->n + 1, impl_->n + 1);
  if (!data.jacobian(t, y, j))
    throw InvalidArgument("closed loop: the feedback law has no analytic Jacobian");
  return j;
}

ClosedLoopSimulator::ClosedLoopSimulator(const DescriptorOcpTpl<double>& ocp,
                                         ClosedLoopOptions options)
    : impl_(std::make_unique<Impl>(ocp, std::move(options))) {}
ClosedLoopSimulator::ClosedLoopSimulator(const GstModelTpl<double>& model,
                                         ClosedLoopOptions options)
    : ClosedLoopSimulator(makeGstOcp(model), std::move(options)) {}
ClosedLoopSimulator::~ClosedLoopSimulator() = default;
ClosedLoopSimulator::ClosedLoopSimulator(ClosedLoopSimulator&&) noexcept = default;
ClosedLoopSimulator& ClosedLoopSimulator::operator=(ClosedLoopSimulator&&) noexcept = default;
const ClosedLoopOptions& ClosedLoopSimulator::options() const { return impl_->options; }
int ClosedLoopSimulator::stateDim() const { return impl_->n; }

ClosedLoopResult ClosedLoopSimulator::simulate(const FeedbackLawTpl<double>& law,
                                               const Eigen::Ref<const Eigen::VectorXd>& x0,
                                               const Disturbance& disturbance,
                                               const Measurement& measurement) const {
  const Impl& m = *impl_;
  requireSize("closed loop: x0", x0, m.n);
  requireAllFinite("closed loop: x0", x0);
  if (m.options.with_obstacle && !m.options.allow_infeasible_start)
    m.penalty->constraints().requireFeasible("closed loop: x0", x0);
  requireLawFits(m, law);
  const auto start = std::chrono::steady_clock::now();
  RhsData data = rhsData(m, law, disturbance, measurement);
  CvodeSession session(m, data, x0);
  ClosedLoopResult result = integrateOnGrid(session, data, m.options, x0);
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Post-processing on the grid (not part of the ODE solve time): applied controls, penetration.
  result.u.resize(m.d.cols(), result.t.size());
  result.max_penetration = -std::numeric_limits<double>::infinity();
  for (Eigen::Index k = 0; k < result.t.size(); ++k) {
    const auto x = result.x.col(k);
    data.control(result.t(k), x);
    result.u.col(k) = data.u;
    result.max_penetration = std::max(result.max_penetration, m.maxConstraint(x));
  }
  result.cost = session.y.map()(m.n);
  result.total_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace kfb
