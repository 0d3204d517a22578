// SPDX-License-Identifier: BSD-3-Clause
// The coverage issue's metric study (docs/coverage.md, "Metrics and budgets tried"): the
// linear×Gaussian stage fitted in transformed inputs z = L·x, on the pipeline's data (and
// optionally an aggregation's samples), judged in closed loop on the coverage study's starts
// against their optima (read from its coverage.json) and on Table 1's rows with the obstacle.
// Not a test and not part of the library (the stage has the input map L, StageSpec::input_map):
// a measurement program.
//
//   kfb-study-metric data=DIR coverage=FILE [extra=FILE] [input=identity|velocity:A|lqr]
//                    [gamma=G | gammas=G1,G2,...] [centers=N] [stage=refit|new]
//                    [select=costate|control] [gate=A,B] [ridge=λ] [threads=T]
//                    [lookahead=T1,T2,... [feature_weight=W] [feature_cap=D]]
//
// input: velocity:A scales the velocity half of the state by A; lqr is L = P^{1/2}
// (the Riccati solution, scaled to mean square 1 per coordinate: distances in cost-to-go).
// stage=new keeps stage 2 as the pipeline fits it on the grid data (566 centres, γ = 0.1) and fits
// a third stage on all the data instead of refitting stage 2. select=control makes the greedy
// step maximise the control error ‖M r‖ (VkogaOptions::output_weights = M) instead of the
// costate error ‖r‖. gate=A,B (with stage=new) multiplies the third stage by a smoothstep of the
// grid stage's relative power ρ(x) = P(x)/√k(x, x), 0 for ρ ≤ A and 1 for ρ ≥ B: the third stage
// acts only where the grid data do not reach, so that the rest starts keep the grid stage's law.
// ridge=λ fits the stage with (K + λI)α = Y (VkogaOptions::regularization).
// lookahead=T1,T2,... appends to the stage's input, for each look-ahead time τ, the clipped
// distance of the obstacle's watched points, moved ballistically by τ·(their velocity), to the
// ball: w·(min(d_τ(x), D) − min(d_τ(0), D)) with d_τ(x) = minᵢ ‖Xᵢ + qᵢ + τq̇ᵢ − c‖ − r,
// w = feature_weight=W (1), D = feature_cap=D (3). The stage then tells states that are about to
// hit the ball from states that pass it; the features vanish at x = 0, so s(0) = 0 still.
// Prints one JSON object.
#include <algorithm>
#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/function-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/feedback/trajectory-error.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb/parallel-for.hpp"

namespace {

using json = nlohmann::json;

std::map<std::string, std::string> parseArguments(int argc, char** argv) {
  std::map<std::string, std::string> args = {{"input", "identity"}, {"gammas", "0.01,0.03,0.1"},
                                             {"centers", "566"},    {"stage", "refit"},
                                             {"select", "costate"}, {"threads", "0"}};
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos)
      throw std::invalid_argument("argument '" + a + "': expected key=value");
    args[a.substr(0, eq)] = a.substr(eq + 1);
  }
  for (const char* required : {"data", "coverage"})
    if (!args.count(required)) throw std::invalid_argument(std::string(required) + "= is required");
  return args;
}

// The smoothstep gate of gate=A,B on ρ: 0 below A, 1 above B, C¹ between.
double gateOf(double rho, double a, double b) {
  const double t = std::clamp((rho - a) / (b - a), 0.0, 1.0);
  return t * t * (3 - 2 * t);
}

std::vector<double> numbers(const std::string& list) {
  std::vector<double> v;
  std::stringstream in(list);
  for (std::string item; std::getline(in, item, ',');) v.push_back(std::stod(item));
  return v;
}

// The input map L of the stage.
Eigen::MatrixXd inputMap(const std::string& input,
                         const kfb::DescriptorOcp& ocp,
                         const Eigen::MatrixXd& states) {
  const Eigen::Index n = ocp.stateDim();
  Eigen::MatrixXd l = Eigen::MatrixXd::Identity(n, n);
  if (input.rfind("velocity:", 0) == 0) {
    l.bottomRightCorner(n / 2, n / 2) *= std::stod(input.substr(9));
  } else if (input == "lqr") {
    const kfb::Lqr lqr(ocp);
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(lqr.p());
    l = eig.eigenvectors() * eig.eigenvalues().cwiseMax(0).cwiseSqrt().asDiagonal() *
        eig.eigenvectors().transpose() * std::sqrt(double(n) / lqr.p().trace());
  } else if (input.rfind("pca:", 0) == 0) {
    const Eigen::Index k = std::stoi(input.substr(4));
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(states.transpose() * states);
    l = eig.eigenvectors().rightCols(k).transpose();  // eigenvalues ascend
  } else if (input != "identity") {
    throw std::invalid_argument("input=" + input + ": expected identity, velocity:A, lqr or pca:K");
  }
  return l;
}

