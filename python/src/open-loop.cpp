// SPDX-License-Identifier: BSD-3-Clause
// kernelfeedback.open_loop: the penalised PMP boundary-value problem of one start.
#include "bindings.hpp"
#include "commands.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "resource-check.hpp"

namespace kfb::python {
namespace {

using Result = OpenLoopResultTpl<double>;
using Attempt = OpenLoopAttemptTpl<double>;

Eigen::VectorXd startOf(const Model& model, const Eigen::VectorXd& x0, const char* what) {
  if (x0.size() != model.plant.ocp.stateDim())
    throw InvalidArgument(std::string("open_loop: ") + what + " has " + std::to_string(x0.size()) +
                          " entries, the model's state " +
                          std::to_string(model.plant.ocp.stateDim()));
  return x0;
}

std::shared_ptr<Result> solve(const SharedModel& model,
                              const Eigen::VectorXd& x0,
                              double tol,
                              int order,
                              bool with_obstacle,
                              int max_nodes,
                              const std::vector<Eigen::VectorXd>& anchors,
                              bool all_strategies) {
  const OpenLoopOptionsTpl<double> options =
      cli::openLoopSettings(tol, order, with_obstacle, max_nodes, all_strategies);
  cli::Workload work;
  work.open_loop = true;
  work.order = order;
  cli::checkResources(model->config, work);
  const Eigen::VectorXd x = startOf(*model, x0, "x0");
  std::vector<Eigen::VectorXd> extra;
  for (const auto& a : anchors) extra.push_back(startOf(*model, a, "an anchor"));
  const std::vector<Eigen::VectorXd> starts =
      cli::homotopyAnchors(model->plant, x, std::move(extra));
  auto result = [&] {
    py::gil_scoped_release release;
    const OpenLoopSolverTpl<double> solver(model->plant.ocp, options);
    return std::make_shared<Result>(solver.solve(x, starts));
  }();
  if (!result->converged())
    raiseNumericalError("open_loop: the solve did not converge (" +
                            std::string(toString(result->status)) + "): " + result->message,
                        py::cast(result));
  return result;
}

}  // namespace

void bindOpenLoop(py::module_& m) {
  py::class_<Attempt>(m, "OpenLoopAttempt",
                      "One strategy the solver tried (a local optimum if converged).")
      .def_readonly("strategy", &Attempt::strategy)
      .def_property_readonly("status", [](const Attempt& a) { return toString(a.status); })
      .def_readonly("message", &Attempt::message)
      .def_readonly("cost", &Attempt::cost)
      .def_readonly("max_penetration", &Attempt::max_penetration)
      .def_readonly("factorizations", &Attempt::factorizations)
      .def_readonly("seconds", &Attempt::seconds)
      .def_readonly("x", &Attempt::x)
      .def_readonly("p", &Attempt::p)
      .def_readonly("u", &Attempt::u)
      .def_property_readonly("converged", &Attempt::converged);

  py::class_<Result, std::shared_ptr<Result>>(m, "OpenLoopResult", R"doc(
An optimal open loop on the equidistant grid t (K points): x and p (= grad v along it) are
N x K, u is m x K, as scipy's solve_bvp and solve_ivp lay out trajectories.)doc")
      .def_readonly("t", &Result::t, "The grid 0, 0.01, ..., T (K points).")
      .def_readonly("x", &Result::x, "States, N x K.")
      .def_readonly("p", &Result::p, "Costates p = grad_x v, N x K.")
      .def_readonly("u", &Result::u, "Controls, m x K.")
      .def_readonly("cost", &Result::cost, "J = integral of the penalised running cost.")
      .def_readonly("max_penetration", &Result::max_penetration,
                    "max of C_i over grid, mesh and nodes (<= 0: never inside the obstacle).")
      .def_property_readonly("converged", &Result::converged)
      .def_property_readonly("status", [](const Result& r) { return toString(r.status); })
      .def_readonly("message", &Result::message, "Why the solve failed (empty if it converged).")
      .def_property_readonly("mesh_nodes", [](const Result& r) { return r.bvp.numNodes(); })
      .def_property_readonly("max_error_estimate",
                             [](const Result& r) { return r.bvp.max_error_estimate; })
      .def_readonly("continuation_betas", &Result::betas)
      .def_readonly("rejected_steps", &Result::rejected_steps)
      .def_readonly("newton_iterations", &Result::newton_iterations)
      .def_readonly("factorizations", &Result::factorizations)
      .def_readonly("strategy", &Result::strategy)
      .def_readonly("attempts", &Result::attempts)
      .def_readonly("seconds", &Result::seconds)
      .def("__repr__", [](const Result& r) {
        return "<kernelfeedback.OpenLoopResult " + std::string(toString(r.status)) + ", cost " +
               std::to_string(r.cost) + ", " + std::to_string(r.bvp.numNodes()) + " mesh nodes>";
      });

  m.def("open_loop", &solve, py::arg("model"), py::arg("x0"), py::kw_only(), py::arg("tol") = 1e-6,
        py::arg("order") = 4, py::arg("with_obstacle") = true, py::arg("max_nodes") = 0,
        py::arg("anchors") = std::vector<Eigen::VectorXd>{}, py::arg("all_strategies") = false,
        R"doc(
The optimal open loop from x0: the penalised PMP two-point BVP by Lobatto IIIA collocation with
beta continuation, and where that stalls a start homotopy from the same configuration at rest
and then from `anchors` (docs/math/bvp-collocation.md); what `kfb open-loop` runs.

  x0             start state (N entries; e.g. model.start_state(8, 4))
  tol            collocation relative tolerance, in (0, 1)
  order          4 (3-stage Lobatto IIIA) or 6 (4-stage)
  with_obstacle  False: the LQ problem without the penalty
  max_nodes      collocation mesh cap (0: the solver's default, 5000)
  anchors        further start states the homotopy may start from
  all_strategies try every strategy and keep the cheapest optimum (result.attempts)

Releases the GIL. A solve that does not converge raises kernelfeedback.NumericalError, whose
`result` attribute holds the failed OpenLoopResult (status, message, attempts).)doc");
}

}  // namespace kfb::python
