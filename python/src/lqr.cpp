// SPDX-License-Identifier: BSD-3-Clause
// kernelfeedback.lqr: the obstacle-free problem's Riccati solution, value and control.
#include "kfb/ocp/lqr.hpp"
#include "bindings.hpp"

namespace kfb::python {
namespace {

using Lqr = LqrTpl<double>;
using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;

// v(x) of one point (a float) or of a batch (one value per row).
py::object values(const Lqr& lqr, const Points& x) {
  py::array_t<double> v = mapPoints(x, lqr.stateDim(), 1, "Lqr.value: x",
                                    [&](const Eigen::Ref<const Eigen::VectorXd>& xi,
                                        Eigen::Ref<Eigen::VectorXd> vi) { vi[0] = lqr.value(xi); });
  if (x.ndim() == 1) return py::float_(v.at(0));
  return v.attr("reshape")(x.shape(0));
}

}  // namespace

void bindLqr(py::module_& m) {
  py::class_<Lqr, std::shared_ptr<Lqr>>(m, "Lqr", R"doc(
The linear-quadratic regulator of a model without its obstacle (docs/math/lqr.md): with
At = E^-1 A and Bt = E^-1 D, P solves At'P + P At - P Bt R^-1 Bt' P + Q = 0; the value is
v(x) = x'Px, its gradient 2Px, the optimal control u = -K x with K = R^-1 Bt' P.
Points are 1-D arrays of N entries, batches 2-D with one point per row.)doc")
      .def_property_readonly("P", &Lqr::p, "P (N x N): v(x) = x' P x.")
      .def_property_readonly("gain", &Lqr::gain, "K (m x N): u = -K x.")
      .def_property_readonly("a_tilde", &Lqr::aTilde, "E^-1 A (N x N).")
      .def_property_readonly("b_tilde", &Lqr::bTilde, "E^-1 D (N x m).")
      .def_property_readonly(
          "riccati_residual", [](const Lqr& l) { return l.solution().relative_residual; },
          "The CARE's relative residual.")
      .def_property_readonly(
          "spectral_abscissa", [](const Lqr& l) { return l.solution().spectral_abscissa; },
          "max Re of the closed loop's eigenvalues (< 0: stable).")
      .def("value", &values, py::arg("x"), "v(x) of a point (a float) or of a batch (an array).")
      .def(
          "value_gradient",
          [](const Lqr& lqr, const Points& x) {
            return mapPoints(x, lqr.stateDim(), lqr.stateDim(), "Lqr.value_gradient: x",
                             [&](const Eigen::Ref<const Eigen::VectorXd>& xi,
                                 Eigen::Ref<Eigen::VectorXd> g) { g = lqr.valueGradient(xi); });
          },
          py::arg("x"), "grad v(x) of a point or of a batch (one gradient per row).")
      .def(
          "control",
          [](const Lqr& lqr, const Points& x) {
            return mapPoints(
                x, lqr.stateDim(), lqr.gain().rows(), "Lqr.control: x",
                [&](const Eigen::Ref<const Eigen::VectorXd>& xi, Eigen::Ref<Eigen::VectorXd> u) {
                  u.noalias() = -lqr.gain() * xi;
                });
          },
          py::arg("x"), "u(x) = -K x of a point or of a batch (one control per row).");

  m.def(
      "lqr",
      [](const SharedModel& model) {
        py::gil_scoped_release release;
        return std::make_shared<Lqr>(model->plant.ocp);
      },
      py::arg("model"), R"doc(
The LQR of the model without its obstacle (dense: O(N^3) time, O(N^2) memory). Releases the
GIL. Raises kernelfeedback.NumericalError if the Riccati solve fails.

    >>> m = GstModel()
    >>> lqr(m).value(m.start_state(8, 4))   # 1163.78... (docs/benchmark.md)
)doc");
}

}  // namespace kfb::python