// extra_max_c=V: the extra samples without the trajectories whose samples reach max C > V (the
// optimum pressing deep into the ball: costates of size e^{βC}).
kfb::SampleSet withoutDeepTrajectories(const kfb::SampleSet& set,
                                       const kfb::GstModel& model,
                                       double limit) {
  const kfb::BallObstacle ball = kfb::makeGstObstacle(model);
  std::map<long long, double> deepest;
  for (Eigen::Index i = 0; i < set.size(); ++i) {
    double c = -HUGE_VAL;
    for (int k = 0; k < ball.numConstraints(); ++k)
      c = std::max(c, ball.evaluate(set.x.row(i).transpose(), k, nullptr, nullptr));
    auto [it, inserted] = deepest.emplace(set.trajectory[std::size_t(i)], c);
    if (!inserted) it->second = std::max(it->second, c);
  }
  kfb::SampleSet kept = kfb::SampleSet::empty(set.inputDim(), set.outputDim());
  std::vector<Eigen::Index> rows;
  for (Eigen::Index i = 0; i < set.size(); ++i)
    if (deepest.at(set.trajectory[std::size_t(i)]) <= limit) rows.push_back(i);
  kept.x = set.x(rows, Eigen::all);
  kept.y = set.y(rows, Eigen::all);
  kept.time = set.time(rows);
  for (auto i : rows) kept.trajectory.push_back(set.trajectory[std::size_t(i)]);
  int dropped = 0;
  for (const auto& [id, c] : deepest) dropped += c > limit ? 1 : 0;
  std::cerr << "extra_max_c: dropped " << dropped << " of " << deepest.size() << " trajectories\n";
  return kept;
}

// The look-ahead features of lookahead=…: one column per τ, rows as x's.
struct LookaheadFeatures {
  kfb::BallObstacle ball;
  std::vector<double> taus;
  double weight, cap;
  Eigen::VectorXd at_origin;

  double distance(const Eigen::Ref<const Eigen::VectorXd>& x, double tau) const {
    const Eigen::Index half = x.size() / 2;
    Eigen::VectorXd moved = x;  // positions q + τq̇, x = [q; q̇]
    moved.head(half) += tau * x.tail(half);
    double d = HUGE_VAL;
    for (int i = 0; i < ball.numConstraints(); ++i)
      d = std::min(d, ball.offset(moved, i).norm() - ball.radius());
    return std::min(d, cap);
  }
  Eigen::VectorXd raw(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    Eigen::VectorXd f(taus.size());
    for (std::size_t k = 0; k < taus.size(); ++k) f[Eigen::Index(k)] = distance(x, taus[k]);
    return f;
  }
  Eigen::VectorXd operator()(const Eigen::Ref<const Eigen::VectorXd>& x) const {
    return weight * (raw(x) - at_origin);
  }
};

}  // namespace

