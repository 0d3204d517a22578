// SPDX-License-Identifier: BSD-3-Clause
// kernelfeedback._core: the compiled part of the Python module (docs/python.md).
#include "bindings.hpp"
#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/version.hpp"

namespace kfb::python {
namespace {

PyObject* newException(py::module_& m, const char* name, PyObject* base, const char* doc) {
  const std::string qualified = std::string("kernelfeedback.") + name;
  PyObject* type = PyErr_NewExceptionWithDoc(qualified.c_str(), doc, base, nullptr);
  if (!type) throw py::error_already_set();
  m.add_object(name, py::handle(type));  // the module owns the reference
  return type;
}

// The library's exceptions as Python's: bad input is a ValueError with the CLI's message (a
// request over the memory limit a MemoryError with the estimate), a
// numerical failure kernelfeedback.NumericalError, an unreadable or malformed file
// kernelfeedback.FileError (an OSError), stopped work kernelfeedback.Interrupted.
void registerExceptions(py::module_& m) {
  setNumericalErrorType(newException(
      m, "NumericalError", PyExc_RuntimeError,
      "A numerical method failed (an open loop that did not converge, a failed integration). "
      "The message has the diagnostics; where a result exists it is the attribute `result`."));
  static PyObject* const file_error =
      newException(m, "FileError", PyExc_OSError,
                   "A file could not be read or written, or its content is malformed.");
  static PyObject* const interrupted =
      newException(m, "Interrupted", PyExc_RuntimeError,
                   "Work stopped on request before it finished; what finished is saved.");
  py::register_exception_translator([](std::exception_ptr error) {
    try {
      if (error) std::rethrow_exception(error);
    } catch (const NumericalError& e) {
      PyErr_SetString(numericalErrorType().ptr(), e.what());
    } catch (const FileError& e) {
      PyErr_SetString(file_error, e.what());
    } catch (const Interrupted& e) {
      PyErr_SetString(interrupted, e.what());
    } catch (const MemoryLimitError& e) {
      PyErr_SetString(PyExc_MemoryError, e.what());
    } catch (const InvalidArgument& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    }
  });
}

}  // namespace
}  // namespace kfb::python

PYBIND11_MODULE(_core, m) {
  namespace kp = kfb::python;
  m.doc() =
      "KernelFeedback: optimal feedback control of the GST benchmark (and any descriptor system) "
      "by kernel surrogates of the value function's gradient. See docs/python.md.";
  m.attr("__version__") = kfb::compiledVersion();
  kp::registerExceptions(m);
  kp::bindModel(m);
  kp::bindLqr(m);
  kp::bindOpenLoop(m);
  kp::bindKernels(m);
  kp::bindFeedback(m);
  kp::bindPipeline(m);
}
