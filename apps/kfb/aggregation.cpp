// SPDX-License-Identifier: BSD-3-Clause
#include "aggregation.hpp"

#include "kfb/data/sample-set-file.hpp"
#include "kfb/data/start-design.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/training/closed-loop-aggregation.hpp"
#include "part-directory.hpp"
#include "pipeline.hpp"
#include "training.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// How the summaries name fit k: 0 is the first, k the refit after round k.
std::string fitName(std::size_t k) {
  return k == 0 ? std::string("first") : "after round " + std::to_string(k);
}

// Everything the aggregation depends on: the data and the training settings (not the threads:
// the result is the same for any count).
std::string aggregationKey(const Config& config) {
  json j = toJson(config);
  j["pipeline"].erase("threads");
  j.erase("robustness");
  j.erase("coverage");
  // ... except the verdict a validation selection judges by, which is coverage's.
  if (config.pipeline.aggregation.gamma_selection == GammaSelection::kValidationSuccess) {
    const ClosedLoopVerdictRuleTpl<double> rule = coverageRule(config);
    j["validation_verdict"] = {rule.success_factor, rule.penetration_allowance, rule.cost_factor};
  }
  return hashedKey(std::move(j));
}

// A round's solves are those of its picks: keyed to them, on top of the aggregation's key.
std::string roundKey(const std::string& key,
                     int round,
                     const std::vector<Eigen::VectorXd>& states) {
  std::string bytes;
  for (const auto& x : states)
    bytes.append(reinterpret_cast<const char*>(x.data()), sizeof(double) * std::size_t(x.size()));
  return hashedKey({{"aggregation", key}, {"round", round}, {"states", fnv1aHex(bytes)}});
}

json roundJson(const AggregationRound& r) {
  long failed_solves = 0;
  for (const auto& s : r.solves) failed_solves += s.converged ? 0 : 1;
  long near = 0;
  for (const auto& p : r.picks) near += p.approaching ? 1 : 0;
  return {{"loops", r.loops},
          {"failed_loops", r.failed_loops},
          {"missed_target", r.missed_target},
          {"uncovered_loops", r.uncovered_loops},
          {"qualifying_states", r.qualifying_states},
          {"solves", r.solves.size()},
          {"resumed_solves", r.resumed_solves},
          {"solves_approaching_obstacle", near},
          {"failed_solves", failed_solves},
          {"samples_added", r.samples_added},
          {"centers", r.centers},
          {"seconds",
           {{"closed_loops", r.simulate_seconds},
            {"open_loop_solves", r.solve_seconds},
            {"fit", r.fit_seconds}}}};
}

// Each fit's γ candidates of a closed-loop selection: what each γ's law did from the starts it
// was scored on (the pool's or the validation's).
json gammaSelectionJson(const AggregationResult& result) {
  json fits = json::array();
  for (std::size_t k = 0; k < result.gamma_candidates.size(); ++k) {
    json candidates = json::array();
    for (const GammaCandidate& c : result.gamma_candidates[k]) {
      json candidate = {
          {"gamma", c.gamma},
          {"regularization", c.regularization},
          {"noise_reference", c.noise_reference},
          {"failed_loops", c.failed_loops},
          {"missed_target", c.missed_target},
          {"mean_log_cost", c.mean_log_cost},
          {"seconds", {{"fit", c.fit_seconds}, {"closed_loops", c.simulate_seconds}}}};
      if (!result.validation_optima.empty()) {
        candidate["judged"] = c.judged;
        candidate["successes"] = c.successes;
        candidate["mean_log_cost_ratio"] = c.mean_log_cost_ratio;
      }
      candidates.push_back(std::move(candidate));
    }
    fits.push_back({{"fit", fitName(k)},
                    {"gamma", result.selected_gammas[k]},
                    {"regularization", result.selected_regularizations[k]},
                    {"noise_reference", result.selected_noise_references[k]},
                    {"candidates", candidates}});
  }
  return fits;
}

