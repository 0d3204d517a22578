// SPDX-License-Identifier: BSD-3-Clause
#include "pipeline.hpp"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <mutex>
#include <sstream>

#include <Eigen/LU>

#include "aggregation.hpp"
#include "commands.hpp"
#include "config.hpp"
#include "coverage.hpp"
#include "figures.hpp"
#include "kfb/data/lqr-superposition.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/sample-set-file.hpp"
#include "kfb/data/start-design.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/feedback/trajectory-error.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "kfb/parallel-for.hpp"
#include "kfb/version.hpp"
#include "plant.hpp"
#include "progress-line.hpp"
#include "resource-check.hpp"
#include "training.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

Config configOf(const PipelineOptions& options) {
  if (!options.config_text.empty()) return parseConfig(options.config_text, "<config dict>");
  return loadConfigOrDefaults(options.config_path);
}

void writeJson(const fs::path& path, const json& j) {
  writeFileAtomically(
      path.string(), [&](std::ostream& out) { out << j.dump(2) << "\n"; }, false);
}

struct DataSets {
  SampleSetTpl<double> lqr, obstacle;
  std::vector<StartSpec> obstacle_starts;
  json summary;
  fs::path dir;  ///< where they are cached (and the aggregation's samples)
};

// The obstacle grid in this process, in parallel, checkpointed in <dir>/parts.
OpenLoopBatchResult solveLocally(const OpenLoopBatch& batch,
                                 const std::vector<StartSpec>& starts,
                                 const fs::path& dir,
                                 const Config& config) {
  const auto parts = trainingGridParts(dir, config, starts, PartDirectory::OtherKey::kDiscard);
  ProgressLine progress("open-loop solves on the training grid");
  return batch.run(
      starts, [&](long done, long total) { progress.update(done, total); }, parts.get());
}

// The cached data summary in `dir` if it is of `key` (null otherwise).
// The data set's summary if the set is complete and of `key`.
json cachedDataSummary(const fs::path& dir, const std::string& key) {
  if (!fs::exists(dir / "lqr-samples.kfbd") || !fs::exists(dir / "obstacle-samples.kfbd"))
    return nullptr;
  return cachedSummary(dir / "data.json", key);
}

DataSets generateData(const Config& config,
                      const fs::path& dir,
                      bool force,
                      bool keep_parts = false,
                      const ObstacleStage& obstacle_stage = {}) {
  const Plant plant = loadPlant(config);
  const PipelineConfig& p = config.pipeline;
  const fs::path lqr_file = dir / "lqr-samples.kfbd", obstacle_file = dir / "obstacle-samples.kfbd",
                 summary_file = dir / "data.json";
  const std::string key = dataKey(config);
  DataSets data;
  data.dir = dir;
  data.obstacle_starts = obstacleStarts(config, plant);
  if (!force) {
    json cached = cachedDataSummary(dir, key);
    if (!cached.is_null()) {
      data.lqr = loadSampleSet(lqr_file.string());
      data.obstacle = loadSampleSet(obstacle_file.string());
      data.summary = cached;
      data.summary["cache"] = "reused";
      return data;
    }
  }
  makeDirectory(dir);
  const auto t0 = Clock::now();
  // The obstacle grid first: it is the expensive stage, and the one that can fail for want of
  // input (a merge with parts missing) — then no LQR stage is computed in vain.
  if (force && !obstacle_stage) removePartDirectory(dir / "parts");  // --force: nothing is reused
  const OpenLoopBatch batch = obstacleBatch(config, plant);
  const auto grid = obstacle_stage ? obstacle_stage(batch, data.obstacle_starts)
                                   : solveLocally(batch, data.obstacle_starts, dir, config);
  data.obstacle = grid.samples;
  // LQR stage: four obstacle-free solves superposed (§5).
  const auto t_lqr = Clock::now();
  std::vector<OpenLoopRecord> basis;
  const auto lqr_starts = uniformStarts(std::size_t(p.lqr_trajectories), p.lqr_seed, p.lqr_dx,
                                        p.lqr_dy, p.lqr_vx, p.lqr_vy);
  data.lqr = lqrSuperposedSamples(plant.ocp, plant.requireShorthand("the LQR stage"),
                                  openLoopOptions(config, false), lqr_starts, p.sample_step,
                                  p.sample_until, &basis);
  const double lqr_seconds = since(t_lqr);
  saveSampleSet(data.lqr, lqr_file.string());
  saveSampleSet(data.obstacle, obstacle_file.string());

  std::vector<double> seconds;
  json records = json::array();
  for (const auto& r : grid.records) {
    records.push_back(recordJson(r));
    seconds.push_back(r.seconds);
  }
  std::sort(seconds.begin(), seconds.end());
  json basis_json = json::array();
  for (const auto& r : basis) basis_json.push_back(recordJson(r));
  data.summary = {{"cache_key", key},
                  {"cache", "computed"},
                  {"lqr",
                   {{"trajectories", p.lqr_trajectories},
                    {"samples", data.lqr.size()},
                    {"unit_solves", basis_json},
                    {"seconds", lqr_seconds}}},
                  {"obstacle",
                   {{"starts", grid.records.size()},
                    {"failed", grid.numFailed()},
                    {"resumed", grid.resumed},
                    {"samples", data.obstacle.size()},
                    {"seconds", grid.seconds},
                    {"solve_seconds_median", seconds.empty() ? 0.0 : seconds[seconds.size() / 2]},
                    {"solve_seconds_max", seconds.empty() ? 0.0 : seconds.back()},
                    {"records", records}}},
                  {"reduction", plant.reductionJson()},
                  {"seconds", since(t0)}};
  writeJson(summary_file, data.summary);
  if (!keep_parts)
    removePartDirectory(dir / "parts");  // the data set holds them now: disk use stays bounded
  return data;
}

