// SPDX-License-Identifier: BSD-3-Clause
// What the binding units of the Python module share: the registration functions, one per part
// of the API, and the conversions between the library's types and Python's.
#ifndef KFB_PYTHON_BINDINGS_HPP_
#define KFB_PYTHON_BINDINGS_HPP_

#include <functional>
#include <memory>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <nlohmann/json.hpp>

#include "config.hpp"
#include "plant.hpp"

namespace kfb::python {

namespace py = pybind11;

/// A model as Python holds it: the config it came from and the problem of that config.
struct Model {
  cli::Config config;
  cli::Plant plant;
};
using SharedModel = std::shared_ptr<Model>;

void bindModel(py::module_& m);
void bindLqr(py::module_& m);
void bindOpenLoop(py::module_& m);
void bindKernels(py::module_& m);
void bindFeedback(py::module_& m);
void bindPipeline(py::module_& m);

/// JSON as Python's json module reads it (dicts, lists, numbers, strings, None).
py::object toPython(const nlohmann::json& j);
/// A config given from Python: None (the defaults), a dict (as JSON) or a path (str, PathLike).
/// \throws InvalidArgument or FileError with the messages of the kfb CLI
cli::Config configFromPython(const py::object& config);

/// kernelfeedback.NumericalError, registered by the module.
py::handle numericalErrorType();
/// Called once by the module with the type it created (and keeps as an attribute).
void setNumericalErrorType(PyObject* type);
/// Raises kernelfeedback.NumericalError(message) with the attribute `result` (the failed
/// result, for its diagnostics).
[[noreturn]] void raiseNumericalError(const std::string& message, py::object result);

/// One point (1-D array of `in_dim`) or a batch (2-D, one point per row) through `f`, which
/// maps a point to `out_dim` values: returns a 1-D or a 2-D array alike. Rows of a C-contiguous
/// batch are read and written in place (no copies).
/// \throws InvalidArgument naming `what` if the shape does not fit or a value is not finite
using PointMap =
    std::function<void(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> y)>;
py::array_t<double> mapPoints(
    const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
    Eigen::Index in_dim,
    Eigen::Index out_dim,
    const std::string& what,
    const PointMap& f);

/// A batch of points, one per row, as the C++ API takes it (N × d, column major).
/// \throws InvalidArgument naming `what` for a shape that is not 2-D or a non-finite value
Eigen::MatrixXd pointRows(const py::array_t<double, py::array::c_style | py::array::forcecast>& x,
                          const std::string& what);

}  // namespace kfb::python

#endif  // KFB_PYTHON_BINDINGS_HPP_