int main(int argc, char** argv) try {
  const auto args = parseArguments(argc, argv);
  const kfb::GstModel model;
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  const Eigen::Index n = ocp.stateDim();
  const int threads = std::stoi(args.at("threads"));
  const auto lqr_data = kfb::loadSampleSet(args.at("data") + "/lqr-samples.kfbd");
  const auto grid = kfb::loadSampleSet(args.at("data") + "/obstacle-samples.kfbd");
  kfb::SampleSet data = grid;
  if (args.count("extra")) {
    kfb::SampleSet extra = kfb::loadSampleSet(args.at("extra"));
    if (args.count("extra_max_c"))
      extra = withoutDeepTrajectories(extra, model, std::stod(args.at("extra_max_c")));
    data.append(extra);
  }

  // Stage 1 as the pipeline fits it; stage=new adds the pipeline's stage 2 on the grid data.
  kfb::MultiStageTrainer base_trainer(n, n);
  kfb::StageSpecTpl<double> linear;
  linear.vkoga.max_centers = 28;
  linear.vkoga.threads = threads;
  base_trainer.addStage(linear, lqr_data.x, lqr_data.y);
  if (args.at("stage") == "new") {
    kfb::StageSpecTpl<double> grid_stage;
    grid_stage.kernel = kfb::KernelType::kLinearGaussian;
    grid_stage.gamma = 0.1;
    grid_stage.vkoga.max_centers = 566;
    grid_stage.vkoga.threads = threads;
    base_trainer.addStage(grid_stage, grid.x, grid.y, grid.trajectory);
  } else if (args.at("stage") != "refit") {
    throw std::invalid_argument("stage=" + args.at("stage") + ": expected refit or new");
  }
  const kfb::MultiStageSurrogate base = base_trainer.surrogate();

  // M = −½ R⁻¹ Dᵀ E⁻ᵀ: the control of a costate.
  const Eigen::MatrixXd m = kfb::SurrogateFeedbackLaw(base, ocp).controlMap();
  const Eigen::MatrixXd l = inputMap(args.at("input"), ocp, data.x);
  std::optional<LookaheadFeatures> features;
  if (args.count("lookahead")) {
    features.emplace(
        LookaheadFeatures{kfb::makeGstObstacle(model),
                          numbers(args.at("lookahead")),
                          args.count("feature_weight") ? std::stod(args.at("feature_weight")) : 1.0,
                          args.count("feature_cap") ? std::stod(args.at("feature_cap")) : 3.0,
                          {}});
    features->at_origin = features->raw(Eigen::VectorXd::Zero(n));
  }
  const Eigen::Index k_features = features ? Eigen::Index(features->taus.size()) : 0;
  // The stage's input z = [L x; f(x)].
  const auto stageInput = [&](const Eigen::Ref<const Eigen::VectorXd>& x) {
    Eigen::VectorXd z(l.rows() + k_features);
    z.head(l.rows()) = l * x;
    if (features) z.tail(k_features) = (*features)(x);
    return z;
  };
  Eigen::MatrixXd z(data.size(), l.rows() + k_features);
  for (Eigen::Index i = 0; i < data.size(); ++i) z.row(i) = stageInput(data.x.row(i).transpose());
  kfb::StageSpecTpl<double> spec;
  spec.kernel = kfb::KernelType::kLinearGaussian;
  if (args.count("gamma"))
    spec.gamma = std::stod(args.at("gamma"));
  else
    spec.gamma_grid = numbers(args.at("gammas"));
  spec.vkoga.max_centers = std::stoi(args.at("centers"));
  spec.vkoga.threads = threads;
  if (args.count("ridge")) spec.vkoga.regularization = std::stod(args.at("ridge"));
  if (args.count("noise_ref")) spec.vkoga.noise_reference = std::stod(args.at("noise_ref"));
  if (args.at("select") == "control")
    spec.vkoga.output_weights = m;
  else if (args.at("select") != "costate")
    throw std::invalid_argument("select=" + args.at("select") + ": expected costate or control");
  const Eigen::MatrixXd target = base.residual(data.x, data.y);
  {  // the size of the stage's targets in the selection's norm, for noise_ref=
    Eigen::VectorXd norms = args.at("select") == "control"
                                ? (target * m.transpose()).rowwise().norm().eval()
                                : target.rowwise().norm().eval();
    std::sort(norms.begin(), norms.end());
    std::cerr << "target norms: p50 " << norms[norms.size() / 2] << " p90 "
              << norms[norms.size() * 9 / 10] << " p99 " << norms[norms.size() * 99 / 100]
              << " max " << norms[norms.size() - 1] << "\n";
  }
  kfb::MultiStageTrainer stage_trainer(z.cols(), n);
  const auto& report = stage_trainer.addStage(spec, z, target, data.trajectory);
  const double gamma = report.fit.expansion.kernel().gamma();
  const auto centers = report.fit.expansion.numCenters();

  // u = M (s_base(x) + s_stage(x)), s_stage comparing L x; M folded into the coefficients.
  const kfb::MultiStageSurrogate folded_base = base.transformed(m);
  const kfb::MultiStageSurrogate folded_stage = stage_trainer.surrogate().transformed(m);
  // u = M (s_base(x) + g(ρ(x)) s_stage(L x)) with gate=A,B, g = 1 without.
  std::optional<kfb::PowerFunction> grid_power;
  double gate_a = 0, gate_b = 0;
  if (args.count("gate")) {
    if (args.at("stage") != "new") throw std::invalid_argument("gate= needs stage=new");
    const auto bounds = numbers(args.at("gate"));
    if (bounds.size() != 2 || !(bounds[0] < bounds[1]))
      throw std::invalid_argument("gate=" + args.at("gate") + ": expected A,B with A < B");
    gate_a = bounds[0];
    gate_b = bounds[1];
    grid_power.emplace(base.stages().back());
  }
  const kfb::FunctionFeedbackLaw law(
      n, m.rows(), [&](const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> u) {
        const double g = grid_power ? gateOf(grid_power->relative(x), gate_a, gate_b) : 1.0;
        u = folded_base.evaluate(x);
        if (g > 0) u += g * folded_stage.evaluate(stageInput(x));
      });

  json table1 = json::array();
  for (const auto& [name, s] : std::vector<std::pair<std::string, std::array<double, 4>>>{
           {"x0,1", {8, 4, 0, 0}}, {"x0,2", {9, 0, 0, 0}}, {"x0,3", {8, 4, 0, -10}}}) {
    const Eigen::VectorXd x0 = model.startState(s[0], s[1], s[2], s[3]);
    const auto optimum = kfb::OpenLoopSolver(ocp).solve(x0);
    const auto loop = kfb::ClosedLoopSimulator(ocp).simulate(law, x0);
    table1.push_back({{"start", name},
                      {"l2_error", kfb::l2Error(optimum.x, loop.x)},
                      {"max_penetration", loop.max_penetration},
                      {"open_loop_penetration", optimum.max_penetration},
                      {"cost_ratio", loop.cost / optimum.cost}});
  }

  // The coverage study's verdict on its starts, against the optima it recorded.
  json coverage;
  std::ifstream(args.at("coverage")) >> coverage;
  const json& rows = coverage.at("rows").at("surrogate");
  const json& settings = coverage.at("settings");
  const double r2 = model.parameters().obstacle.radius * model.parameters().obstacle.radius;
  int judged = 0, successes = 0;
  std::vector<double> ratios;
  std::mutex mutex;
  kfb::parallelFor(static_cast<long>(rows.size()), threads, [&](long i) {
    const json& row = rows[std::size_t(i)];
    if (!row.at("open_loop_converged").get<bool>()) return;
    const auto s = row.at("start");
    const Eigen::VectorXd x0 = model.startState(s[0], s[1], s[2], s[3]);
    bool success = false;
    double ratio = HUGE_VAL;
    try {
      const auto loop = kfb::ClosedLoopSimulator(ocp).simulate(law, x0);
      ratio = loop.cost / row.at("open_loop_cost").get<double>();
      success = loop.x.col(loop.x.cols() - 1).norm() <=
                    settings.at("success_factor").get<double>() * x0.norm() &&
                std::max(0.0, loop.max_penetration) <=
                    row.at("open_loop_penetration").get<double>() +
                        settings.at("penetration_tolerance").get<double>() * r2 &&
                ratio <= settings.at("cost_factor").get<double>();
    } catch (const kfb::NumericalError&) {  // CVODE gave up: a failure
    }
    std::lock_guard<std::mutex> lock(mutex);
    ++judged;
    successes += success ? 1 : 0;
    ratios.push_back(ratio);
  });
  std::sort(ratios.begin(), ratios.end());
  const json out = {
      {"input", args.at("input")},
      {"lookahead", args.count("lookahead") ? json(args.at("lookahead")) : json()},
      {"stage", args.at("stage")},
      {"select", args.at("select")},
      {"gate", args.count("gate") ? json(args.at("gate")) : json()},
      {"data_samples", data.size()},
      {"gamma", gamma},
      {"centers", centers},
      {"max_residual", report.fit.max_residual},
      {"table1", table1},
      {"judged", judged},
      {"successes", successes},
      {"median_cost_ratio", ratios.empty() ? json() : json(ratios[ratios.size() / 2])}};
  std::cout << out.dump(2) << "\n";
  return 0;
} catch (const std::exception& e) {
  std::cerr << "kfb-study-metric: " << e.what() << "\n";
  return 2;
}