// Training on a data set with holes gives a surrogate that is silently worse where the failed
// starts were; that takes an explicit --allow-failures.
void requireNoFailedSolves(const DataSets& data, bool allow_failures) {
  const std::string failure = failedSolvesMessage(data.summary);
  if (!failure.empty() && !allow_failures)
    throw NumericalError(failure + "; --allow-failures trains on the others");
}

struct Trained {
  MultiStageSurrogateTpl<double> surrogate{1, 1};
  json summary;
};

// A stage's centres as states (columns): through the inverse of its input map, which the
// pipeline's (diag(I, velocity_scale·I)) has.
Eigen::MatrixXd centersInState(const KernelExpansionTpl<double>& stage) {
  if (!stage.hasInputMap()) return stage.centers().transpose();
  return stage.inputMap().partialPivLu().solve(stage.centers().transpose());
}

Trained train(const Config& config, const Plant& plant, const DataSets& data) {
  const PipelineConfig& p = config.pipeline;
  const auto t0 = Clock::now();
  if (data.lqr.size() == 0) throw InvalidArgument("train: the LQR-stage data are empty");
  if (data.obstacle.size() == 0)
    throw InvalidArgument("train: the obstacle data are empty (every training solve failed?)");
  const Eigen::Index n = data.lqr.inputDim();
  MultiStageTrainerTpl<double> trainer(n, n);
  ProgressLine progress("training");
  trainer.addStage(linearStage(p), data.lqr.x, data.lqr.y, {}, progressOn(progress));
  const json stage1 = stageJson(trainer.reports()[0], data.lqr);
  const StageSpecTpl<double> stage2_spec = residualStage(
      p, n,
      p.select_on == "control" ? SurrogateFeedbackLaw(trainer.surrogate(), plant.ocp).controlMap()
                               : Eigen::MatrixXd());
  Trained out;
  if (p.aggregation.rounds == 0) {
    trainer.addStage(stage2_spec, data.obstacle.x, data.obstacle.y, data.obstacle.trajectory,
                     progressOn(progress));
    const auto& stage2 = trainer.reports()[1];
    out.surrogate = trainer.surrogate();
    out.summary = {{"stage2", stageJson(stage2, data.obstacle)},
                   {"cross_validation", crossValidationJson(stage2)},
                   {"residual_before_stage2", stage2.max_residual_before}};
  } else {
    const AggregatedStage stage2 = aggregatedResidualStage(config, trainer.surrogate(), stage2_spec,
                                                           data.obstacle, data.dir, progress);
    out.surrogate = stage2.surrogate;
    out.summary = {{"stage2", stageJson(stage2.report, stage2.data)},
                   {"cross_validation", stage2.summary.value("cross_validation", json())},
                   {"residual_before_stage2", stage2.report.max_residual_before},
                   {"aggregation", stage2.summary}};
    out.summary["aggregation"].erase("cache_key");
  }
  out.summary["stage1"] = stage1;
  warnAboutStage(stage1);
  warnAboutStage(out.summary["stage2"]);
  if (out.summary.contains("aggregation")) warnAboutStage(out.summary["aggregation"]);
  out.summary["seconds"] = since(t0);
  // For Figure 2: the centres' lower-left corners and speeds (of the full-order state).
  json centers = json::array();
  for (int stage : {1, 2}) {
    const Eigen::MatrixXd c =
        plant.lift(centersInState(out.surrogate.stages()[std::size_t(stage - 1)]));
    const Eigen::Index half = c.rows() / 2;
    for (Eigen::Index j = 0; j < c.cols(); ++j)
      centers.push_back({stage, c(0, j), c(1, j), std::hypot(c(half, j), c(half + 1, j))});
  }
  out.summary["reduction"] = plant.reductionJson();
  out.summary["center_corners"] = centers;
  return out;
}

