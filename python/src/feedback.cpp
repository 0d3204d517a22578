// SPDX-License-Identifier: BSD-3-Clause
// Feedback laws and closed loops: kernelfeedback.FeedbackLaw (SurrogateLaw, LqrLaw,
// FunctionLaw), closed_loop and replanning_closed_loop.
#include <chrono>

#include "bindings.hpp"
#include "closed-loop-command.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/function-feedback-law.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/ocp/lqr.hpp"
#include "replanning.hpp"
#include "surrogate.hpp"

namespace kfb::python {
namespace {

using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A feedback law as Python holds it, with one workspace for the calls from Python (they hold
// the GIL, so they never run at once).
struct Law {
  explicit Law(std::shared_ptr<const FeedbackLawTpl<double>> l)
      : law(std::move(l)), workspace(law->makeWorkspace()) {}
  std::shared_ptr<const FeedbackLawTpl<double>> law;
  mutable FeedbackWorkspaceTpl<double> workspace;
};

std::shared_ptr<Law> surrogateLaw(const Surrogate& surrogate, const Model& model) {
  if (!surrogate.coordinates.empty())
    model.plant.requireSurrogateOf(surrogate.coordinates, "the surrogate");
  return std::make_shared<Law>(
      std::make_shared<SurrogateFeedbackLawTpl<double>>(surrogate.surrogate, model.plant.ocp));
}

// A Python callable u = f(x) as a law: every evaluation takes the GIL.
std::shared_ptr<Law> functionLaw(py::function f, Eigen::Index state_dim, Eigen::Index control_dim) {
  auto function = std::make_shared<py::function>(std::move(f));
  auto call = [function, control_dim](const Eigen::Ref<const Eigen::VectorXd>& x,
                                      Eigen::Ref<Eigen::VectorXd> u) {
    py::gil_scoped_acquire acquire;
    const Eigen::VectorXd xs = x;
    const auto value = (*function)(xs).cast<Eigen::VectorXd>();
    if (value.size() != control_dim)
      throw InvalidArgument("FunctionLaw: the function returned " + std::to_string(value.size()) +
                            " controls, expected " + std::to_string(control_dim));
    u = value;
  };
  // The callable is released under the GIL whenever the law goes (the law may be destroyed on
  // any thread that drops the last reference, but Python only drops it holding the GIL).
  return std::make_shared<Law>(
      std::make_shared<FunctionFeedbackLawTpl<double>>(state_dim, control_dim, std::move(call)));
}

std::shared_ptr<Law> lawOf(const py::object& law, const Model& model) {
  if (py::isinstance<Law>(law)) return law.cast<std::shared_ptr<Law>>();
  if (!PyCallable_Check(law.ptr()))
    throw py::type_error("law: expected a FeedbackLaw or a callable u = law(x), got " +
                         py::repr(law).cast<std::string>());
  return functionLaw(law.cast<py::function>(), model.plant.ocp.stateDim(),
                     model.plant.ocp.controlDim());
}

Disturbance disturbanceOf(const py::object& disturbance, Eigen::Index n) {
  if (disturbance.is_none()) return {};
  auto function = std::make_shared<py::function>(disturbance.cast<py::function>());
  return [function, n](double t, Eigen::Ref<Eigen::VectorXd> d) {
    py::gil_scoped_acquire acquire;
    const auto value = (*function)(t).cast<Eigen::VectorXd>();
    if (value.size() != n)
      throw InvalidArgument("disturbance: returned " + std::to_string(value.size()) +
                            " entries, expected the plant's state dimension " + std::to_string(n));
    d = value;
  };
}

struct ClosedLoopSettings {
  std::optional<double> horizon;
  double output_step, rtol, atol;
  long max_steps;
  std::string method, newton_solver;
  bool with_obstacle;
};

ClosedLoopResult closedLoop(const SharedModel& model,
                            const py::object& law_object,
                            const Eigen::VectorXd& x0,
                            const ClosedLoopSettings& settings,
                            const py::object& disturbance) {
  const cli::Plant& plant = model->plant;
  const std::shared_ptr<Law> law = lawOf(law_object, *model);
  if (x0.size() != plant.ocp.stateDim())
    throw InvalidArgument("closed_loop: x0 has " + std::to_string(x0.size()) +
                          " entries, the model's state " + std::to_string(plant.ocp.stateDim()));
  ClosedLoopOptions options;
  options.horizon = settings.horizon.value_or(plant.ocp.horizon());
  options.output_step = settings.output_step;
  options.rel_tol = settings.rtol;
  options.abs_tol = settings.atol;
  options.max_steps = settings.max_steps;
  options.method = cli::closedLoopMethod(settings.method, "method");
  options.newton_solver = cli::newtonSolver(settings.newton_solver, "newton_solver");
  options.with_obstacle = settings.with_obstacle;
  options.validate();
  const auto& ocp = plant.closedLoopOcp();
  const Eigen::VectorXd start = plant.reduction ? Eigen::VectorXd(plant.lift(x0)) : x0;
  const Disturbance d = disturbanceOf(disturbance, ocp.stateDim());
  py::gil_scoped_release release;
  const cli::ClosedLoopLaw acting(plant, *law->law);
  return ClosedLoopSimulator(ocp, options).simulate(*acting, start, d);
}

struct ReplanningSettings {
  std::optional<double> threshold, look_ahead, check_step, near_obstacle_level, deviation;
  std::optional<int> max_replans;
  std::optional<bool> warm_start;
};

// The surrogate law that replans where its data end (kfb closed-loop --replan), with the model
// config's coverage.replanning settings unless given.
ReplannedLoop replanningClosedLoop(const SharedModel& model,
                                   const Surrogate& surrogate,
                                   const Eigen::VectorXd& x0,
                                   const ReplanningSettings& settings,
                                   const py::object& disturbance) {
  if (!surrogate.coordinates.empty())
    model->plant.requireSurrogateOf(surrogate.coordinates, "the surrogate");
  if (x0.size() != model->plant.ocp.stateDim())
    throw InvalidArgument("replanning_closed_loop: x0 has " + std::to_string(x0.size()) +
                          " entries, the model's state " +
                          std::to_string(model->plant.ocp.stateDim()));
  cli::Config config = model->config;
  ReplanningOptions& o = config.coverage.replanning;
  o.threshold = settings.threshold.value_or(o.threshold);
  o.look_ahead = settings.look_ahead.value_or(o.look_ahead);
  o.check_step = settings.check_step.value_or(o.check_step);
  o.near_obstacle_level = settings.near_obstacle_level.value_or(o.near_obstacle_level);
  o.deviation = settings.deviation.value_or(o.deviation);
  o.max_replans = settings.max_replans.value_or(o.max_replans);
  o.warm_start = settings.warm_start.value_or(o.warm_start);
  const SurrogateFeedbackLawTpl<double> law(surrogate.surrogate, model->plant.ocp);
  const cli::PlantReplanning replanning(config, model->plant, law);
  // With a reduction the loop runs on the full-order plant: its start and its disturbance.
  const Eigen::VectorXd start = model->plant.lift(x0);
  const Disturbance d = disturbanceOf(disturbance, start.size());
  py::gil_scoped_release release;
  return replanning.simulate(start, d);
}

void bindLaws(py::module_& m) {
  py::class_<Law, std::shared_ptr<Law>>(m, "FeedbackLaw", R"doc(
A feedback law u = law(x) of a model's state. Call it on a point (1-D, N entries) or on a batch
(2-D, one state per row); a single call costs about a microsecond more than in C++
(docs/python.md).)doc")
      .def_property_readonly("state_dim", [](const Law& l) { return l.law->stateDim(); })
      .def_property_readonly("control_dim", [](const Law& l) { return l.law->controlDim(); })
      .def(
          "__call__",
          [](const Law& l, const Points& x) {
            return mapPoints(
                x, l.law->stateDim(), l.law->controlDim(), "FeedbackLaw: x",
                [&](const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> u) {
                  l.law->evaluate(xi, u, l.workspace);
                });
          },
          py::arg("x"))
      .def(
          "jacobian",
          [](const Law& l, const Eigen::VectorXd& x) {
            if (!l.law->hasJacobian()) throw InvalidArgument("jacobian: this law has none");
            if (x.size() != l.law->stateDim())
              throw InvalidArgument("jacobian: x has " + std::to_string(x.size()) +
                                    " entries, expected " + std::to_string(l.law->stateDim()));
            Eigen::MatrixXd j(l.law->controlDim(), l.law->stateDim());
            l.law->jacobian(x, j, l.workspace);
            return j;
          },
          py::arg("x"), "du/dx at x (m x N).")
      .def(
          "seconds_per_call_in_cpp",
          [](const Law& l, const Eigen::VectorXd& x, long repeats) {
            if (x.size() != l.law->stateDim() || repeats < 1)
              throw InvalidArgument(
                  "seconds_per_call_in_cpp: x of the law's state and repeats >= 1");
            Eigen::VectorXd u(l.law->controlDim());
            const auto start = std::chrono::steady_clock::now();
            for (long i = 0; i < repeats; ++i) l.law->evaluate(x, u, l.workspace);
            const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
            return elapsed.count() / double(repeats);
          },
          py::arg("x"), py::arg("repeats") = 100000, R"doc(
The time of one evaluation timed by a loop in C++ (the same evaluation as law(x), without
Python): what the call overhead through Python is measured against (benchmarks/python).)doc");

  m.def("SurrogateLaw", &surrogateLaw, py::arg("surrogate"), py::arg("model"), R"doc(
The surrogate feedback law u = -1/2 R^-1 D' E^-T s(x) of a value-gradient surrogate s of the
model's state (paper eq. 7), with E's transpose solve folded into the surrogate's coefficients:
one evaluation costs the kernel sums only.)doc");
  m.def(
      "LqrLaw",
      [](const LqrTpl<double>& lqr) {
        return std::make_shared<Law>(std::make_shared<LqrFeedbackLawTpl<double>>(lqr));
      },
      py::arg("lqr"), "The LQR law u = -K x of an Lqr (optimal without the obstacle).");
  m.def("FunctionLaw", &functionLaw, py::arg("function"), py::arg("state_dim"),
        py::arg("control_dim"), R"doc(
A Python callable u = function(x) as a law. Slow: every evaluation takes the GIL and goes through
the interpreter (tens of microseconds); use it for prototypes.)doc");
}

void bindClosedLoop(py::module_& m) {
  py::class_<ClosedLoopResult>(m, "ClosedLoopResult", R"doc(
A closed loop on the grid t (K points): x is N x K (the full-order plant's state, if the model
is reduced), u is m x K.)doc")
      .def_readonly("t", &ClosedLoopResult::t)
      .def_readonly("x", &ClosedLoopResult::x)
      .def_readonly("u", &ClosedLoopResult::u)
      .def_readonly("cost", &ClosedLoopResult::cost, "J = integral of the penalised running cost.")
      .def_readonly("max_penetration", &ClosedLoopResult::max_penetration,
                    "max of C_i over grid and nodes (<= 0: no contact).")
      .def_readonly("steps", &ClosedLoopResult::steps)
      .def_readonly("rhs_evaluations", &ClosedLoopResult::rhs_evaluations)
      .def_readonly("jacobian_evaluations", &ClosedLoopResult::jacobian_evaluations)
      .def_readonly("nonlinear_iterations", &ClosedLoopResult::nonlinear_iterations)
      .def_readonly("linear_iterations", &ClosedLoopResult::linear_iterations)
      .def_readonly("seconds", &ClosedLoopResult::seconds, "Wall time of the ODE solve.")
      .def_readonly("total_seconds", &ClosedLoopResult::total_seconds);

  m.def(
      "closed_loop",
      [](const SharedModel& model, const py::object& law, const Eigen::VectorXd& x0,
         std::optional<double> horizon, double output_step, double rtol, double atol,
         long max_steps, const std::string& method, const std::string& newton_solver,
         bool with_obstacle, const py::object& disturbance) {
        return closedLoop(
            model, law, x0,
            {horizon, output_step, rtol, atol, max_steps, method, newton_solver, with_obstacle},
            disturbance);
      },
      py::arg("model"), py::arg("law"), py::arg("x0"), py::kw_only(),
      py::arg("horizon") = py::none(), py::arg("output_step") = 0.01, py::arg("rtol") = 1e-6,
      py::arg("atol") = 1e-8, py::arg("max_steps") = 100000, py::arg("method") = "bdf",
      py::arg("newton_solver") = "auto", py::arg("with_obstacle") = true,
      py::arg("disturbance") = py::none(), R"doc(
The closed loop E x' = A x + D law(x) (+ disturbance(t)) from x0 over [0, horizon] (default: the
model's T), integrated by SUNDIALS CVODE (`kfb closed-loop`; docs/math/feedback.md).

  law            a FeedbackLaw, or a Python callable u = law(x) (slow, see FunctionLaw)
  x0             start state in the model's coordinates (lifted to the full-order plant if
                 the model is reduced: the loop always runs on the full-order model)
  method         'bdf' or 'adams'; newton_solver: 'auto', 'dense' or 'krylov'
  with_obstacle  False: the cost without the penalty
  disturbance    callable d = disturbance(t) with N entries added to the right-hand side (a
                 force w on the gripper is D @ w)

Releases the GIL (Python callables take it back). CVODE failures raise
kernelfeedback.NumericalError.)doc");

  py::class_<ReplannedLoop>(m, "ReplannedLoop", R"doc(
A loop of the replanning law: `loop` (a ClosedLoopResult on [0, T]); `replanned_at`, the time the
open-loop plan took over (NaN: never); `trigger_power`, the largest predicted relative power near
the obstacle at that check (or over the loop); `replans`, the online solves; `plan_converged` and
`plan_status` of the last one ('' without a solve); `plan_seconds`, their wall time;
`warm_replans`, the replans that converged from the last plan's remainder.)doc")
      .def_readonly("loop", &ReplannedLoop::loop)
      .def_readonly("replanned_at", &ReplannedLoop::replanned_at)
      .def_readonly("trigger_power", &ReplannedLoop::trigger_power)
      .def_readonly("replans", &ReplannedLoop::replans)
      .def_readonly("plan_converged", &ReplannedLoop::plan_converged)
      .def_readonly("plan_status", &ReplannedLoop::plan_status)
      .def_readonly("plan_seconds", &ReplannedLoop::plan_seconds)
      .def_readonly("warm_replans", &ReplannedLoop::warm_replans);

  m.def(
      "replanning_closed_loop",
      [](const SharedModel& model, const Surrogate& surrogate, const Eigen::VectorXd& x0,
         std::optional<double> threshold, std::optional<double> look_ahead,
         std::optional<double> check_step, std::optional<double> near_obstacle_level,
         std::optional<double> deviation, std::optional<int> max_replans,
         std::optional<bool> warm_start, const py::object& disturbance) {
        return replanningClosedLoop(model, surrogate, x0,
                                    {threshold, look_ahead, check_step, near_obstacle_level,
                                     deviation, max_replans, warm_start},
                                    disturbance);
      },
      py::arg("model"), py::arg("surrogate"), py::arg("x0"), py::kw_only(),
      py::arg("threshold") = py::none(), py::arg("look_ahead") = py::none(),
      py::arg("check_step") = py::none(), py::arg("near_obstacle_level") = py::none(),
      py::arg("deviation") = py::none(), py::arg("max_replans") = py::none(),
      py::arg("warm_start") = py::none(), py::arg("disturbance") = py::none(), R"doc(
The closed loop of the surrogate's law that replans where its data end (`kfb closed-loop
--replan`; docs/coverage.md, "Acting on P: replanning"): every check_step it predicts its own
loop look_ahead ahead; when a predicted state near the obstacle has relative power P/sqrt(k) >=
threshold, it solves the open-loop problem from the current state and tracks that plan, and
replans when the state leaves the plan by more than deviation (relative; at most max_replans
solves; deviation 0: at every check, a receding-horizon controller), each replan warm-started
by the last plan's remainder unless warm_start is False. disturbance: as for closed_loop (the loop then runs check by check). Settings default to
the model config's coverage.replanning. Not for a reduced model. Releases the GIL.)doc");
}

}  // namespace

void bindFeedback(py::module_& m) {
  bindLaws(m);
  bindClosedLoop(m);
}

}  // namespace kfb::python
