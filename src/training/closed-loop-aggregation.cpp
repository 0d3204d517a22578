// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/training/closed-loop-aggregation.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <utility>

#include "kfb/errors.hpp"
#include "kfb/feedback/projected-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/parallel-for.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "kfb/validation.hpp"

namespace kfb {
namespace {

using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// The trainer's progress with the round in front of its activity.
ClosedLoopAggregation::Progress labelled(const ClosedLoopAggregation::Progress& progress,
                                         const std::string& prefix) {
  if (!progress) return {};
  return [progress, prefix](const std::string& activity, Eigen::Index done, Eigen::Index total) {
    progress(prefix + activity, done, total);
  };
}

struct Fitted {
  MultiStageSurrogateTpl<double> surrogate;
  StageReportTpl<double> report;
};

Fitted fitStage(const MultiStageSurrogateTpl<double>& base,
                const StageSpecTpl<double>& spec,
                const SampleSetTpl<double>& data,
                const ClosedLoopAggregation::Progress& progress) {
  MultiStageTrainerTpl<double> trainer(base);
  trainer.addStage(spec, data.x, data.y, data.trajectory, progress);
  return {trainer.surrogate(), trainer.reports().back()};
}

// The first `limit` picks by relative power (ties: earlier loop, earlier time), then in
// (loop, time) order — the order their trajectory ids follow.
void capPicks(std::vector<AggregationPick>& picks, long limit) {
  const auto by_loop_and_time = [](const AggregationPick& a, const AggregationPick& b) {
    return a.loop != b.loop ? a.loop < b.loop : a.time < b.time;
  };
  if (static_cast<long>(picks.size()) > limit) {
    std::stable_sort(picks.begin(), picks.end(), [](const auto& a, const auto& b) {
      return a.relative_power > b.relative_power;
    });
    picks.resize(static_cast<std::size_t>(limit));
  }
  std::sort(picks.begin(), picks.end(), by_loop_and_time);
}

}  // namespace

std::string toString(GammaSelection selection) {
  switch (selection) {
    case GammaSelection::kCrossValidation:
      return "cross_validation";
    case GammaSelection::kPoolCost:
      return "pool_cost";
    case GammaSelection::kValidationSuccess:
      return "validation_success";
  }
  return "unknown";
}

GammaSelection gammaSelectionFromString(const std::string& name) {
  for (auto s : {GammaSelection::kCrossValidation, GammaSelection::kPoolCost,
                 GammaSelection::kValidationSuccess})
    if (name == toString(s)) return s;
  throw InvalidArgument(
      "gamma_selection = \"" + name +
      "\" is unknown: expected cross_validation, pool_cost or validation_success");
}

Eigen::VectorXd aggregationNoiseLevels(Eigen::Index samples,
                                       Eigen::Index input_samples,
                                       double initial_data_noise) {
  if (initial_data_noise == 1) return {};
  Eigen::VectorXd levels = Eigen::VectorXd::Ones(samples);
  levels.head(std::min(samples, input_samples)).setConstant(initial_data_noise);
  return levels;
}

void AggregationOptions::validate() const {
  if (rounds < 0) internal::throwOutOfRange("aggregation rounds", rounds, "an integer >= 0");
  requireNonNegative("aggregation candidate_until", candidate_until);
  if (!(relative_power >= 0 && relative_power <= 1))
    internal::throwOutOfRange("aggregation relative_power", relative_power, "a number in [0, 1]");
  requireNonNegative("aggregation near_obstacle_level", near_obstacle_level);
  requirePositive("aggregation target_ratio", target_ratio);
  requireNonNegative("aggregation approach_time", approach_time);
  requireFinite("aggregation max_constraint", max_constraint);
  requireNonNegative("aggregation pick_spacing", pick_spacing);
  if (states_per_loop < 1)
    internal::throwOutOfRange("aggregation states_per_loop", states_per_loop, "an integer >= 1");
  if (max_solves_per_round < 1)
    internal::throwOutOfRange("aggregation max_solves_per_round", max_solves_per_round,
                              "an integer >= 1");
  workerThreads(threads, 1);  // validates the count
  requirePositive("aggregation initial_data_noise", initial_data_noise);
  const std::pair<const char*, const std::vector<double>*> grids[] = {
      {"regularization_grid", &regularization_grid},
      {"noise_reference_grid", &noise_reference_grid}};
  for (const auto& [name, grid] : grids) {
    for (double value : *grid)
      requireNonNegative("aggregation " + std::string(name) + " entry", value);
    if (!grid->empty() && gamma_selection == GammaSelection::kCrossValidation)
      throw InvalidArgument("aggregation " + std::string(name) +
                            " needs gamma_selection = pool_cost or validation_success, got "
                            "cross_validation");
  }
  for (const auto& [name, set] : {std::pair{"keep_best_fit", keep_best_fit},
                                  std::pair{"refit_with_validation", refit_with_validation}})
    if (set && gamma_selection != GammaSelection::kValidationSuccess)
      throw InvalidArgument("aggregation " + std::string(name) +
                            " needs gamma_selection = validation_success, got " +
                            toString(gamma_selection));
  if (gamma_selection == GammaSelection::kValidationSuccess) {
    requirePositive("aggregation verdict success_factor", verdict.success_factor);
    requireNonNegative("aggregation verdict penetration_allowance", verdict.penetration_allowance);
    if (!(verdict.cost_factor >= 1))
      internal::throwOutOfRange("aggregation verdict cost_factor", verdict.cost_factor,
                                "a number >= 1 (or infinity)");
  }
}

ClosedLoopAggregation::ClosedLoopAggregation(OpenLoopBatch batch,
                                             ClosedLoopOptions simulation,
                                             AggregationOptions options,
                                             std::shared_ptr<const FullOrderPlant> plant)
    : batch_(std::move(batch)),
      simulation_(std::move(simulation)),
      options_(options),
      plant_(std::move(plant)) {
  options_.validate();
  simulation_.validate();
  if (plant_) plant_->requireMapsOnto(batch_.ocp().stateDim(), "aggregation");
  candidate_stride_ = requireMultipleOf("aggregation candidate_step", options_.candidate_step,
                                        "the closed loop's output step", simulation_.output_step);
}

// Every pool loop of one law: its qualifying states, whether it failed or missed the target,
// and its cost.
struct ClosedLoopAggregation::PoolLoops {
  std::vector<std::vector<AggregationPick>> picks;
  std::vector<char> failed, missed;
  std::vector<double> cost, penetration;
  std::vector<Eigen::VectorXd> final_state;
};

// A fit and, if its γ was chosen by closed loops, every candidate's score and — if they were the
// pool's — the winner's loops (the next round's candidates).
struct ClosedLoopAggregation::SelectedFit {
  MultiStageSurrogateTpl<double> surrogate;
  StageReportTpl<double> report;
  std::optional<PoolLoops> loops;
  std::vector<GammaCandidate> candidates;
  std::size_t winner = 0;  ///< of the candidates
};

ClosedLoopAggregation::PoolLoops ClosedLoopAggregation::simulate(
    const MultiStageSurrogateTpl<double>& surrogate,
    const std::vector<Eigen::VectorXd>& pool,
    const Progress& progress) const {
  const DescriptorOcpTpl<double>& ocp = batch_.ocp();
  if (surrogate.numStages() == 0)
    throw InvalidArgument("aggregation: the surrogate has no stage to measure the data by");
  for (const auto& x0 : pool) requireSize("aggregation pool start", x0, ocp.stateDim());
  const SurrogateFeedbackLawTpl<double> law(surrogate, ocp);
  // With a full-order plant the loops run on it, the law on the projected state.
  std::unique_ptr<ProjectedFeedbackLawTpl<double>> projected;
  if (plant_)
    projected =
        std::make_unique<ProjectedFeedbackLawTpl<double>>(law, plant_->projector, plant_->blocks);
  const FeedbackLawTpl<double>& loop_law =
      projected ? static_cast<const FeedbackLawTpl<double>&>(*projected) : law;
  const DescriptorOcpTpl<double>& loop_ocp = plant_ ? plant_->ocp : ocp;
  const PowerFunctionTpl<double> power(surrogate.stages().back());
  const long count = static_cast<long>(pool.size());
  PoolLoops loops{std::vector<std::vector<AggregationPick>>(pool.size()),
                  std::vector<char>(pool.size(), 0),
                  std::vector<char>(pool.size(), 0),
                  std::vector<double>(pool.size(), HUGE_VAL),
                  std::vector<double>(pool.size(), HUGE_VAL),
                  std::vector<Eigen::VectorXd>(pool.size())};
  std::mutex progress_mutex;
  long done = 0;
  parallelFor(count, options_.threads, [&](long i) {
    const Eigen::VectorXd& x0 = pool[std::size_t(i)];
    std::vector<AggregationPick>& picks = loops.picks[std::size_t(i)];
    try {
      // One simulator per loop: CVODE and KLU keep per-solve state.
      ClosedLoopResult loop =
          ClosedLoopSimulator(loop_ocp, simulation_)
              .simulate(loop_law, plant_ ? plant_->lift(x0) : Eigen::MatrixXd(x0));
      if (plant_) loop.x = plant_->project(loop.x);  // picks are states of the problem
      loops.cost[std::size_t(i)] = loop.cost;
      loops.penetration[std::size_t(i)] = loop.max_penetration;
      loops.final_state[std::size_t(i)] = loop.x.col(loop.x.cols() - 1);
      const bool reached =
          loop.x.col(loop.x.cols() - 1).norm() <= options_.target_ratio * x0.norm();
      loops.missed[std::size_t(i)] = reached ? 0 : 1;
      // The time of the next state at or after each grid point where the penalty is felt.
      const Eigen::Index points = loop.t.size();
      Eigen::VectorXd next_near = Eigen::VectorXd::Constant(points, HUGE_VAL);
      for (Eigen::Index k = points - 1; k >= 0; --k) {
        const bool near_here = nearObstacle(ocp, loop.x.col(k), options_.near_obstacle_level);
        next_near(k) = near_here ? loop.t(k) : (k + 1 < points ? next_near(k + 1) : HUGE_VAL);
      }
      for (Eigen::Index k = 0; k < points && loop.t(k) <= options_.candidate_until + 1e-9 &&
                               static_cast<long>(picks.size()) < options_.states_per_loop;
           k += candidate_stride_) {
        const auto x = loop.x.col(k);
        const bool approaching = next_near(k) - loop.t(k) <= options_.approach_time + 1e-9;
        if (!approaching && reached) continue;
        if (!picks.empty() && loop.t(k) < picks.back().time + options_.pick_spacing - 1e-9)
          continue;
        if (ocp.hasConstraints() && ocp.maxConstraint(x) > options_.max_constraint) continue;
        const double relative = power.relative(x);
        if (relative < options_.relative_power) continue;
        picks.push_back({i, loop.t(k), relative, approaching, x});
      }
    } catch (const NumericalError&) {
      // The law drove the plant where CVODE gives up: its start is where data are missing.
      loops.failed[std::size_t(i)] = 1;
      picks = {{i, 0.0, power.relative(x0), false, x0}};
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (progress) progress("closed loops", ++done, count);
  });
  return loops;
}

std::vector<AggregationPick> ClosedLoopAggregation::picksOf(PoolLoops loops,
                                                            AggregationRound& round) const {
  std::vector<AggregationPick> picks;
  round.loops = static_cast<long>(loops.picks.size());
  for (std::size_t i = 0; i < loops.picks.size(); ++i) {
    round.failed_loops += loops.failed[i];
    round.missed_target += loops.missed[i];
    round.uncovered_loops += loops.picks[i].empty() ? 0 : 1;
    picks.insert(picks.end(), loops.picks[i].begin(), loops.picks[i].end());
  }
  round.qualifying_states = static_cast<long>(picks.size());
  capPicks(picks, options_.max_solves_per_round);
  return picks;
}

std::vector<AggregationPick> ClosedLoopAggregation::select(
    const MultiStageSurrogateTpl<double>& surrogate,
    const std::vector<Eigen::VectorXd>& pool,
    AggregationRound& round,
    const Progress& progress) const {
  return picksOf(simulate(surrogate, pool, progress), round);
}

OpenLoopBatchResult ClosedLoopAggregation::solveValidation(
    const std::vector<Eigen::VectorXd>& validation,
    const Progress& progress,
    const RoundCheckpoint& checkpoint) const {
  if (validation.empty())
    throw InvalidArgument(
        "aggregation: gamma_selection = validation_success needs validation starts, got none");
  for (const auto& x0 : validation)
    requireSize("aggregation validation start", x0, batch_.ocp().stateDim());
  const auto saved = checkpoint ? checkpoint(0, validation) : nullptr;
  OpenLoopBatchResult solved = batch_.runStates(
      validation,
      [&](long done, long total) {
        if (progress) progress("validation: open-loop solves", done, total);
      },
      saved.get());
  return solved;
}

GammaCandidate ClosedLoopAggregation::score(const StageSpecTpl<double>& spec,
                                            const PoolLoops& loops,
                                            const std::vector<Eigen::VectorXd>& starts,
                                            const std::vector<OpenLoopRecord>& optima) const {
  GammaCandidate candidate{spec.gamma, spec.vkoga.regularization, spec.vkoga.noise_reference};
  long finished = 0, judged_finished = 0;
  for (std::size_t i = 0; i < starts.size(); ++i) {
    candidate.failed_loops += loops.failed[i];
    candidate.missed_target += loops.missed[i];
    const bool judged = !optima.empty() && optima[i].converged;
    candidate.judged += judged ? 1 : 0;
    if (loops.failed[i]) continue;  // no cost, and no success
    // A loop's cost is positive unless it starts at the origin; the floor keeps log finite.
    candidate.mean_log_cost += std::log(std::max(loops.cost[i], 1e-300));
    ++finished;
    if (!judged) continue;
    const auto verdict =
        judgeClosedLoop(starts[i], loops.final_state[i], loops.penetration[i],
                        optima[i].max_penetration, loops.cost[i], optima[i].cost, options_.verdict);
    candidate.successes += verdict.success() ? 1 : 0;
    candidate.mean_log_cost_ratio += std::log(std::max(verdict.cost_ratio, 1e-300));
    ++judged_finished;
  }
  candidate.mean_log_cost = finished ? candidate.mean_log_cost / double(finished) : HUGE_VAL;
  candidate.mean_log_cost_ratio =
      judged_finished ? candidate.mean_log_cost_ratio / double(judged_finished) : HUGE_VAL;
  return candidate;
}

namespace {

// Whether `a` ranks before `b`: with optima, more successes, then a smaller mean log(J/J*);
// without, fewer loops that failed or missed the target, then a smaller mean log J.
bool ranksBefore(const GammaCandidate& a, const GammaCandidate& b, bool by_verdict) {
  if (by_verdict)
    return a.successes != b.successes ? a.successes > b.successes
                                      : a.mean_log_cost_ratio < b.mean_log_cost_ratio;
  const long misses_a = a.failed_loops + a.missed_target,
             misses_b = b.failed_loops + b.missed_target;
  return misses_a != misses_b ? misses_a < misses_b : a.mean_log_cost < b.mean_log_cost;
}

}  // namespace

ClosedLoopAggregation::SelectedFit ClosedLoopAggregation::fitByClosedLoops(
    const MultiStageSurrogateTpl<double>& base,
    const StageSpecTpl<double>& stage,
    const SampleSetTpl<double>& data,
    const std::vector<Eigen::VectorXd>& pool,
    const std::vector<Eigen::VectorXd>& validation,
    const std::vector<OpenLoopRecord>& optima,
    const Progress& progress) const {
  const std::vector<Eigen::VectorXd>& scored = validation.empty() ? pool : validation;
  // The candidates (γ, λ, y_ref), γ-major; an empty grid stands for the stage's own value.
  const auto orOwn = [](const std::vector<double>& grid, double own) {
    return grid.empty() ? std::vector<double>{own} : grid;
  };
  std::vector<StageSpecTpl<double>> specs;
  for (double gamma : orOwn(stage.gamma_grid, stage.gamma))
    for (double lambda : orOwn(options_.regularization_grid, stage.vkoga.regularization))
      for (double y_ref : orOwn(options_.noise_reference_grid, stage.vkoga.noise_reference)) {
        StageSpecTpl<double> spec = stage;
        spec.gamma = gamma;
        spec.gamma_grid.clear();
        spec.vkoga.regularization = lambda;
        spec.vkoga.noise_reference = y_ref;
        specs.push_back(std::move(spec));
      }
  std::optional<SelectedFit> best;
  std::vector<GammaCandidate> candidates;
  std::size_t best_index = 0;
  for (const StageSpecTpl<double>& spec : specs) {
    std::ostringstream label;
    label << "gamma " << spec.gamma;
    if (!options_.regularization_grid.empty()) label << ", lambda " << spec.vkoga.regularization;
    if (!options_.noise_reference_grid.empty()) label << ", y_ref " << spec.vkoga.noise_reference;
    label << ": ";
    auto t0 = Clock::now();
    Fitted fitted = fitStage(base, spec, data, labelled(progress, label.str()));
    const double fit_seconds = since(t0);
    t0 = Clock::now();
    PoolLoops loops = simulate(fitted.surrogate, scored, labelled(progress, label.str()));
    GammaCandidate candidate = score(spec, loops, scored, optima);
    candidate.fit_seconds = fit_seconds;
    candidate.simulate_seconds = since(t0);
    const bool better = !best || ranksBefore(candidate, candidates[best_index], !optima.empty());
    candidates.push_back(candidate);
    if (better) {
      // Validation loops are no pool loops: the round simulates the pool itself.
      best = SelectedFit{
          std::move(fitted.surrogate),
          std::move(fitted.report),
          validation.empty() ? std::optional<PoolLoops>(std::move(loops)) : std::nullopt,
          {}};
      best_index = candidates.size() - 1;
    }
  }
  best->candidates = std::move(candidates);
  best->winner = best_index;
  return std::move(*best);
}

AggregationResult ClosedLoopAggregation::run(const MultiStageSurrogateTpl<double>& base,
                                             const StageSpecTpl<double>& stage,
                                             SampleSetTpl<double> data,
                                             const std::vector<Eigen::VectorXd>& pool,
                                             const Progress& progress,
                                             const RoundCheckpoint& checkpoint,
                                             const std::vector<Eigen::VectorXd>& validation) const {
  const Eigen::Index n = batch_.ocp().stateDim();
  if (base.inputDim() != n || base.outputDim() != n)
    throw InvalidArgument("aggregation: the base surrogate maps R^" +
                          std::to_string(base.inputDim()) + " -> R^" +
                          std::to_string(base.outputDim()) + ", expected R^" + std::to_string(n) +
                          " -> R^" + std::to_string(n) + " (the costate of the problem's state)");
  if (data.size() == 0) throw InvalidArgument("aggregation: the stage's initial data are empty");
  data.validate();

  const bool by_closed_loops = options_.gamma_selection != GammaSelection::kCrossValidation;
  OpenLoopBatchResult validation_solves;
  if (options_.gamma_selection == GammaSelection::kValidationSuccess)
    validation_solves = solveValidation(validation, progress, checkpoint);
  const std::vector<OpenLoopRecord>& optima = validation_solves.records;
  // The rounds append their solves to the input data, so its rows come first in every fit.
  const Eigen::Index input_samples = data.size();
  const auto withNoiseLevels = [&](StageSpecTpl<double> spec) {
    spec.vkoga.noise_levels =
        aggregationNoiseLevels(data.size(), input_samples, options_.initial_data_noise);
    return spec;
  };
  const auto fit = [&](StageSpecTpl<double> unlevelled, const std::string& label) {
    const StageSpecTpl<double> spec = withNoiseLevels(std::move(unlevelled));
    if (by_closed_loops)
      return fitByClosedLoops(base, spec, data, pool, validation, optima,
                              labelled(progress, label));
    Fitted fitted = fitStage(base, spec, data, labelled(progress, label));
    return SelectedFit{std::move(fitted.surrogate), std::move(fitted.report), std::nullopt, {}};
  };
  SelectedFit selected = fit(stage, "round 0: ");
  // Later rounds keep the first fit's γ: a new cross-validation per round costs more than the
  // fit and, on data that grow by a few percent, rarely moves.
  StageSpecTpl<double> refit = stage;
  if (!by_closed_loops && !options_.reselect_gamma && !stage.gamma_grid.empty()) {
    refit.gamma = selected.report.fit.expansion.kernel().gamma();
    refit.gamma_grid.clear();
  }
  AggregationResult result(std::move(selected.surrogate), std::move(selected.report));
  result.validation_optima = optima;  // a copy: every later fit is judged against them
  // With keep_best_fit: the fit of the most validation successes so far, and its data's size.
  struct Kept {
    MultiStageSurrogateTpl<double> surrogate;
    StageReportTpl<double> report;
    Eigen::Index samples;
    int fit;
    GammaCandidate score;
  };
  std::optional<Kept> kept;
  const auto recordSelection = [&](SelectedFit& s, int fit_index) {
    if (!by_closed_loops) return;
    const GammaCandidate winner = s.candidates[s.winner];
    result.gamma_candidates.push_back(std::move(s.candidates));
    result.selected_gammas.push_back(winner.gamma);
    result.selected_regularizations.push_back(winner.regularization);
    result.selected_noise_references.push_back(winner.noise_reference);
    if (options_.keep_best_fit && (!kept || ranksBefore(winner, kept->score, true)))
      kept = Kept{result.surrogate, result.last_fit, data.size(), fit_index, winner};
  };
  recordSelection(selected, 0);
  result.first_new_id = data.trajectory.empty()
                            ? 0
                            : *std::max_element(data.trajectory.begin(), data.trajectory.end()) + 1;
  long long next_id = result.first_new_id;

  for (int r = 1; r <= options_.rounds; ++r) {
    const std::string label = "round " + std::to_string(r) + ": ";
    AggregationRound round;
    auto t0 = Clock::now();
    // A pool-cost selection has simulated the law's loops already.
    round.picks = selected.loops ? picksOf(std::move(*selected.loops), round)
                                 : select(result.surrogate, pool, round, labelled(progress, label));
    round.simulate_seconds = since(t0);
    if (round.picks.empty()) {  // the pool is covered
      round.centers = result.surrogate.stages().back().numCenters();
      result.rounds.push_back(std::move(round));
      break;
    }
    std::vector<Eigen::VectorXd> states;
    for (const auto& pick : round.picks) states.push_back(pick.state);
    t0 = Clock::now();
    const Progress solves = labelled(progress, label);
    const auto saved = checkpoint ? checkpoint(r, states) : nullptr;
    OpenLoopBatchResult solved = batch_.runStates(
        states,
        [&](long done, long total) {
          if (solves) solves("open-loop solves", done, total);
        },
        saved.get());
    round.solve_seconds = since(t0);
    round.resumed_solves = solved.resumed;
    for (auto& id : solved.samples.trajectory) id += next_id;
    next_id += static_cast<long long>(states.size());
    round.samples_added = static_cast<long>(solved.samples.size());
    round.solves = std::move(solved.records);
    data.append(solved.samples);

    t0 = Clock::now();
    selected = fit(refit, label);
    round.fit_seconds = since(t0);
    result.surrogate = std::move(selected.surrogate);
    result.last_fit = std::move(selected.report);
    recordSelection(selected, r);
    result.kept_fit = r;
    round.centers = result.surrogate.stages().back().numCenters();
    result.rounds.push_back(std::move(round));
  }
  if (kept && kept->fit != result.kept_fit) {
    result.surrogate = std::move(kept->surrogate);
    result.last_fit = std::move(kept->report);
    result.kept_fit = kept->fit;
    data = data.rows(0, kept->samples);
  }
  if (options_.refit_with_validation) {
    // The kept (γ, λ, y_ref), fitted once more with the validation optima's samples added.
    const std::size_t k = static_cast<std::size_t>(result.kept_fit);
    StageSpecTpl<double> spec = stage;
    spec.gamma = result.selected_gammas[k];
    spec.gamma_grid.clear();
    spec.vkoga.regularization = result.selected_regularizations[k];
    spec.vkoga.noise_reference = result.selected_noise_references[k];
    SampleSetTpl<double> added = std::move(validation_solves.samples);
    for (auto& id : added.trajectory) id += next_id;
    data.append(added);
    result.validation_samples_added = added.size();
    Fitted fitted =
        fitStage(base, withNoiseLevels(spec), data, labelled(progress, "refit with validation: "));
    result.surrogate = std::move(fitted.surrogate);
    result.last_fit = std::move(fitted.report);
  }
  result.data = std::move(data);
  return result;
}

}  // namespace kfb