// One row of Table 1: the open loop from `s` (with or without the obstacle) and the closed loop
// of `law` on the plant closed loops run on; `corner` receives the lower-left corner paths.
json table1Row(const Config& config,
               const Plant& plant,
               const FeedbackLaw& law,
               const std::string& name,
               const StartSpec& s,
               bool obstacle,
               const ClosedLoopVerdictRuleTpl<double>& rule,
               TrajectoryPair* corner) {
  const Eigen::VectorXd x0 = plant.shorthand->apply(s, plant.ocp.stateDim());
  const Eigen::VectorXd x0_plant = plant.lift(x0);
  const OpenLoopSolverTpl<double> solver(plant.ocp, openLoopOptions(config, obstacle));
  const auto ol = solver.solve(x0);
  if (!ol.converged())
    throw NumericalError("reproduce: the open-loop solve from " + name + " failed: " + ol.message);
  const Eigen::MatrixXd ol_x = plant.lift(ol.x);
  ClosedLoopOptions cl_options;
  cl_options.with_obstacle = obstacle;
  const ClosedLoopSimulator simulator(plant.closedLoopOcp(), cl_options);
  const auto sr = simulator.simulate(law, x0_plant);
  const auto verdict = judgeClosedLoop(x0_plant, sr.x.col(sr.x.cols() - 1), sr.max_penetration,
                                       ol.max_penetration, rule);
  json row = {{"start", name},
              {"x0", s.array()},
              {"obstacle", obstacle},
              {"l2_error", l2Error(ol_x, sr.x)},
              {"ex_time_ol", ol.seconds},
              {"ex_time_sr", sr.seconds},
              {"cost_ol", ol.cost},
              {"cost_sr", sr.cost},
              {"max_penetration_ol", ol.max_penetration},
              {"max_penetration_sr", sr.max_penetration},
              {"final_state_norm_sr", sr.x.col(sr.x.cols() - 1).norm()},
              {"x0_norm", x0_plant.norm()},
              {"final_state_ratio", verdict.final_state_ratio},
              {"cost_ratio", sr.cost / ol.cost},
              {"reached", verdict.reached},
              {"penetration_ok", verdict.penetration_ok},
              {"success", verdict.success()},
              {"rhs_evaluations", sr.rhs_evaluations}};
  // The lifted reference lacks what the reduction truncates; the projected loop against the
  // reduced open loop is what the law itself is answerable for.
  if (plant.reduction) row["l2_error_projected"] = l2Error(ol.x, plant.project(sr.x));
  *corner = {name, ol.t, ol_x.topRows(2), sr.x.topRows(2)};
  return row;
}

// The paper's test starts (docs/benchmark.md §5); for an imported model those of the config
// (robustness.starts), named the same way.
std::vector<std::pair<std::string, StartSpec>> testStarts(const Config& config,
                                                          const Plant& plant) {
  plant.requireShorthand("kfb reproduce (its test starts)");
  if (plant.isGst())
    return {{"x0,1", {8, 4, 0, 0}}, {"x0,2", {9, 0, 0, 0}}, {"x0,3", {8, 4, 0, -10}}};
  std::vector<std::pair<std::string, StartSpec>> starts;
  for (const auto& s : config.robustness.starts)
    starts.push_back({"x0," + std::to_string(starts.size() + 1), {s[0], s[1], s[2], s[3]}});
  return starts;
}

}  // namespace

void makeDirectory(const fs::path& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError("cannot create directory '" + dir.string() + "': " + ec.message());
}

std::string hashedKey(nlohmann::json j) {
  j["library"] = KFB_VERSION_STRING;
  return fnv1aHex(j.dump());
}

