// SPDX-License-Identifier: BSD-3-Clause
#include "distributed-data.hpp"

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "commands.hpp"
#include "config.hpp"
#include "gnuplot.hpp"
#include "kfb/data/sample-set-file.hpp"
#include "kfb/errors.hpp"
#include "progress-line.hpp"

namespace kfb::cli {

using json = nlohmann::json;
namespace fs = std::filesystem;

Shard Shard::parse(const std::string& text) {
  Shard s;
  char slash = 0, rest = 0;
  std::istringstream in(text);
  if (!(in >> s.index >> slash >> s.count) || slash != '/' || (in >> rest) || s.count < 1 ||
      s.index < 0 || s.index >= s.count)
    throw InvalidArgument("--shard = \"" + text + "\" is invalid: expected i/K with 0 <= i < K");
  return s;
}

namespace {

void appendU64(std::string& out, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

}  // namespace

std::string serializePart(long index, const OpenLoopPart& part) {
  const EncodedPart encoded = encodePart(part);
  std::string out;
  appendU64(out, static_cast<std::uint64_t>(index));
  appendU64(out, encoded.record.size());
  out += encoded.record;
  appendU64(out, encoded.samples.size());
  out += encoded.samples;
  return out;
}

void deserializeParts(const std::string& bytes, std::vector<std::optional<OpenLoopPart>>& out) {
  std::size_t at = 0;
  auto u64 = [&]() {
    if (bytes.size() - at < 8) throw FileError("gathered parts: truncated");
    std::uint64_t v = 0;
    for (int k = 0; k < 8; ++k)
      v |= std::uint64_t(static_cast<unsigned char>(bytes[at + k])) << (8 * k);
    at += 8;
    return v;
  };
  auto text = [&]() {
    const std::uint64_t n = u64();
    if (bytes.size() - at < n) throw FileError("gathered parts: truncated");
    std::string s = bytes.substr(at, n);
    at += n;
    return s;
  };
  while (at < bytes.size()) {
    const std::uint64_t index = u64();
    if (index >= out.size()) throw FileError("gathered parts: start index out of range");
    EncodedPart encoded;
    encoded.record = text();
    encoded.samples = text();
    out[index] = decodePart(encoded, "part " + std::to_string(index) + " (gathered)");
  }
}

json runDataShard(const PipelineOptions& options, const Shard& shard) {
  const Config config = loadConfigOrDefaults(options.config_path);
  checkResources(config, pipelineWorkload(config, false, false));
  const Plant plant = loadPlant(config);
  const auto starts = obstacleStarts(config, plant);
  const auto parts = trainingGridParts(
      dataDirectory(options), config, starts,
      options.force ? PartDirectory::OtherKey::kDiscard : PartDirectory::OtherKey::kRefuse);
  std::vector<long> todo;
  long existing = 0;
  for (long i = shard.index; i < static_cast<long>(starts.size()); i += shard.count) {
    if (parts->load(i))
      ++existing;
    else
      todo.push_back(i);
  }
  const OpenLoopBatch batch = obstacleBatch(config, plant);
  std::atomic<std::size_t> cursor{0};
  long failed = 0, solved = 0;
  ProgressLine progress("shard " + std::to_string(shard.index) + "/" + std::to_string(shard.count) +
                        ": open-loop solves");
  batch.runScheduled(
      starts,
      [&]() -> long {
        if (parts->stopRequested()) return -1;
        const std::size_t c = cursor.fetch_add(1);
        return c < todo.size() ? todo[c] : -1;
      },
      [&](long i, OpenLoopPart&& part) {
        parts->save(i, part);
        failed += part.record.converged ? 0 : 1;
        progress.update(++solved, static_cast<long long>(todo.size()));
      });
  if (solved < static_cast<long>(todo.size()))
    throw Interrupted("shard stopped on request: " + parts->savedReport());
  json out = {{"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)},
              {"directory", dataDirectory(options)},
              {"starts_in_shard", static_cast<long>(todo.size()) + existing},
              {"solved", solved},
              {"failed", failed},
              {"already_there", existing}};
  if (failed > 0 && !options.allow_failures)
    out[kFailureKey] = std::to_string(failed) + " of the shard's solves failed (their records " +
                       "are in the parts; a rerun retries them; --allow-failures accepts them)";
  return out;
}

json runDataMerge(const PipelineOptions& options) {
  const Config config = loadConfigOrDefaults(options.config_path);
  const fs::path dir = dataDirectory(options);
  const ObstacleStage from_parts = [&](const OpenLoopBatch&, const std::vector<StartSpec>& starts) {
    const auto parts = trainingGridParts(dir, config, starts, PartDirectory::OtherKey::kRefuse);
    std::vector<OpenLoopPart> found;
    std::vector<long> missing;
    for (long i = 0; i < static_cast<long>(starts.size()); ++i) {
      auto part = parts->read(i);
      if (part)
        found.push_back(std::move(*part));
      else
        missing.push_back(i);
    }
    if (!missing.empty()) {
      std::string list;
      for (std::size_t k = 0; k < missing.size() && k < 10; ++k)
        list += (k ? ", " : "") + std::to_string(missing[k]);
      throw InvalidArgument("kfb data merge: " + std::to_string(missing.size()) + " of " +
                            std::to_string(starts.size()) + " parts are missing in '" +
                            parts->root().string() + "' (starts " + list +
                            (missing.size() > 10 ? ", …" : "") + "): run their shards first");
    }
    const Eigen::Index dim = found.empty() ? 1 : found.front().samples.inputDim();
    return OpenLoopBatch::assemble(std::move(found), dim);
  };
  json out = runData(options, from_parts);
  out["merged_from"] = (dir / "parts").string();
  return out;
}

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace kfb::cli
