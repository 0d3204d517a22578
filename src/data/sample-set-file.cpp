// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/sample-set-file.hpp"

#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>
#include <string_view>
#include <vector>

#include "../io/binary-format.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/io/csv-fields.hpp"
#include "kfb/io/csv-writer.hpp"

namespace kfb {
namespace {

constexpr unsigned char kMagic[8] = {0x89, 'K', 'F', 'B', 'D', '\r', '\n', 0x1a};
constexpr std::uint64_t kMaxDim = std::uint64_t(1) << 20;
using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

bool endsWith(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() &&
         s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

// The bytes left in a seekable stream (0 if it is not: then nothing is reserved ahead).
std::size_t bytesLeft(std::istream& in) {
  const auto here = in.tellg();
  if (here < 0) return in.clear(), 0;
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  if (end < 0 || !in) return in.clear(), 0;
  return static_cast<std::size_t>(end - here);
}

// Version 1 checksums bytes, version 2 64-bit words (the same FNV-1a, 8× fewer multiplies).
io::Checksum::Kind checksumOf(std::uint32_t version) {
  return version == 1 ? io::Checksum::Kind::kBytes : io::Checksum::Kind::kWords;
}

}  // namespace

void writeSampleSet(const SampleSetTpl<double>& samples, std::ostream& out, std::uint32_t version) {
  if (version != 1 && version != 2)
    throw InvalidArgument("sample-set format version " + std::to_string(version) +
                          ": expected 1 or 2");
  samples.validate();
  io::BinaryWriter w(out, checksumOf(version));
  w.bytes(kMagic, sizeof kMagic);
  w.u32(version);
  w.u32(0);
  w.u64(static_cast<std::uint64_t>(samples.size()));
  w.u64(static_cast<std::uint64_t>(samples.inputDim()));
  w.u64(static_cast<std::uint64_t>(samples.outputDim()));
  for (long long id : samples.trajectory) w.i64(id);
  w.f64s(samples.time.data(), static_cast<std::size_t>(samples.time.size()));
  const RowMajor x = samples.x, y = samples.y;
  w.f64s(x.data(), static_cast<std::size_t>(x.size()));
  w.f64s(y.data(), static_cast<std::size_t>(y.size()));
  w.finish();
}

SampleSetTpl<double> readSampleSet(std::istream& in, const std::string& source) {
  // Both checksums over the header, until its version says which the file has.
  io::BinaryReader r(in, source, io::streamSize(in, source), io::Checksum());
  unsigned char magic[8];
  r.bytes(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    r.fail("is not a KernelFeedback sample-set file (bad magic)");
  const std::uint32_t version = r.u32("format version");
  if (version != 1 && version != 2)
    r.fail("has sample-set format version " + std::to_string(version) +
           "; this library reads 1 and 2");
  r.useChecksum(checksumOf(version));
  if (r.u32("reserved") != 0) r.fail("is invalid: reserved header field is not 0");
  const std::uint64_t n = r.u64("sample count"), d = r.u64("input dimension"),
                      q = r.u64("output dimension");
  if (d < 1 || d > kMaxDim || q < 1 || q > kMaxDim)
    r.fail("is invalid: dimensions " + std::to_string(d) + " -> " + std::to_string(q) +
           " outside [1, " + std::to_string(kMaxDim) + "]");
  if (n > r.payloadLeft() / (8 * (2 + d + q)))
    r.fail("is truncated or corrupt: it claims " + std::to_string(n) + " samples, more than the " +
           std::to_string(r.payloadLeft()) + " bytes left hold");
  auto samples =
      SampleSetTpl<double>::empty(static_cast<Eigen::Index>(d), static_cast<Eigen::Index>(q));
  samples.trajectory.resize(static_cast<std::size_t>(n));
  for (auto& id : samples.trajectory) id = r.i64("trajectory id");
  samples.time.resize(static_cast<Eigen::Index>(n));
  r.f64s(samples.time.data(), static_cast<std::size_t>(n), "times");
  RowMajor x(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(d));
  RowMajor y(static_cast<Eigen::Index>(n), static_cast<Eigen::Index>(q));
  r.f64s(x.data(), static_cast<std::size_t>(x.size()), "x");
  r.f64s(y.data(), static_cast<std::size_t>(y.size()), "y");
  r.finish();
  samples.x = x;
  samples.y = y;
  if (!samples.time.allFinite() || !samples.x.allFinite() || !samples.y.allFinite())
    r.fail("is invalid: it contains NaN or Inf values");
  return samples;
}

void saveSampleSet(const SampleSetTpl<double>& samples, const std::string& path) {
  samples.validate();
  writeFileAtomically(path, [&](std::ostream& out) { writeSampleSet(samples, out); });
}

SampleSetTpl<double> loadSampleSet(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open sample-set file '" + path + "'");
  return readSampleSet(in, path);
}

void writeSampleSetCsv(const SampleSetTpl<double>& samples, std::ostream& out) {
  samples.validate();
  CsvWriter csv(out);
  csv.field("trajectory").field("t").names("x", samples.inputDim());
  csv.names("y", samples.outputDim()).endRow();
  for (Eigen::Index i = 0; i < samples.size(); ++i) {
    csv.field(samples.trajectory[static_cast<std::size_t>(i)]).field(samples.time(i));
    for (Eigen::Index j = 0; j < samples.inputDim(); ++j) csv.field(samples.x(i, j));
    for (Eigen::Index j = 0; j < samples.outputDim(); ++j) csv.field(samples.y(i, j));
    csv.endRow();
  }
  csv.flush();
}

SampleSetTpl<double> readSampleSetCsv(std::istream& in, const std::string& source) {
  auto fail = [&](std::size_t line, const std::string& message) -> void {
    throw FileError("'" + source + "' line " + std::to_string(line) + ": " + message);
  };
  std::vector<std::string> header;
  std::vector<std::string_view> fields;
  Eigen::Index d = 0, q = 0;
  auto readHeader = [&](std::string_view line) {
    splitCsvLine(line, fields);
    header.assign(fields.begin(), fields.end());
    if (header.size() < 4 || header[0] != "trajectory" || header[1] != "t")
      fail(1, "the header must start with trajectory,t and name columns x0… and y0…");
    for (std::size_t c = 2; c < header.size(); ++c) {
      const std::string expected_x = "x" + std::to_string(d), expected_y = "y" + std::to_string(q);
      if (q == 0 && header[c] == expected_x)
        ++d;
      else if (header[c] == expected_y)
        ++q;
      else
        fail(1, "column " + std::to_string(c + 1) + " is '" + header[c] + "', expected '" +
                    (q == 0 ? expected_x + "' or '" : std::string()) + expected_y + "'");
    }
    if (d < 1 || q < 1) fail(1, "the header names no x or no y columns");
  };

  std::vector<long long> ids;
  std::vector<double> values;  // t, x, y per sample
  std::size_t number = 0;
  const std::size_t size = bytesLeft(in);
  const bool read = forEachLine(in, [&](std::string_view line) {
    if (++number == 1) return readHeader(line);
    if (isBlankCsvLine(line)) return;
    splitCsvLine(line, fields);
    if (ids.empty() && size > 0) {  // as many lines as the first one's length suggests, +10 %
      const std::size_t lines = size / (line.size() + 1) * 11 / 10 + 16;
      ids.reserve(lines);
      values.reserve(lines * (header.size() - 1));
    }
    if (fields.size() != header.size())
      fail(number, std::to_string(fields.size()) + " fields, the header has " +
                       std::to_string(header.size()));
    long long id = 0;
    if (!parseCsvNumber(fields[0], id))
      fail(number, "trajectory id '" + std::string(fields[0]) + "' is not an integer");
    ids.push_back(id);
    for (std::size_t c = 1; c < fields.size(); ++c) {
      double v = 0;
      if (!parseCsvNumber(fields[c], v))
        fail(number,
             "column " + header[c] + " = '" + std::string(fields[c]) + "' is not a finite number");
      values.push_back(v);
    }
  });
  if (!read) throw FileError("'" + source + "' could not be read");
  if (number == 0) throw FileError("'" + source + "' is empty (no CSV header)");
  const Eigen::Index n = static_cast<Eigen::Index>(ids.size());
  auto samples = SampleSetTpl<double>::empty(d, q);
  if (n == 0) return samples;  // a header alone is an empty set (and no Map of a null pointer)
  const Eigen::Map<const RowMajor> table(values.data(), n, 1 + d + q);
  samples.trajectory = std::move(ids);
  samples.time = table.col(0);
  samples.x = table.middleCols(1, d);
  samples.y = table.rightCols(q);
  return samples;
}

void saveSampleSetCsv(const SampleSetTpl<double>& samples, const std::string& path) {
  samples.validate();
  writeFileAtomically(
      path, [&](std::ostream& out) { writeSampleSetCsv(samples, out); }, false);
}

SampleSetTpl<double> loadSampleSetCsv(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot open sample-set file '" + path + "'");
  return readSampleSetCsv(in, path);
}

SampleSetTpl<double> loadSampleSetAuto(const std::string& path) {
  return endsWith(path, ".csv") ? loadSampleSetCsv(path) : loadSampleSet(path);
}

void saveSampleSetAuto(const SampleSetTpl<double>& samples, const std::string& path) {
  if (endsWith(path, ".csv"))
    saveSampleSetCsv(samples, path);
  else
    saveSampleSet(samples, path);
}

}  // namespace kfb