json cachedSummary(const fs::path& file, const std::string& key) {
  std::ifstream in(file);
  if (!in) return nullptr;
  json cached;
  try {
    in >> cached;
  } catch (const json::exception&) {
    return nullptr;
  }
  return cached.is_object() && cached.value("cache_key", "") == key ? cached : json(nullptr);
}

std::string fnv1aHex(const std::string& bytes) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

// Everything the data depend on; equal keys mean the cached data are valid.
std::string dataKey(const Config& config) {
  json j = toJson(config);
  j["pipeline"].erase("vkoga");
  j["pipeline"].erase("aggregation");
  j["pipeline"].erase("threads");
  j.erase("robustness");
  j.erase("coverage");
  return hashedKey(std::move(j));
}

std::string failedSolvesMessage(const json& data_summary) {
  if (!data_summary.is_object() || !data_summary.contains("obstacle")) return {};
  const json& obstacle = data_summary["obstacle"];
  const long failed = obstacle.value("failed", 0L);
  if (failed == 0) return {};
  std::string message = std::to_string(failed) + " of " +
                        std::to_string(obstacle.value("starts", 0L)) + " training solves failed";
  int listed = 0;
  for (const auto& r : obstacle.value("records", json::array())) {
    if (r.value("converged", true)) continue;
    if (listed == 3) {
      message += "; …";
      break;
    }
    message += (listed++ ? "; " : " (") + std::string("start ") + r["start"].dump() + ": " +
               r.value("message", std::string());
  }
  return listed ? message + ")" : message;
}

json recordJson(const OpenLoopRecord& r) {
  return {{"start", r.start.array()},
          {"converged", r.converged},
          {"status", r.status},
          {"cost", r.cost},
          {"max_penetration", r.max_penetration},
          {"seconds", r.seconds},
          {"samples", r.samples},
          {"message", r.message}};
}

std::unique_ptr<PartDirectory> trainingGridParts(const fs::path& data_dir,
                                                 const Config& config,
                                                 const std::vector<StartSpec>& starts,
                                                 PartDirectory::OtherKey other) {
  return std::make_unique<PartDirectory>(data_dir / "parts", dataKey(config),
                                         static_cast<long>(starts.size()), starts, other);
}

OpenLoopBatchResult studyOptima(const Config& config,
                                const Plant& plant,
                                const std::string& plant_name,
                                const std::vector<StartSpec>& starts,
                                const fs::path& dir,
                                const std::function<void(long, long)>& progress) {
  json key = toJson(config);
  key["pipeline"] = {{"open_loop_tol", config.pipeline.open_loop_tol},
                     {"open_loop_max_nodes", config.pipeline.open_loop_max_nodes}};
  key.erase("coverage");  // its starts are below; its verdict does not change the optima
  key["plant"] = plant_name;
  for (const auto& s : starts) key["starts"].push_back(s.array());
  const OpenLoopBatch batch(plant.ocp, plant.requireShorthand("the study"),
                            openLoopOptions(config, true), 0.01, 0.0, config.pipeline.threads);
  PartDirectory parts(dir, hashedKey(std::move(key)), static_cast<long>(starts.size()), starts);
  return batch.run(starts, progress, &parts);
}

json dataStatus(const PipelineOptions& options) {
  const Config config = configOf(options);
  const Plant plant = loadPlant(config);
  const fs::path dir = dataDirectory(options);
  const std::string key = dataKey(config);
  const auto starts = obstacleStarts(config, plant);
  const long total = static_cast<long>(starts.size());
  json out = {{"directory", dir.string()}, {"cache_key", key}, {"starts", total}};
  if (!cachedDataSummary(dir, key).is_null()) {
    out.update({{"complete", true}, {"saved", total}, {"missing", 0}});
    return out;
  }
  const auto parts = PartDirectory::count(dir / "parts", key, total, starts);
  out.update({{"complete", false},
              {"saved", parts.converged},
              {"missing", total - parts.converged},
              {"failed_to_retry", parts.failed},
              {"corrupt", parts.corrupt}});
  return out;
}

OpenLoopBatch obstacleBatch(const Config& config, const Plant& plant) {
  const PipelineConfig& p = config.pipeline;
  return OpenLoopBatch(plant.ocp, plant.requireShorthand("the training grid"),
                       openLoopOptions(config, true), p.sample_step, p.sample_until, p.threads);
}