// `count` Halton points of the aggregation's box after `skip`, outside the obstacle; `key` names
// the config object in errors.
std::vector<Eigen::VectorXd> aggregationStarts(const Config& config,
                                               const Plant& plant,
                                               int count,
                                               std::uint64_t skip,
                                               const std::string& key) {
  const StartShorthand& shorthand = plant.requireShorthand("the pipeline." + key);
  std::vector<StartSpec> starts;
  try {
    starts = feasibleStarts(StartSequence::kHalton, static_cast<std::size_t>(count), skip,
                            config.pipeline.aggregation_box, shorthand, plant.ocp.stateDim(),
                            plant.start_constraints.get());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument("pipeline." + key + "." + e.what());
  }
  std::vector<Eigen::VectorXd> states;
  for (const auto& s : starts) states.push_back(shorthand.apply(s, plant.ocp.stateDim()));
  return states;
}

}  // namespace

std::string aggregationWarning(const std::vector<AggregationRound>& rounds) {
  for (std::size_t k = 0; k < rounds.size(); ++k) {
    const AggregationRound& r = rounds[k];
    if (2 * r.missed_target <= r.loops) continue;
    return "aggregation round " + std::to_string(k + 1) + ": the law fitted " + fitName(k) +
           " missed the target from " + std::to_string(r.missed_target) + " of its " +
           std::to_string(r.loops) +
           " pool loops, so the states picked on them teach the next fit from inside a failing "
           "law; check the stage's gamma (pipeline.vkoga.gamma_grid: a fixed value, or "
           "pipeline.aggregation.gamma_selection: validation_success) and metric "
           "(pipeline.vkoga.velocity_scale)";
  }
  return {};
}

std::vector<Eigen::VectorXd> aggregationPool(const Config& config, const Plant& plant) {
  return aggregationStarts(config, plant, config.pipeline.aggregation_pool,
                           config.pipeline.aggregation_skip, "aggregation.pool");
}

