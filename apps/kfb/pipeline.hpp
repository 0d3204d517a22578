// SPDX-License-Identifier: BSD-3-Clause
// The offline/online pipeline of the paper on the GST model: kfb data, kfb train, kfb reproduce.
#ifndef KFB_CLI_PIPELINE_HPP_
#define KFB_CLI_PIPELINE_HPP_

#include <string>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <memory>
#include <vector>

#include "config.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/ocp/open-loop-solver.hpp"
#include "part-directory.hpp"
#include "plant.hpp"
#include "resource-check.hpp"

namespace kfb::cli {

struct PipelineOptions {
  std::string config_path;  ///< empty: the default config
  /// The config's JSON text itself (the Python module's dicts); overrides config_path.
  std::string config_text;
  std::string out;       ///< output directory (data, reproduce) or surrogate file (train)
  std::string data_dir;  ///< train: the directory `kfb data` wrote
  bool force = false;    ///< recompute the data even if the cache matches
  /// Go on when some training solves failed (train on the others). Without it kfb data exits 3
  /// and the commands that train stop before training.
  bool allow_failures = false;
  /// kfb data: keep the training grid's parts (<out>/parts) once the data set is written.
  bool keep_parts = false;
};

/// How the obstacle grid's solves are run: in this process (the default), or distributed
/// (shards, MPI: kfb/distributed-data.hpp). Must return one record per start, in start order.
using ObstacleStage =
    std::function<OpenLoopBatchResult(const OpenLoopBatch&, const std::vector<StartSpec>&)>;

/// What the pipeline's commands compute, for checkResources: the training grid's solves on the
/// configured threads, and optionally the training and the closed loops.
Workload pipelineWorkload(const Config& config, bool training, bool closed_loop);
/// kfb data: LQR-stage and obstacle-grid samples into `out` (cached: a rerun with the same
/// config reuses them). The grid's solves are checkpointed in <out>/parts as they finish, so an
/// interrupted run resumes; the parts are deleted once the data set is written (unless
/// options.keep_parts). With an `obstacle_stage`, the cache is not consulted and that stage
/// supplies the obstacle grid's results. \throws Interrupted on a signal
/// (docs/pipeline.md, "Checkpoints")
nlohmann::json runData(const PipelineOptions& options, const ObstacleStage& obstacle_stage = {});
/// kfb data --status: how many of the training grid's solves are saved for the config in `out`
/// (all if its data set is written), how many are missing.
nlohmann::json dataStatus(const PipelineOptions& options);
/// The directory kfb data writes: `out`, default results/data.
std::string dataDirectory(const PipelineOptions& options);
/// The obstacle training starts of the config (docs/benchmark.md §5), in their fixed order: the
/// grid's starts that satisfy the plant's start constraints.
std::vector<StartSpec> obstacleStarts(const Config& config, const Plant& plant);
/// The checkpoint of their solves: <data_dir>/parts, keyed to the data (dataKey).
std::unique_ptr<PartDirectory> trainingGridParts(const std::filesystem::path& data_dir,
                                                 const Config& config,
                                                 const std::vector<StartSpec>& starts,
                                                 PartDirectory::OtherKey other);
/// The open-loop optima of a study (kfb coverage, kfb robustness) from `starts` on `plant` (its
/// name `plant_name`), no samples kept, checkpointed in `dir` — keyed to the config (minus the
/// training settings), the plant and the starts; the caller deletes `dir` when the study is
/// written. \throws Interrupted on a signal
OpenLoopBatchResult studyOptima(const Config& config,
                                const Plant& plant,
                                const std::string& plant_name,
                                const std::vector<StartSpec>& starts,
                                const std::filesystem::path& dir,
                                const std::function<void(long, long)>& progress);
/// The batch that solves them (the config's tolerance, sampling and threads).
OpenLoopBatch obstacleBatch(const Config& config, const Plant& plant);
/// Everything the data depend on (config minus training and robustness settings, library
/// version), hashed: equal keys mean cached data and parts are valid.
std::string dataKey(const Config& config);
/// A cache key: `j` with the library version, hashed (FNV-1a, 16 hex digits).
std::string hashedKey(nlohmann::json j);
/// \brief The cache summary in `file` if it parses and its "cache_key" is `key`; null otherwise
/// (missing, unreadable or of another key: the cache is then computed again).
nlohmann::json cachedSummary(const std::filesystem::path& file, const std::string& key);
/// The 64-bit FNV-1a hash of `bytes` as 16 hex digits (cache keys, part checksums).
std::string fnv1aHex(const std::string& bytes);
/// A solve's record as JSON (as in data.json).
nlohmann::json recordJson(const OpenLoopRecord& record);
/// The failure message of a data summary (data.json) whose obstacle grid has failed solves:
/// how many, the first few starts and their reasons; empty if none failed.
std::string failedSolvesMessage(const nlohmann::json& data_summary);
/// kfb train: stage 1 (linear) on the LQR data, stage 2 (linear×Gaussian, γ by CV) on the
/// residual of the obstacle data; writes the surrogate file `out`.
nlohmann::json runTrain(const PipelineOptions& options);
/// Creates `dir` and its parents if missing. \throws FileError saying why it cannot
void makeDirectory(const std::filesystem::path& dir);
/// The open-loop solver options of the pipeline's solves (tolerance from the config).
OpenLoopOptionsTpl<double> openLoopOptions(const Config& config, bool with_obstacle);
/// The two-stage surrogate as kfb train makes it, from the data in `data_dir` (reused when the
/// cache matches the config, computed otherwise). \param[out] summary the data and training
/// summaries, if not null. \throws NumericalError if training solves failed and not
/// `allow_failures`
MultiStageSurrogateTpl<double> trainSurrogate(const Config& config,
                                              const std::string& data_dir,
                                              bool force,
                                              bool allow_failures,
                                              nlohmann::json* summary = nullptr);
/// The open-loop solves spent offline on a surrogate: the obstacle training starts and the
/// aggregation's solves, from the data and training summaries.
long offlineOpenLoopSolves(const nlohmann::json& data_summary, const nlohmann::json& train_summary);
/// kfb reproduce: data → train → the online tests; Table 1, Figures 2–3 and a report in `out`.
nlohmann::json runReproduce(const PipelineOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_PIPELINE_HPP_
