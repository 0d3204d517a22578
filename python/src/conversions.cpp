// SPDX-License-Identifier: BSD-3-Clause
#include <cmath>

#include "bindings.hpp"
#include "kfb/errors.hpp"

namespace kfb::python {

py::object toPython(const nlohmann::json& j) {
  return py::module_::import("json").attr("loads")(j.dump());
}

cli::Config configFromPython(const py::object& config) {
  if (config.is_none()) return cli::Config{};
  if (py::isinstance<py::dict>(config)) {
    const std::string text = py::module_::import("json").attr("dumps")(config).cast<std::string>();
    return cli::parseConfig(text, "<config dict>");
  }
  const py::object path = py::module_::import("os").attr("fspath")(config);
  if (!py::isinstance<py::str>(path))
    throw py::type_error("config: expected None, a dict or a path (str, os.PathLike), got " +
                         py::repr(config).cast<std::string>());
  return cli::loadConfig(path.cast<std::string>());
}

namespace {
PyObject* numerical_error_type = nullptr;  // owned by the module (a module attribute)
}

py::handle numericalErrorType() { return numerical_error_type; }

void setNumericalErrorType(PyObject* type) { numerical_error_type = type; }

void raiseNumericalError(const std::string& message, py::object result) {
  py::object error = py::reinterpret_borrow<py::object>(numerical_error_type)(message);
  error.attr("result") = std::move(result);
  PyErr_SetObject(numerical_error_type, error.ptr());
  throw py::error_already_set();
}

namespace {
void requireFinite(const double* values, Eigen::Index count, const std::string& what) {
  for (Eigen::Index i = 0; i < count; ++i)
    if (!std::isfinite(values[i]))
      throw InvalidArgument(what + ": entry " + std::to_string(i) + " is not finite");
}
}  // namespace

py::array_t<double> mapPoints(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
    Eigen::Index in_dim,
    Eigen::Index out_dim,
    const std::string& what,
    const PointMap& f) {
  const auto dims = x.ndim();
  if (dims != 1 && dims != 2)
    throw InvalidArgument(what + ": expected a point (1-D, " + std::to_string(in_dim) +
                          " entries) or a batch (2-D, one point per row), got " +
                          std::to_string(dims) + " dimensions");
  const Eigen::Index rows = dims == 1 ? 1 : x.shape(0);
  const Eigen::Index cols = dims == 1 ? x.shape(0) : x.shape(1);
  if (cols != in_dim)
    throw InvalidArgument(what + ": a point has " + std::to_string(in_dim) + " entries, got " +
                          std::to_string(cols));
  requireFinite(x.data(), rows * cols, what);
  py::array_t<double> y =
      dims == 1 ? py::array_t<double>(out_dim) : py::array_t<double>({rows, Eigen::Index(out_dim)});
  double* out = y.mutable_data();
  for (Eigen::Index i = 0; i < rows; ++i)
    f(Eigen::Map<const Eigen::VectorXd>(x.data() + i * in_dim, in_dim),
      Eigen::Map<Eigen::VectorXd>(out + i * out_dim, out_dim));
  return y;
}

Eigen::MatrixXd pointRows(const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
                          const std::string& what) {
  if (x.ndim() != 2)
    throw InvalidArgument(what + ": expected a 2-D array (one point per row), got " +
                          std::to_string(x.ndim()) + " dimensions");
  requireFinite(x.data(), x.size(), what);
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
  return Eigen::Map<const RowMajor>(x.data(), x.shape(0), x.shape(1));
}

}  // namespace kfb::python
