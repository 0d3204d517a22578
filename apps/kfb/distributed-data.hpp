// SPDX-License-Identifier: BSD-3-Clause
// kfb data beyond one process: the obstacle grid's solves split into parts — one pair of files
// per start in <out>/parts/ — computed by shards (`kfb data --shard i/K`, for job arrays) or by
// the ranks of an MPI job (`mpirun kfb data`), then merged into the data set a single process
// writes, bit for bit (docs/cluster.md).
#ifndef KFB_CLI_DISTRIBUTED_DATA_HPP_
#define KFB_CLI_DISTRIBUTED_DATA_HPP_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kfb/data/open-loop-batch.hpp"
#include "pipeline.hpp"

namespace kfb::cli {

/// Shard i of K: the starts with index ≡ i (mod K) — interleaved, so every shard gets its share
/// of the expensive solves beside the obstacle.
struct Shard {
  long index = 0, count = 1;
  /// Parses "i/K" (0 ≤ i < K). \throws InvalidArgument naming --shard
  static Shard parse(const std::string& text);
};

/// The part files of start `index`: <dir>/parts/start-<index>.kfbd (its samples) and .json (its
/// record, written last: a part is complete when its .json exists).
std::filesystem::path partPath(const std::filesystem::path& dir, long index, const char* ext);
/// Creates <dir>/parts for the config, or checks that the parts there are of the same config
/// (its data cache key in parts/config-key); `force` deletes parts of another config instead.
/// \throws InvalidArgument when they are of another config and not `force`
void preparePartsDirectory(const std::filesystem::path& dir, const Config& config, bool force);
/// Writes a part (atomically, samples first). \throws FileError
void writePart(const std::filesystem::path& dir, long index, const OpenLoopPart& part);
/// Reads a complete part, or nothing if its record is missing. \throws FileError if corrupt
std::optional<OpenLoopPart> readPart(const std::filesystem::path& dir,
                                     long index,
                                     const StartSpec& expected);
/// The part a resumed run keeps: a complete part whose solve converged. A failed solve's part
/// is not kept (nothing if missing or failed): the rerun solves that start again, so that a
/// failure of an interrupted or overloaded run does not stick.
std::optional<OpenLoopPart> readConvergedPart(const std::filesystem::path& dir,
                                              long index,
                                              const StartSpec& expected);
/// The parts as bytes (the .json then the .kfbd content, length-prefixed) and back: how MPI ranks
/// send their parts to rank 0.
std::string serializePart(long index, const OpenLoopPart& part);
/// Appends the parts found in `bytes` to `out[index]`. \throws FileError if malformed
void deserializeParts(const std::string& bytes, std::vector<std::optional<OpenLoopPart>>& out);

/// kfb data --shard i/K: solves the shard's starts that have no part yet, writing parts.
nlohmann::json runDataShard(const PipelineOptions& options, const Shard& shard);
/// kfb data merge: the data set from the parts (all must be there) and the LQR stage.
nlohmann::json runDataMerge(const PipelineOptions& options);

/// Whether this process was started by mpirun/mpiexec/srun of an MPI job (their environment).
bool launchedByMpi();
/// mpirun kfb data: dynamic distribution over the ranks; rank 0 returns the summary, the other
/// ranks null. Only in a build with KFB_WITH_MPI. \throws InvalidArgument otherwise
nlohmann::json runDataMpi(const PipelineOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_DISTRIBUTED_DATA_HPP_