std::vector<StartSpec> obstacleStarts(const Config& config, const Plant& plant) {
  const PipelineConfig& p = config.pipeline;
  const StartShorthand& shorthand = plant.requireShorthand("the training grid");
  std::vector<StartSpec> starts = feasibleGridStarts(
      shorthand, plant.ocp.stateDim(), plant.start_constraints.get(), p.grid_dx, p.grid_dy);
  if (p.moving_starts == 0) return starts;
  try {
    const std::vector<StartSpec> moving = feasibleStarts(
        StartSequence::kHalton, static_cast<std::size_t>(p.moving_starts), p.moving_skip,
        p.moving_box, shorthand, plant.ocp.stateDim(), plant.start_constraints.get());
    starts.insert(starts.end(), moving.begin(), moving.end());
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("pipeline.moving.") + e.what());
  }
  return starts;
}

OpenLoopOptionsTpl<double> openLoopOptions(const Config& config, bool with_obstacle) {
  OpenLoopOptionsTpl<double> o;
  o.rel_tol = config.pipeline.open_loop_tol;
  o.max_nodes = config.pipeline.open_loop_max_nodes;
  o.initial_nodes = std::min(o.initial_nodes, o.max_nodes);
  o.with_obstacle = with_obstacle;
  return o;
}

MultiStageSurrogateTpl<double> trainSurrogate(const Config& config,
                                              const std::string& data_dir,
                                              bool force,
                                              bool allow_failures,
                                              json* summary) {
  DataSets data = generateData(config, data_dir, force);
  requireNoFailedSolves(data, allow_failures);
  Trained trained = train(config, loadPlant(config), data);
  if (summary) {
    data.summary["obstacle"].erase("records");
    trained.summary.erase("center_corners");
    *summary = {{"data", data.summary}, {"train", trained.summary}};
  }
  return std::move(trained.surrogate);
}

Workload pipelineWorkload(const Config& config, bool training, bool closed_loop) {
  Workload work;
  work.open_loop = true;
  // At most this many solves at a time, whatever the number of starts.
  work.parallel_solves = workerThreads(config.pipeline.threads, std::numeric_limits<long>::max());
  work.training = training;
  work.closed_loop = closed_loop;
  return work;
}

json runData(const PipelineOptions& options, const ObstacleStage& obstacle_stage) {
  const Config config = configOf(options);
  checkResources(config, pipelineWorkload(config, false, false));
  const fs::path dir = dataDirectory(options);
  DataSets data = obstacle_stage
                      ? generateData(config, dir, true, options.keep_parts, obstacle_stage)
                      : generateData(config, dir, options.force, options.keep_parts);
  json out = data.summary;
  const std::string failure = failedSolvesMessage(data.summary);
  if (!failure.empty() && !options.allow_failures)
    out[kFailureKey] = failure + " (their records are in data.json; --allow-failures accepts them)";
  out["obstacle"].erase("records");
  out["directory"] = dir.string();
  return out;
}

std::string dataDirectory(const PipelineOptions& options) {
  return options.out.empty() ? std::string("results/data") : options.out;
}

json runTrain(const PipelineOptions& options) {
  const Config config = configOf(options);
  Workload work;
  work.training = true;
  checkResources(config, work);
  if (options.data_dir.empty()) throw InvalidArgument("--data DIR is required");
  if (options.out.empty()) throw InvalidArgument("--out FILE is required");
  const fs::path dir(options.data_dir);
  DataSets data;
  data.dir = dir;
  data.lqr = loadSampleSet((dir / "lqr-samples.kfbd").string());
  data.obstacle = loadSampleSet((dir / "obstacle-samples.kfbd").string());
  if (fs::exists(dir / "data.json")) {
    std::ifstream in(dir / "data.json");
    try {
      in >> data.summary;
    } catch (const json::exception& e) {
      throw FileError("'" + (dir / "data.json").string() + "' is not valid JSON: " + e.what());
    }
    requireNoFailedSolves(data, options.allow_failures);
  }
  const Plant plant = loadPlant(config);
  // Sample sets of a reduced model and of the full one must never be mixed up.
  const json data_reduction =
      data.summary.is_object() ? data.summary.value("reduction", json("none")) : json("none");
  if (reductionIdentity(data_reduction) != reductionIdentity(plant.reductionJson()) ||
      data.lqr.inputDim() != plant.ocp.stateDim())
    throw InvalidArgument("--data '" + options.data_dir + "' holds samples of the reduction " +
                          data_reduction.dump() + " (states of dimension " +
                          std::to_string(data.lqr.inputDim()) + "), but the config's plant is " +
                          plant.reductionJson().dump() + " (dimension " +
                          std::to_string(plant.ocp.stateDim()) + "); config key 'reduction'");
  Trained t = train(config, plant, data);
  saveSurrogate(t.surrogate, options.out, plant.coordinates());
  t.summary.erase("center_corners");
  t.summary["surrogate"] = options.out;
  return t.summary;
}

