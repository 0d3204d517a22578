// SPDX-License-Identifier: BSD-3-Clause
// kfb data beyond one process: the obstacle grid's solves as parts in <out>/parts/ (the
// checkpoint a single process keeps too: part-directory.hpp) computed by shards
// (`kfb data --shard i/K`, for job arrays) or by the ranks of an MPI job (`mpirun kfb data`),
// then merged into the data set a single process writes, bit for bit (docs/cluster.md).
#ifndef KFB_CLI_DISTRIBUTED_DATA_HPP_
#define KFB_CLI_DISTRIBUTED_DATA_HPP_

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "kfb/data/open-loop-batch.hpp"
#include "part-directory.hpp"
#include "pipeline.hpp"

namespace kfb::cli {

/// Shard i of K: the starts with index ≡ i (mod K) — interleaved, so every shard gets its share
/// of the expensive solves beside the obstacle.
struct Shard {
  long index = 0, count = 1;
  /// Parses "i/K" (0 ≤ i < K). \throws InvalidArgument naming --shard
  static Shard parse(const std::string& text);
};

/// The parts as bytes (the .json then the .kfbd content, length-prefixed) and back: how MPI ranks
/// send their parts to rank 0.
std::string serializePart(long index, const OpenLoopPart& part);
/// Appends the parts found in `bytes` to `out[index]`. \throws FileError if malformed
void deserializeParts(const std::string& bytes, std::vector<std::optional<OpenLoopPart>>& out);

/// kfb data --shard i/K: solves the shard's starts that have no part yet, writing parts.
nlohmann::json runDataShard(const PipelineOptions& options, const Shard& shard);
/// kfb data merge: the data set from the parts (all must be there) and the LQR stage; the parts
/// are deleted once it is written, unless options.keep_parts.
nlohmann::json runDataMerge(const PipelineOptions& options);

/// Whether this process was started by mpirun/mpiexec/srun of an MPI job (their environment).
bool launchedByMpi();
/// mpirun kfb data: dynamic distribution over the ranks; rank 0 returns the summary, the other
/// ranks null. Only in a build with KFB_WITH_MPI. \throws InvalidArgument otherwise
nlohmann::json runDataMpi(const PipelineOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_DISTRIBUTED_DATA_HPP_
