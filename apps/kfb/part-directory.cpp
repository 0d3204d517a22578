// SPDX-License-Identifier: BSD-3-Clause
#include "part-directory.hpp"

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "gnuplot.hpp"
#include "kfb/data/sample-set-file.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/io/read-file.hpp"
#include "pipeline.hpp"

namespace kfb::cli {

using json = nlohmann::json;
namespace fs = std::filesystem;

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

// Over the record's own text and the samples: a torn write of either shows.
std::string checksum(const json& record, const std::string& samples) {
  return fnv1aHex(record.dump() + '\n' + samples);
}

void removeFile(const fs::path& path) {
  std::error_code ignored;
  fs::remove(path, ignored);
}

}  // namespace

EncodedPart encodePart(const OpenLoopPart& part) {
  std::ostringstream samples(std::ios::binary);
  writeSampleSet(part.samples, samples);
  EncodedPart encoded{{}, samples.str()};
  json record = recordJson(part.record);
  record["checksum"] = checksum(record, encoded.samples);
  encoded.record = record.dump();
  return encoded;
}

OpenLoopPart decodePart(const EncodedPart& encoded, const std::string& source) {
  OpenLoopPart part;
  try {
    json record = json::parse(encoded.record);
    const std::string sum = record.at("checksum").get<std::string>();
    record.erase("checksum");
    if (sum != checksum(record, encoded.samples))
      throw FileError("part '" + source + "': checksum mismatch (a torn or corrupt write)");
    part.record = recordFromJson(record);
  } catch (const json::exception& e) {
    throw FileError("part '" + source + "': malformed record: " + e.what());
  }
  std::istringstream in(encoded.samples, std::ios::binary);
  part.samples = readSampleSet(in, source);
  if (part.samples.size() != part.record.samples)
    throw FileError("part '" + source + "': the record counts " +
                    std::to_string(part.record.samples) + " samples, the file holds " +
                    std::to_string(part.samples.size()));
  return part;
}

PartDirectory::PartDirectory(fs::path root,
                             const std::string& key,
                             long count,
                             std::vector<StartSpec> starts,
                             OtherKey other)
    : root_(std::move(root)),
      count_(count),
      starts_(std::move(starts)),
      grace_([this] { return savedReport(); }) {
  const fs::path key_file = root_ / "config-key";
  if (fs::exists(key_file) && !holdsKey(root_, key)) {
    if (other == OtherKey::kRefuse)
      throw InvalidArgument("the parts in '" + root_.string() + "' are of another config (this " +
                            "config's key is " + key +
                            "): use another --out, or --force to discard them");
    std::cerr << "kfb: note: deleting the parts of another config in '" << root_.string() << "'\n";
    remove();
  }
  // Temporaries of an abandoned write stay until the directory goes: they may as well be those
  // of a shard writing now.
  std::error_code ec;
  fs::create_directories(root_, ec);
  if (ec) throw FileError("cannot create '" + root_.string() + "': " + ec.message());
  if (!fs::exists(key_file)) writeText(key_file, key + "\n");
}

bool PartDirectory::holdsKey(const fs::path& root, const std::string& key) {
  if (!fs::exists(root / "config-key")) return false;
  std::string old = readFile((root / "config-key").string(), "part file");
  while (!old.empty() && (old.back() == '\n' || old.back() == '\r')) old.pop_back();
  return old == key;
}

fs::path PartDirectory::partPath(const fs::path& root, long index, const char* ext) {
  char name[64];
  std::snprintf(name, sizeof name, "start-%06ld.%s", index, ext);
  return root / name;
}

std::optional<OpenLoopPart> PartDirectory::readChecked(const fs::path& root,
                                                       long index,
                                                       const std::vector<StartSpec>& starts) {
  const fs::path record = partPath(root, index, "json");
  if (!fs::exists(record)) return std::nullopt;
  OpenLoopPart part = decodePart({readFile(record.string(), "part file"),
                                  readFile(partPath(root, index, "kfbd").string(), "part file")},
                                 record.string());
  if (!starts.empty() &&
      part.record.start.array() != starts.at(static_cast<std::size_t>(index)).array())
    throw FileError("part '" + record.string() + "' is of start " +
                    json(part.record.start.array()).dump() + ", not of " +
                    json(starts[static_cast<std::size_t>(index)].array()).dump());
  return part;
}

std::optional<OpenLoopPart> PartDirectory::read(long index) {
  try {
    return readChecked(root_, index, starts_);
  } catch (const FileError& e) {
    std::cerr << "kfb: warning: " << e.what() << ": deleted, solving it again\n";
    removeFile(partPath(index, "json"));
    removeFile(partPath(index, "kfbd"));
    return std::nullopt;
  }
}

PartDirectory::Count PartDirectory::count(const fs::path& root,
                                          const std::string& key,
                                          long count,
                                          const std::vector<StartSpec>& starts) {
  Count c;
  if (!holdsKey(root, key)) return c;
  for (long i = 0; i < count; ++i) {
    try {
      const auto part = readChecked(root, i, starts);
      c.converged += part && part->record.converged ? 1 : 0;
      c.failed += part && !part->record.converged ? 1 : 0;
    } catch (const FileError&) {
      ++c.corrupt;
    }
  }
  return c;
}

std::optional<OpenLoopPart> PartDirectory::load(long index) {
  auto part = read(index);
  if (!part || !part->record.converged) return std::nullopt;
  ++saved_;
  return part;
}

void PartDirectory::save(long index, const OpenLoopPart& part) {
  const EncodedPart encoded = encodePart(part);
  writeFileAtomically(partPath(index, "kfbd").string(),
                      [&](std::ostream& out) { out << encoded.samples; });
  writeFileAtomically(
      partPath(index, "json").string(), [&](std::ostream& out) { out << encoded.record << "\n"; },
      false);
  if (part.record.converged) ++saved_;
}

std::string PartDirectory::savedReport() const {
  return std::to_string(saved()) + " of " + std::to_string(count_) + " solves saved in " +
         root_.string();
}

void removePartDirectory(const fs::path& root) {
  std::error_code ec;
  fs::remove_all(root, ec);
  if (ec) throw FileError("cannot remove '" + root.string() + "': " + ec.message());
}

void PartDirectory::remove() { removePartDirectory(root_); }

}  // namespace kfb::cli
