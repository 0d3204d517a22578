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

fs::path partPath(const fs::path& dir, long index, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "start-%06ld.%s", index, ext);
  return dir / "parts" / name;
}

namespace {

OpenLoopRecord recordFromJson(const json& j) {
  OpenLoopRecord r;
  const auto start = j.at("start").get<std::vector<double>>();
  if (start.size() != 4) throw FileError("a part record has no [dx, dy, vx, vy] start");
  r.start = {start[0], start[1], start[2], start[3]};
  r.converged = j.at("converged").get<bool>();
  r.status = j.at("status").get<std::string>();
  r.message = j.at("message").get<std::string>();
  r.cost = j.at("cost").get<double>();
  r.max_penetration = j.at("max_penetration").get<double>();
  r.seconds = j.at("seconds").get<double>();
  r.samples = j.at("samples").get<long>();
  return r;
}

std::string sampleBytes(const SampleSetTpl<double>& samples) {
  std::ostringstream out(std::ios::binary);
  writeSampleSet(samples, out);
  return out.str();
}

OpenLoopPart partFrom(const std::string& record_text,
                      const std::string& sample_bytes,
                      const std::string& source) {
  OpenLoopPart part;
  try {
    part.record = recordFromJson(json::parse(record_text));
  } catch (const json::exception& e) {
    throw FileError("part '" + source + "': malformed record: " + e.what());
  }
  std::istringstream in(sample_bytes, std::ios::binary);
  part.samples = readSampleSet(in, source);
  if (part.samples.size() != part.record.samples)
    throw FileError("part '" + source + "': the record counts " +
                    std::to_string(part.record.samples) + " samples, the file holds " +
                    std::to_string(part.samples.size()));
  return part;
}

std::string slurp(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open '" + path.string() + "'");
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

void appendU64(std::string& out, std::uint64_t v) {
  for (int k = 0; k < 8; ++k) out.push_back(static_cast<char>((v >> (8 * k)) & 0xff));
}

}  // namespace

void preparePartsDirectory(const fs::path& dir, const Config& config, bool force) {
  const fs::path parts = dir / "parts", key_file = parts / "config-key";
  const std::string key = dataKey(config);
  if (fs::exists(key_file)) {
    std::string old = slurp(key_file);
    while (!old.empty() && (old.back() == '\n' || old.back() == '\r')) old.pop_back();
    if (old == key) return;
    if (!force)
      throw InvalidArgument("the parts in '" + parts.string() + "' are of another config (key " +
                            old + ", this config " + key +
                            "): use another --out, or --force to discard them");
    std::error_code ec;
    fs::remove_all(parts, ec);
    if (ec) throw FileError("cannot remove '" + parts.string() + "': " + ec.message());
  }
  std::error_code ec;
  fs::create_directories(parts, ec);
  if (ec) throw FileError("cannot create '" + parts.string() + "': " + ec.message());
  writeText(key_file, key + "\n");
}

void writePart(const fs::path& dir, long index, const OpenLoopPart& part) {
  saveSampleSet(part.samples, partPath(dir, index, "kfbd").string());
  writeText(partPath(dir, index, "json"), recordJson(part.record).dump() + "\n");
}

std::optional<OpenLoopPart> readPart(const fs::path& dir, long index, const StartSpec& expected) {
  const fs::path record = partPath(dir, index, "json");
  if (!fs::exists(record)) return std::nullopt;
  OpenLoopPart part = partFrom(slurp(record), slurp(partPath(dir, index, "kfbd")), record.string());
  if (part.record.start.array() != expected.array())
    throw FileError("part '" + record.string() + "' is of start " +
                    json(part.record.start.array()).dump() + ", not of " +
                    json(expected.array()).dump() +
                    ": the parts are from another grid (a different config?)");
  return part;
}

std::optional<OpenLoopPart> readConvergedPart(const fs::path& dir,
                                              long index,
                                              const StartSpec& expected) {
  auto part = readPart(dir, index, expected);
  if (part && !part->record.converged) return std::nullopt;
  return part;
}

std::string serializePart(long index, const OpenLoopPart& part) {
  const std::string record = recordJson(part.record).dump(), samples = sampleBytes(part.samples);
  std::string out;
  appendU64(out, static_cast<std::uint64_t>(index));
  appendU64(out, record.size());
  out += record;
  appendU64(out, samples.size());
  out += samples;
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
    const std::string record = text(), samples = text();
    out[index] = partFrom(record, samples, "part " + std::to_string(index) + " (gathered)");
  }
}

json runDataShard(const PipelineOptions& options, const Shard& shard) {
  const Config config = loadConfigOrDefaults(options.config_path);
  checkResources(config, pipelineWorkload(config, false, false));
  const Plant plant = loadPlant(config);
  const fs::path dir = dataDirectory(options);
  const auto starts = obstacleStarts(config, plant);
  preparePartsDirectory(dir, config, options.force);
  std::vector<long> todo;
  long existing = 0;
  for (long i = shard.index; i < static_cast<long>(starts.size()); i += shard.count) {
    if (readConvergedPart(dir, i, starts[static_cast<std::size_t>(i)]))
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
        const std::size_t c = cursor.fetch_add(1);
        return c < todo.size() ? todo[c] : -1;
      },
      [&](long i, OpenLoopPart&& part) {
        writePart(dir, i, part);
        failed += part.record.converged ? 0 : 1;
        progress.update(++solved, static_cast<long long>(todo.size()));
      });
  json out = {{"shard", std::to_string(shard.index) + "/" + std::to_string(shard.count)},
              {"directory", dir.string()},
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
  const fs::path dir = dataDirectory(options);
  preparePartsDirectory(dir, loadConfigOrDefaults(options.config_path), false);
  const ObstacleStage from_parts = [&](const OpenLoopBatch&, const std::vector<StartSpec>& starts) {
    std::vector<OpenLoopPart> parts;
    std::vector<long> missing;
    for (long i = 0; i < static_cast<long>(starts.size()); ++i) {
      auto part = readPart(dir, i, starts[static_cast<std::size_t>(i)]);
      if (part)
        parts.push_back(std::move(*part));
      else
        missing.push_back(i);
    }
    if (!missing.empty()) {
      std::string list;
      for (std::size_t k = 0; k < missing.size() && k < 10; ++k)
        list += (k ? ", " : "") + std::to_string(missing[k]);
      throw InvalidArgument("kfb data merge: " + std::to_string(missing.size()) + " of " +
                            std::to_string(starts.size()) + " parts are missing in '" +
                            (dir / "parts").string() + "' (starts " + list +
                            (missing.size() > 10 ? ", …" : "") + "): run their shards first");
    }
    const Eigen::Index dim = parts.empty() ? 1 : parts.front().samples.inputDim();
    return OpenLoopBatch::assemble(std::move(parts), dim);
  };
  json out = runData(options, from_parts);
  out["merged_from"] = (fs::path(dataDirectory(options)) / "parts").string();
  return out;
}

bool launchedByMpi() {
  for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "MPI_LOCALNRANKS"})
    if (std::getenv(v)) return true;
  return false;
}

}  // namespace kfb::cli