AggregatedStage aggregatedResidualStage(const Config& config,
                                        const MultiStageSurrogateTpl<double>& base,
                                        StageSpecTpl<double> stage,
                                        const SampleSetTpl<double>& obstacle,
                                        const fs::path& dir,
                                        ProgressLine& progress) {
  const PipelineConfig& p = config.pipeline;
  if (p.aggregation.rounds < 1)
    throw InvalidArgument("pipeline.aggregation.rounds is 0: nothing to aggregate");
  const fs::path samples_file = dir / "aggregation-samples.kfbd",
                 summary_file = dir / "aggregation.json";
  const std::string key = aggregationKey(config);

  if (fs::exists(samples_file)) {
    json cached = cachedSummary(summary_file, key);
    if (!cached.is_null()) {
      // The run's last fit again: the same data in the same order, the γ it chose.
      SampleSetTpl<double> data =
          SampleSetTpl<double>::concatenate({obstacle, loadSampleSet(samples_file.string())},
                                            obstacle.inputDim(), obstacle.outputDim());
      stage.gamma = cached.at("gamma").get<double>();
      stage.gamma_grid.clear();
      stage.vkoga.regularization = cached.at("regularization").get<double>();
      stage.vkoga.noise_reference = cached.at("noise_reference").get<double>();
      stage.vkoga.noise_levels = aggregationNoiseLevels(
          data.size(), obstacle.size(), config.pipeline.aggregation.initial_data_noise);
      MultiStageTrainerTpl<double> trainer(base);
      trainer.addStage(stage, data.x, data.y, data.trajectory, progressOn(progress));
      cached["cache"] = "reused";
      return {trainer.surrogate(), trainer.reports().back(), cached, std::move(data)};
    }
  }
  const Plant plant = loadPlant(config);
  OpenLoopOptionsTpl<double> solver = openLoopOptions(config, true);
  solver.allow_infeasible_start = true;  // the loops' states may lie inside the obstacle
  OpenLoopBatch batch(plant.ocp, plant.requireShorthand("the aggregation"), solver, p.sample_step,
                      p.sample_until, p.threads);
  AggregationOptions options = p.aggregation;
  options.threads = p.threads;
  options.verdict = coverageRule(config);  // a validation selection judges as kfb coverage does
  // Under a reduction the pool's loops run on the full-order plant, as every closed loop does.
  const ClosedLoopAggregation aggregation(std::move(batch), ClosedLoopOptions(), options,
                                          plant.reduction ? plant.reduction->full_plant : nullptr);
  // Each round's solves are checkpointed: an interrupted aggregation refits the rounds before
  // from their saved solves and goes on where it stopped.
  const fs::path parts = dir / "aggregation-parts";
  const ClosedLoopAggregation::RoundCheckpoint checkpoint =
      [&](int round, const std::vector<Eigen::VectorXd>& states) {
        return std::make_unique<PartDirectory>(parts / ("round-" + std::to_string(round)),
                                               roundKey(key, round, states),
                                               static_cast<long>(states.size()));
      };
  const std::vector<Eigen::VectorXd> validation =
      p.aggregation_validation == 0
          ? std::vector<Eigen::VectorXd>()
          : aggregationStarts(config, plant, p.aggregation_validation,
                              p.aggregation_validation_skip, "aggregation.validation");
  AggregationResult result = aggregation.run(base, stage, obstacle, aggregationPool(config, plant),
                                             progressOn(progress), checkpoint, validation);

  json rounds = json::array();
  // Every open loop solved offline: the validation's optima (held out) and the rounds' solves.
  long solves = static_cast<long>(result.validation_optima.size());
  for (const auto& r : result.rounds) {
    rounds.push_back(roundJson(r));
    solves += static_cast<long>(r.solves.size());
  }
  json summary = {
      {"cache_key", key},
      {"cache", "computed"},
      {"pool", p.aggregation_pool},
      {"validation_starts", validation.size()},
      {"rounds", rounds},
      {"open_loop_solves", solves},
      {"samples_added", result.data.size() - obstacle.size()},
      {"kept_fit", fitName(static_cast<std::size_t>(result.kept_fit))},
      {"gamma", result.last_fit.fit.expansion.kernel().gamma()},
      // The kept fit's ridge and noise reference: a closed-loop selection's pick, else the
      // stage's own.
      {"regularization", result.selected_regularizations.empty()
                             ? stage.vkoga.regularization
                             : result.selected_regularizations[std::size_t(result.kept_fit)]},
      {"noise_reference", result.selected_noise_references.empty()
                              ? stage.vkoga.noise_reference
                              : result.selected_noise_references[std::size_t(result.kept_fit)]}};
  if (result.first_fit.cross_validation)
    summary["cross_validation"] = crossValidationJson(result.first_fit);
  if (!result.gamma_candidates.empty()) summary["gamma_selection"] = gammaSelectionJson(result);
  if (!result.validation_optima.empty()) {
    long converged = 0;
    for (const auto& r : result.validation_optima) converged += r.converged ? 1 : 0;
    summary["validation_optima"] = {{"starts", result.validation_optima.size()},
                                    {"converged", converged},
                                    // In the surrogate's data (refit_with_validation) or not.
                                    {"samples_in_fit", result.validation_samples_added}};
  }
  if (const std::string warning = aggregationWarning(result.rounds); !warning.empty())
    summary["warning"] = warning;
  makeDirectory(dir);
  saveSampleSet(result.data.rowsFrom(obstacle.size()), samples_file.string());
  writeFileAtomically(
      summary_file.string(), [&](std::ostream& out) { out << summary.dump(2) << "\n"; }, false);
  removePartDirectory(parts);  // the samples file holds them now
  return {std::move(result.surrogate), std::move(result.last_fit), summary, std::move(result.data)};
}

}  // namespace kfb::cli