long offlineOpenLoopSolves(const json& data_summary, const json& train_summary) {
  long solves = data_summary.at("obstacle").at("starts").get<long>();
  if (train_summary.contains("aggregation"))
    solves += train_summary["aggregation"].at("open_loop_solves").get<long>();
  return solves;
}

json runReproduce(const PipelineOptions& options) {
  const auto t0 = Clock::now();
  const Config config = configOf(options);
  checkResources(config, pipelineWorkload(config, true, true));
  const Plant plant = loadPlant(config);
  const DescriptorOcpTpl<double>& ocp = plant.ocp;
  const fs::path out = options.out.empty() ? fs::path("results") : fs::path(options.out);
  makeDirectory(out);
  DataSets data = generateData(config, out / "data", options.force);
  requireNoFailedSolves(data, options.allow_failures);
  const double data_seconds = since(t0);
  Trained trained = train(config, plant, data);
  saveSurrogate(trained.surrogate, (out / "surrogate.kfbs").string(), plant.coordinates());

  // Stage 1 alone is the obstacle-free surrogate.
  MultiStageSurrogateTpl<double> linear_only(ocp.stateDim(), ocp.stateDim());
  linear_only.addStage(trained.surrogate.stages().front());
  const SurrogateFeedbackLaw full_law(trained.surrogate, ocp);
  const SurrogateFeedbackLaw linear_law(linear_only, ocp);
  // With a reduction, the laws act on the full-order plant through the projection, and the
  // reference is the reduced open loop lifted to the full state.
  const ClosedLoopLaw full_on_plant(plant, full_law), linear_on_plant(plant, linear_law);

  const ClosedLoopVerdictRuleTpl<double> rule = verdictRule(config);
  const auto starts = testStarts(config, plant);
  // The rows are independent (one open loop, one closed loop each): shared out to threads, kept
  // in their fixed order.
  const long rows = 2 * long(starts.size());
  std::vector<json> table_rows(static_cast<std::size_t>(rows));
  std::vector<TrajectoryPair> corner_of(static_cast<std::size_t>(rows));
  std::mutex progress_mutex;
  long done = 0;
  ProgressLine progress("online tests");
  parallelFor(rows, config.pipeline.threads, [&](long k) {
    const auto& [name, s] = starts[std::size_t(k / 2)];
    const bool obstacle = k % 2 == 1;
    table_rows[std::size_t(k)] =
        table1Row(config, plant, obstacle ? *full_on_plant : *linear_on_plant, name, s, obstacle,
                  rule, &corner_of[std::size_t(k)]);
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.update(++done, rows);
  });
  json table = json::array();
  int failed_rows = 0;
  std::vector<TrajectoryPair> corners;
  for (long k = 0; k < rows; ++k) {
    table.push_back(table_rows[std::size_t(k)]);
    if (!table.back()["success"].get<bool>()) ++failed_rows;
    if (k % 2 == 1) corners.push_back(std::move(corner_of[std::size_t(k)]));
  }
  // Figures 2 and 3 draw the GST's lower-left corner and its ball.
  const json figures = plant.isGst()
                           ? writeFigures(out, config, data.obstacle_starts,
                                          trained.summary["center_corners"], corners)
                           : json("none: Figures 2 and 3 are drawn for the GST model only");
  trained.summary.erase("center_corners");
  // The coverage box's defaults are the GST model's training region.
  const json coverage = plant.isGst()
                            ? coverageStudy(config, plant, trained.surrogate, out / "coverage",
                                            offlineOpenLoopSolves(data.summary, trained.summary))
                            : json(
                                  "not run: the coverage box's defaults are the GST model's; "
                                  "kfb coverage with a coverage.box runs it");
  const json summary = {{"table1", table},
                        {"table1_failed_rows", failed_rows},
                        {"reduction", plant.reductionJson()},
                        {"data",
                         [&] {
                           json d = data.summary;
                           d["obstacle"].erase("records");
                           return d;
                         }()},
                        {"train", trained.summary},
                        {"figures", figures},
                        {"coverage", coverage},
                        {"seconds", {{"data", data_seconds}, {"total", since(t0)}}}};
  writeJson(out / "table1.json", table);
  writeReport(out, summary);
  return summary;
}

}  // namespace kfb::cli
