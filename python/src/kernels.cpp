// SPDX-License-Identifier: BSD-3-Clause
// Kernels, VKOGA and multi-stage surrogates: kernelfeedback.Kernel, Surrogate, fit, Trainer,
// cross_validate_gamma.
#include "bindings.hpp"
#include "kfb/data/sample-set-file.hpp"
#include "kfb/kernels/gamma-cross-validation.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "surrogate.hpp"

namespace kfb::python {
namespace {

using Kernel = KernelTpl<double>;
using Expansion = KernelExpansionTpl<double>;
using Trainer = MultiStageTrainerTpl<double>;
using StageSpec = StageSpecTpl<double>;
using StageReport = StageReportTpl<double>;
using CrossValidation = GammaCrossValidationResultTpl<double>;
using Points = py::array_t<double, py::array::c_style | py::array::forcecast>;
using SampleSet = SampleSetTpl<double>;

// The VKOGA settings shared by fit, Trainer.add_stage and cross_validate_gamma (the names of
// `kfb fit`'s options).
struct GreedySettings {
  Eigen::Index max_centers;
  std::string rule;
  double residual_tol, power_tol, regularization, noise_reference;
  int threads;

  VkogaOptionsTpl<double> options() const {
    VkogaOptionsTpl<double> o;
    o.max_centers = max_centers;
    o.rule = selectionRuleFromString(rule);
    o.residual_tol = residual_tol;
    o.power_tol = power_tol;
    o.regularization = regularization;
    o.noise_reference = noise_reference;
    o.threads = threads;
    o.validate();
    return o;
  }
};

StageSpec stageSpec(const std::string& kernel,
                    const std::optional<double>& gamma,
                    const std::vector<double>& gamma_grid,
                    Eigen::Index folds,
                    const GreedySettings& greedy,
                    const std::optional<Points>& input_map) {
  StageSpec spec;
  if (input_map) spec.input_map = pointRows(*input_map, "input_map");
  spec.kernel = kernelTypeFromString(kernel);
  if (gamma && !gamma_grid.empty())
    throw InvalidArgument("gamma and gamma_grid: give one of them, not both");
  if (spec.kernel != KernelType::kLinear && !gamma && gamma_grid.empty())
    throw InvalidArgument("gamma: the kernel " + kernel + " needs gamma > 0 or a gamma_grid");
  spec.gamma = gamma.value_or(0.0);
  spec.gamma_grid = gamma_grid;
  spec.folds = folds;
  spec.vkoga = greedy.options();
  spec.validate();
  return spec;
}

std::vector<long long> groupsOf(const std::optional<std::vector<long long>>& groups,
                                Eigen::Index points) {
  if (!groups) return {};
  if (Eigen::Index(groups->size()) != points)
    throw InvalidArgument("groups: one id per point expected (" + std::to_string(points) +
                          "), got " + std::to_string(groups->size()));
  return *groups;
}

Trainer::Progress progressOf(const py::object& progress) {
  if (progress.is_none()) return {};
  return [&progress](const std::string& activity, Eigen::Index done, Eigen::Index total) {
    py::gil_scoped_acquire acquire;
    progress(activity, done, total);
  };
}

// Fits one stage onto `trainer` with the GIL released (the progress callback takes it back).
const StageReport& addStage(Trainer& trainer,
                            const Eigen::MatrixXd& xs,
                            const Eigen::MatrixXd& ys,
                            const StageSpec& spec,
                            const std::optional<std::vector<long long>>& groups,
                            const py::object& progress) {
  const std::vector<long long> ids = groupsOf(groups, xs.rows());
  const Trainer::Progress report = progressOf(progress);
  py::gil_scoped_release release;
  return trainer.addStage(spec, xs, ys, ids, report);
}

// One number of every greedy step of a stage's fit, in order.
std::vector<double> history(const StageReport& report, double VkogaStepTpl<double>::*number) {
  std::vector<double> out;
  for (const auto& step : report.fit.history) out.push_back(step.*number);
  return out;
}

void bindKernel(py::module_& m) {
  py::class_<Kernel>(m, "Kernel", R"doc(
A scalar kernel, shared by all outputs: 'linear' <x, y>, 'gauss' exp(-gamma |x - y|^2) or
'lingauss' <x, y> exp(-gamma |x - y|^2) (docs/math/vkoga.md).)doc")
      .def(py::init([](const std::string& name, std::optional<double> gamma) {
             const KernelType type = kernelTypeFromString(name);
             if (type != KernelType::kLinear && !gamma)
               throw InvalidArgument("Kernel: " + name + " needs gamma > 0");
             return Kernel::make(type, gamma.value_or(0.0));
           }),
           py::arg("name"), py::arg("gamma") = py::none())
      .def_property_readonly("name", [](const Kernel& k) { return toString(k.type()); })
      .def_property_readonly("gamma", &Kernel::gamma)
      .def(
          "matrix",
          [](const Kernel& k, const Points& x, const Points& y) {
            return k.matrix(pointRows(x, "X"), pointRows(y, "Y"));
          },
          py::arg("X"), py::arg("Y"), "The kernel matrix k(X_i, Y_j), rows of X by rows of Y.")
      .def("__repr__",
           [](const Kernel& k) { return "<kernelfeedback.Kernel " + k.describe() + ">"; });

  py::class_<Expansion>(m, "KernelExpansion",
                        "One stage: s(x) = sum_j alpha_j k(L x, c_j), L its input map (or I).")
      .def_property_readonly("kernel", &Expansion::kernel)
      .def_property_readonly("centers", &Expansion::centers,
                             "The centres, one per row (in z = L x with an input map).")
      .def_property_readonly(
          "input_map",
          [](const Expansion& e) -> std::optional<Eigen::MatrixXd> {
            if (!e.hasInputMap()) return std::nullopt;
            return e.inputMap();
          },
          "L (r x d), or None for none.")
      .def_property_readonly("coefficients", &Expansion::coefficients, "alpha, one row per centre.")
      .def_property_readonly("num_centers", &Expansion::numCenters);
}

void bindReports(py::module_& m) {
  py::class_<CrossValidation>(m, "CrossValidation", "The cross-validated error per gamma.")
      .def_readonly("gammas", &CrossValidation::gammas)
      .def_readonly("rms_error", &CrossValidation::rms_error)
      .def_readonly("max_error", &CrossValidation::max_error)
      .def_readonly("mean_centers", &CrossValidation::mean_centers)
      .def_property_readonly("best_gamma", &CrossValidation::bestGamma)
      .def_readonly("seconds", &CrossValidation::seconds);

  py::class_<StageReport>(m, "StageReport", "What fitting one stage gave (VKOGA's run).")
      .def_property_readonly("kernel",
                             [](const StageReport& r) { return r.fit.expansion.kernel(); })
      .def_property_readonly(
          "centers", [](const StageReport& r) { return r.fit.centers; },
          "Rows of X chosen as centres, in the greedy order.")
      .def_property_readonly(
          "max_residual_history",
          [](const StageReport& r) { return history(r, &VkogaStepTpl<double>::max_residual); },
          "max |r(x)|_2 over the non-centres before each greedy step.")
      .def_property_readonly(
          "max_power_history",
          [](const StageReport& r) { return history(r, &VkogaStepTpl<double>::max_power); },
          "max P(x) over the non-centres before each greedy step.")
      .def_property_readonly("max_residual",
                             [](const StageReport& r) { return r.fit.max_residual; })
      .def_readonly("max_residual_before", &StageReport::max_residual_before)
      .def_property_readonly(
          "center_error", [](const StageReport& r) { return r.fit.center_error; },
          "max over the centres of |((K + lambda I) alpha - Y)_j|_2, K alpha evaluated from the "
          "coefficients: rounding-small unless huge coefficients cancel.")
      .def_property_readonly("stop", [](const StageReport& r) { return toString(r.fit.stop); })
      .def_property_readonly("message", [](const StageReport& r) { return r.fit.message; })
      .def_readonly("cross_validation", &StageReport::cross_validation)
      .def_readonly("seconds", &StageReport::seconds);
}

void bindSurrogate(py::module_& m) {
  py::class_<Surrogate, std::shared_ptr<Surrogate>>(m, "Surrogate", R"doc(
A multi-stage kernel surrogate s: R^d -> R^q (the sum of its stages), as `kfb fit` and
`kfb train` write it (.kfbs). Evaluate it on a point (1-D) or a batch (2-D, one per row).)doc")
      .def(py::init([](Eigen::Index d, Eigen::Index q) {
             return std::make_shared<Surrogate>(
                 Surrogate{MultiStageSurrogateTpl<double>(d, q), {}, {}});
           }),
           py::arg("input_dim"), py::arg("output_dim"), "The zero surrogate R^d -> R^q.")
      .def_property_readonly("input_dim", [](const Surrogate& s) { return s.surrogate.inputDim(); })
      .def_property_readonly("output_dim",
                             [](const Surrogate& s) { return s.surrogate.outputDim(); })
      .def_property_readonly("num_centers",
                             [](const Surrogate& s) { return s.surrogate.numCenters(); })
      .def_property_readonly("stages", [](const Surrogate& s) { return s.surrogate.stages(); })
      .def_readonly("coordinates", &Surrogate::coordinates,
                    "The coordinates tag of its file ('' for the model's own state).")
      .def_readonly("reports", &Surrogate::reports,
                    "The StageReport of each stage fitted in this process (not of loaded ones).")
      .def(
          "__call__",
          [](const Surrogate& s, const Points& x) {
            const auto& f = s.surrogate;
            return mapPoints(x, f.inputDim(), f.outputDim(), "Surrogate: x",
                             [&](const Eigen::Ref<const Eigen::VectorXd>& xi,
                                 Eigen::Ref<Eigen::VectorXd> yi) { yi = f.evaluate(xi); });
          },
          py::arg("x"), "s(x) of a point, or of a batch (one point per row).")
      .def(
          "residual",
          [](const Surrogate& s, const Points& x, const Points& y) {
            return s.surrogate.residual(pointRows(x, "X"), pointRows(y, "Y"));
          },
          py::arg("X"), py::arg("Y"), "Y - s(X): the target of a next stage.")
      .def(
          "save",
          [](const Surrogate& s, const std::string& path, const std::string& coordinates) {
            saveSurrogate(s.surrogate, path, coordinates);
          },
          py::arg("path"), py::arg("coordinates") = "",
          "Writes the .kfbs file (docs/file-formats.md) that kfb closed-loop --surrogate reads.")
      .def_static(
          "load",
          [](const std::string& path) {
            auto s = std::make_shared<Surrogate>(
                Surrogate{MultiStageSurrogateTpl<double>(1, 1), {}, {}});
            s->surrogate = loadSurrogate(path, &s->coordinates);
            return s;
          },
          py::arg("path"), "Reads a .kfbs file. Raises kernelfeedback.FileError if malformed.")
      .def("__repr__", [](const Surrogate& s) {
        return "<kernelfeedback.Surrogate R^" + std::to_string(s.surrogate.inputDim()) + " -> R^" +
               std::to_string(s.surrogate.outputDim()) + ", " +
               std::to_string(s.surrogate.numStages()) + " stages, " +
               std::to_string(s.surrogate.numCenters()) + " centres>";
      });
}

void bindTraining(py::module_& m) {
  py::class_<Trainer>(m, "Trainer", R"doc(
Builds a multi-stage surrogate stage by stage (paper section 4): each stage is fitted by VKOGA to
the residual Y - s(X) of the stages before it, on its own data.)doc")
      .def(py::init<Eigen::Index, Eigen::Index>(), py::arg("input_dim"), py::arg("output_dim"))
      .def(py::init([](const Surrogate& base) { return Trainer(base.surrogate); }), py::arg("base"))
      .def(
          "add_stage",
          [](Trainer& t, const Points& x, const Points& y, const std::string& kernel,
             std::optional<double> gamma, const std::vector<double>& gamma_grid, Eigen::Index folds,
             Eigen::Index max_centers, const std::string& rule, double residual_tol,
             double power_tol, double regularization, double noise_reference, int threads,
             const std::optional<std::vector<long long>>& groups, const py::object& progress,
             const std::optional<Points>& input_map) {
            const StageSpec spec = stageSpec(kernel, gamma, gamma_grid, folds,
                                             {max_centers, rule, residual_tol, power_tol,
                                              regularization, noise_reference, threads},
                                             input_map);
            return addStage(t, pointRows(x, "X"), pointRows(y, "Y"), spec, groups, progress);
          },
          py::arg("X"), py::arg("Y"), py::kw_only(), py::arg("kernel") = "lingauss",
          py::arg("gamma") = py::none(), py::arg("gamma_grid") = std::vector<double>{},
          py::arg("folds") = 5, py::arg("max_centers") = 100, py::arg("rule") = "f",
          py::arg("residual_tol") = 1e-10, py::arg("power_tol") = 1e-12,
          py::arg("regularization") = 0.0, py::arg("noise_reference") = 0.0, py::arg("threads") = 0,
          py::arg("groups") = py::none(), py::arg("progress") = py::none(),
          py::arg("input_map") = py::none(), py::return_value_policy::copy,
          "Fits one more stage (the arguments of fit()) and returns its StageReport.")
      .def_property_readonly(
          "surrogate",
          [](const Trainer& t) {
            return std::make_shared<Surrogate>(Surrogate{t.surrogate(), {}, t.reports()});
          })
      .def_property_readonly("reports", &Trainer::reports);

  m.def(
      "fit",
      [](const Points& x, const Points& y, const std::string& kernel, std::optional<double> gamma,
         const std::vector<double>& gamma_grid, Eigen::Index folds, Eigen::Index max_centers,
         const std::string& rule, double residual_tol, double power_tol, double regularization,
         double noise_reference, int threads, const std::shared_ptr<Surrogate>& base,
         const std::optional<std::vector<long long>>& groups, const py::object& progress,
         const std::optional<Points>& input_map) {
        const StageSpec spec = stageSpec(
            kernel, gamma, gamma_grid, folds,
            {max_centers, rule, residual_tol, power_tol, regularization, noise_reference, threads},
            input_map);
        const Eigen::MatrixXd xs = pointRows(x, "X"), ys = pointRows(y, "Y");
        Trainer trainer = base ? Trainer(base->surrogate) : Trainer(xs.cols(), ys.cols());
        addStage(trainer, xs, ys, spec, groups, progress);
        std::vector<StageReport> reports = base ? base->reports : std::vector<StageReport>{};
        reports.push_back(trainer.reports().back());
        return std::make_shared<Surrogate>(
            Surrogate{trainer.surrogate(), base ? base->coordinates : "", std::move(reports)});
      },
      py::arg("X"), py::arg("Y"), py::kw_only(), py::arg("kernel") = "lingauss",
      py::arg("gamma") = py::none(), py::arg("gamma_grid") = std::vector<double>{},
      py::arg("folds") = 5, py::arg("max_centers") = 100, py::arg("rule") = "f",
      py::arg("residual_tol") = 1e-10, py::arg("power_tol") = 1e-12,
      py::arg("regularization") = 0.0, py::arg("noise_reference") = 0.0, py::arg("threads") = 0,
      py::arg("base") = nullptr, py::arg("groups") = py::none(), py::arg("progress") = py::none(),
      py::arg("input_map") = py::none(), R"doc(
A kernel surrogate of the data Y ~ s(X) by VKOGA (what `kfb fit` computes; docs/math/vkoga.md).

  X, Y           points and values, one per row (N x d, N x q)
  kernel         'linear', 'gauss' or 'lingauss'
  gamma          the Gaussian factor's width (kernels other than 'linear')
  gamma_grid     instead of gamma: choose it by k-fold cross-validation (`folds`, `groups`)
  max_centers    the centre budget
  rule           greedy selection: 'f' (residual), 'p' (power function) or 'fp'
  residual_tol, power_tol  stop criteria; regularization: lambda >= 0
  noise_reference  y_ref >= 0 (0: off): rows with |Y_i| > y_ref get the ridge
                 lambda (|Y_i|/y_ref)^2 and are selected on |r_i| y_ref/|Y_i|
  threads        0: all cores
  base           a Surrogate whose residual Y - base(X) the new stage fits; the result is
                 base plus the new stage (multi-stage surrogates, paper section 4)
  groups         one id per point (trajectory ids): the folds never split a group
  progress       callable(activity: str, done: int, total: int)
  input_map      L (r x d): the stage compares z = L x, not x (its metric; e.g. a diagonal that
                 shrinks velocities); None: L = I

Returns the Surrogate; its `reports[-1]` is the fit's StageReport (centres in greedy order,
residual history, stop reason). Releases the GIL.)doc");

