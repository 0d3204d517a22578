// SPDX-License-Identifier: BSD-3-Clause
// kernelfeedback.Model: the GST benchmark of a config, or an imported descriptor system.
#include "bindings.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/errors.hpp"
#include "resource-check.hpp"

namespace kfb::python {
namespace {

SharedModel modelOf(cli::Config config) {
  cli::Plant plant = cli::loadPlant(config);
  return std::make_shared<Model>(Model{std::move(config), std::move(plant)});
}

Eigen::VectorXd startState(const Model& model, double dx, double dy, double vx, double vy) {
  const auto& shorthand = model.plant.requireShorthand("start_state(dx, dy, vx, vy)");
  return shorthand.apply(StartSpec{dx, dy, vx, vy}, model.plant.ocp.stateDim());
}

}  // namespace

void bindModel(py::module_& m) {
  py::class_<Model, SharedModel>(m, "Model", R"doc(
The descriptor optimal control problem E x' = A x + D u, cost x'Qx + u'Ru (+ the obstacle's
penalty) over [0, T]: the GST benchmark of a config (GstModel) or an imported system
(import_model). With `reduction.enabled` in the config the matrices are the reduced model's;
closed loops then run on the full-order plant (docs/math/model-reduction.md).)doc")
      .def_property_readonly(
          "state_dim", [](const Model& model) { return model.plant.ocp.stateDim(); },
          "N, the number of states (of the reduced model, if reduced).")
      .def_property_readonly(
          "control_dim", [](const Model& model) { return model.plant.ocp.controlDim(); },
          "m, the number of controls (2 for the GST: the gripper's forces).")
      .def_property_readonly(
          "horizon", [](const Model& model) { return model.plant.ocp.horizon(); },
          "T, the optimal-control horizon.")
      .def_property_readonly(
          "E", [](const Model& model) { return model.plant.ocp.E(); },
          "E (N x N), a scipy.sparse.csc_matrix.")
      .def_property_readonly(
          "A", [](const Model& model) { return model.plant.ocp.A(); },
          "A (N x N), a scipy.sparse.csc_matrix.")
      .def_property_readonly(
          "D", [](const Model& model) { return model.plant.ocp.D(); },
          "D (N x m), a scipy.sparse.csc_matrix.")
      .def_property_readonly(
          "Q", [](const Model& model) { return model.plant.ocp.Q(); },
          "Q (N x N), a scipy.sparse.csc_matrix.")
      .def_property_readonly(
          "R", [](const Model& model) { return model.plant.ocp.R(); }, "R (m x m), an array.")
      .def_property_readonly(
          "has_obstacle", [](const Model& model) { return model.plant.ocp.hasConstraints(); },
          "Whether the problem has state constraints (the GST: the ball).")
      .def_property_readonly(
          "source", [](const Model& model) { return model.plant.source; },
          "'the GST model' or \"matrix_market 'DIR'\".")
      .def_property_readonly(
          "config", [](const Model& model) { return toPython(cli::toJson(model.config)); },
          "The full config (every key, defaults filled in) as a dict.")
      .def_property_readonly(
          "reduction", [](const Model& model) { return toPython(model.plant.reductionJson()); },
          "The reduction's description (method, modes, N, error indicators) or 'none'.")
      .def("start_state", &startState, py::arg("dx"), py::arg("dy"), py::arg("vx") = 0.0,
           py::arg("vy") = 0.0, R"doc(
The start state of the shorthand [dx dy vx vy]: for the GST a rigid translation of the body
and gripper by (dx, dy) with velocity (vx, vy) (docs/benchmark.md section 5).
Raises ValueError if the model has no shorthand.)doc")
      .def(
          "max_constraint",
          [](const Model& model, const Eigen::VectorXd& x) {
            const auto& ocp = model.plant.ocp;
            if (!ocp.hasConstraints())
              throw InvalidArgument("max_constraint: the model has no constraints");
            if (x.size() != ocp.stateDim())
              throw InvalidArgument("max_constraint: x has " + std::to_string(x.size()) +
                                    " entries, the model " + std::to_string(ocp.stateDim()));
            return ocp.constraints().maxConstraint(x);
          },
          py::arg("x"), "max_i C_i(x): > 0 means a watched node is inside the obstacle.")
      .def(
          "export",
          [](const Model& model, const std::string& directory) {
            if (!model.plant.isGst() || model.plant.reduction)
              throw InvalidArgument("export: only the GST model without a reduction is exported (" +
                                    model.plant.source + ")");
            cli::exportGstPlant(cli::assembleModel(model.config), directory);
          },
          py::arg("directory"), R"doc(
Writes the problem as `kfb model --export` does: E, A, D, Q, R as Matrix Market files, the
watched nodes as obstacle.csv, the scalars as problem.json (what import_model and other tools,
e.g. benchmarks/scipy/solve-bvp-compare.py, read).)doc")
      .def("__repr__", [](const Model& model) {
        return "<kernelfeedback.Model " + model.plant.source +
               ", N = " + std::to_string(model.plant.ocp.stateDim()) + ">";
      });

  m.def(
      "GstModel", [](const py::object& config) { return modelOf(configFromPython(config)); },
      py::arg("config") = py::none(), R"doc(
The GST benchmark (docs/benchmark.md) of a config: None for the defaults, a dict of config keys
(docs/config.md) or the path of a JSON config file. Bad keys or values raise ValueError with the
kfb CLI's message; an unreadable file raises kernelfeedback.FileError.

    >>> m = GstModel({"mesh": {"nx": 6, "ny": 4}})
    >>> m.state_dim
    116)doc");
  m.def(
      "import_model",
      [](const std::string& directory) {
        cli::Config config;
        config.model.matrix_market = directory;
        return modelOf(std::move(config));
      },
      py::arg("directory"), R"doc(
A descriptor system from a directory of Matrix Market files, in the layout `kfb model --export`
writes (E.mtx, A.mtx, D.mtx, Q.mtx, R.mtx, problem.json, optional obstacle.csv; docs/config.md).)doc");
}

}  // namespace kfb::python
