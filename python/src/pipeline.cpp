// SPDX-License-Identifier: BSD-3-Clause
// The kfb pipeline's steps from Python: data, train, reproduce (docs/pipeline.md).
#include "pipeline.hpp"
#include "bindings.hpp"
#include "commands.hpp"
#include "progress-line.hpp"

namespace kfb::python {
namespace {

// While one lives, the pipeline's progress goes to a Python callable(label, done, total). An
// exception the callable raises is kept and raised when the step has finished (the step's
// threads cannot be unwound from a callback).
class ProgressForwarding {
 public:
  explicit ProgressForwarding(const py::object& progress) : progress_(progress) {
    if (progress_.is_none()) return;
    cli::ProgressLine::setObserver(
        [this](const std::string& label, long long done, long long total) {
          py::gil_scoped_acquire acquire;
          if (error_) return;
          try {
            progress_(label, done, total);
          } catch (py::error_already_set& e) {
            error_ = std::make_unique<py::error_already_set>(std::move(e));
          }
        });
  }
  ~ProgressForwarding() { cli::ProgressLine::setObserver({}); }
  ProgressForwarding(const ProgressForwarding&) = delete;
  ProgressForwarding& operator=(const ProgressForwarding&) = delete;
  void raiseIfFailed() {
    if (error_) throw std::move(*error_);
  }

 private:
  const py::object& progress_;
  std::unique_ptr<py::error_already_set> error_;
};

cli::PipelineOptions pipelineOptions(const py::object& config, std::string out) {
  cli::PipelineOptions options;
  if (py::isinstance<py::dict>(config))
    options.config_text = py::module_::import("json").attr("dumps")(config).cast<std::string>();
  else if (!config.is_none())
    options.config_path = py::module_::import("os").attr("fspath")(config).cast<std::string>();
  options.out = std::move(out);
  return options;
}

// Runs a step with the GIL released, its progress forwarded; its JSON summary as a dict, or a
// NumericalError (with the summary as `result`) if the step failed numerically.
py::object runStep(const std::function<nlohmann::json()>& step, const py::object& progress) {
  ProgressForwarding forwarding(progress);
  nlohmann::json summary;
  {
    py::gil_scoped_release release;
    summary = step();
  }
  forwarding.raiseIfFailed();
  py::object result = toPython(summary);
  if (summary.contains(cli::kFailureKey))
    raiseNumericalError(summary[cli::kFailureKey].get<std::string>(), result);
  return result;
}

}  // namespace

void bindPipeline(py::module_& m) {
  m.def(
      "data",
      [](const py::object& config, const std::string& out, bool force, bool allow_failures,
         bool keep_parts, const py::object& progress) {
        cli::PipelineOptions options = pipelineOptions(config, out);
        options.force = force;
        options.allow_failures = allow_failures;
        options.keep_parts = keep_parts;
        return runStep([&] { return cli::runData(options); }, progress);
      },
      py::arg("config") = py::none(), py::arg("out") = "results/data", py::kw_only(),
      py::arg("force") = false, py::arg("allow_failures") = false, py::arg("keep_parts") = false,
      py::arg("progress") = py::none(), R"doc(
`kfb data`: the training data of a config (None, a dict or a path) into `out` — the LQR stage's
superposed trajectories and the obstacle stage's open-loop solves — cached by the config's key
and resumable (docs/pipeline.md). Returns the JSON summary as a dict. Failed solves raise
kernelfeedback.NumericalError (its `result` is the summary) unless allow_failures.
progress: callable(label: str, done: int, total: int).)doc");
  m.def(
      "train",
      [](const py::object& config, const std::string& data_dir, const std::string& out,
         bool allow_failures, const py::object& progress) {
        cli::PipelineOptions options = pipelineOptions(config, out);
        options.data_dir = data_dir;
        options.allow_failures = allow_failures;
        return runStep([&] { return cli::runTrain(options); }, progress);
      },
      py::arg("config") = py::none(), py::arg("data_dir") = "results/data",
      py::arg("out") = "results/surrogate.kfbs", py::kw_only(), py::arg("allow_failures") = false,
      py::arg("progress") = py::none(), R"doc(
`kfb train`: the two-stage surrogate (linear, then linear x Gaussian with gamma by
cross-validation) of the data in data_dir, written to `out` (.kfbs; Surrogate.load reads it).
Returns the JSON summary as a dict.)doc");
  m.def(
      "reproduce",
      [](const py::object& config, const std::string& out, bool force, bool allow_failures,
         const py::object& progress) {
        cli::PipelineOptions options = pipelineOptions(config, out);
        options.force = force;
        options.allow_failures = allow_failures;
        return runStep([&] { return cli::runReproduce(options); }, progress);
      },
      py::arg("config") = py::none(), py::arg("out") = "results", py::kw_only(),
      py::arg("force") = false, py::arg("allow_failures") = false, py::arg("progress") = py::none(),
      R"doc(
`kfb reproduce`: data, training and the online tests (Table 1, Figures 2-3, the coverage
summary) into `out`, with out/report.md. Returns the JSON summary as a dict; a failed Table 1
row is a result (its `success` is False), not an exception.)doc");
}

}  // namespace kfb::python