  m.def(
      "cross_validate_gamma",
      [](const Points& x, const Points& y, const std::string& kernel,
         const std::vector<double>& gammas, Eigen::Index folds, Eigen::Index max_centers,
         const std::string& rule, const std::optional<std::vector<long long>>& groups) {
        const Eigen::MatrixXd xs = pointRows(x, "X"), ys = pointRows(y, "Y");
        const std::vector<long long> ids = groupsOf(groups, xs.rows());
        const GammaCrossValidationTpl<double> cv(
            GreedySettings{max_centers, rule, 1e-10, 1e-12, 0.0, 0.0, 0}.options(), folds);
        const KernelType type = kernelTypeFromString(kernel);
        py::gil_scoped_release release;
        return cv.run(type, gammas, xs, ys, ids);
      },
      py::arg("X"), py::arg("Y"), py::kw_only(), py::arg("kernel") = "lingauss", py::arg("gammas"),
      py::arg("folds") = 5, py::arg("max_centers") = 100, py::arg("rule") = "f",
      py::arg("groups") = py::none(),
      "k-fold cross-validation of gamma over a grid: the RMS and max error of each.");
}

void bindSampleSet(py::module_& m) {
  py::class_<SampleSet>(m, "SampleSet", R"doc(
Training samples (x, y = grad v(x)) along trajectories, as `kfb data` writes them: x and y one
sample per row, the trajectory id and time of each. Files: .kfbd (binary) or .csv
(docs/file-formats.md).)doc")
      .def(py::init([](const Points& x, const Points& y, std::optional<std::vector<long long>> ids,
                       std::optional<Eigen::VectorXd> t) {
             SampleSet set;
             set.x = pointRows(x, "X");
             set.y = pointRows(y, "Y");
             set.trajectory = ids ? *ids : std::vector<long long>(std::size_t(set.x.rows()), 0);
             set.time = t ? *t : Eigen::VectorXd::Zero(set.x.rows());
             set.validate();
             return set;
           }),
           py::arg("X"), py::arg("Y"), py::arg("trajectory") = py::none(),
           py::arg("t") = py::none())
      .def_readonly("X", &SampleSet::x)
      .def_readonly("Y", &SampleSet::y)
      .def_readonly("trajectory", &SampleSet::trajectory)
      .def_readonly("t", &SampleSet::time)
      .def("__len__", &SampleSet::size)
      .def(
          "save", [](const SampleSet& s, const std::string& path) { saveSampleSetAuto(s, path); },
          py::arg("path"), "Writes .csv if the path ends so, else the binary .kfbd.")
      .def_static("load", &loadSampleSetAuto, py::arg("path"),
                  "Reads .csv or .kfbd. Raises kernelfeedback.FileError if malformed.");
}

}  // namespace

void bindKernels(py::module_& m) {
  bindSampleSet(m);
  bindKernel(m);
  bindReports(m);
  bindSurrogate(m);
  bindTraining(m);
}

}  // namespace kfb::python
