// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/kernels/surrogate-file.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>

#include "../io/binary-format.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"

namespace kfb {
namespace {

constexpr unsigned char kMagic[8] = {0x89, 'K', 'F', 'B', 'S', '\r', '\n', 0x1a};
constexpr std::uint64_t kMaxDim = std::uint64_t(1) << 20;
constexpr std::uint64_t kMaxStages = 1024;

using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

void writeMatrix(io::BinaryWriter& w, const Eigen::MatrixXd& m) {
  const RowMajor rows = m;
  w.f64s(rows.data(), static_cast<std::size_t>(rows.size()));
}

Eigen::MatrixXd readMatrix(io::BinaryReader& r,
                           std::uint64_t rows,
                           std::uint64_t cols,
                           const std::string& what) {
  RowMajor m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  r.f64s(m.data(), static_cast<std::size_t>(m.size()), what.c_str());
  if (!m.allFinite()) r.fail("is invalid: " + what + " contain NaN or Inf");
  return m;
}

}  // namespace

void writeSurrogate(const MultiStageSurrogateTpl<double>& surrogate,
                    std::ostream& out,
                    const std::string& coordinates) {
  if (coordinates.size() > kMaxCoordinatesTag)
    throw InvalidArgument("surrogate coordinates tag: " + std::to_string(coordinates.size()) +
                          " bytes, expected at most " + std::to_string(kMaxCoordinatesTag));
  io::BinaryWriter w(out);
  w.bytes(kMagic, sizeof kMagic);
  // The oldest version that holds the surrogate, so that files stay readable by older builds:
  // 1 without a tag or input maps, 2 with a tag, 3 with an input map.
  const bool maps = std::any_of(surrogate.stages().begin(), surrogate.stages().end(),
                                [](const auto& stage) { return stage.hasInputMap(); });
  const std::uint32_t version = maps ? 3 : coordinates.empty() ? 1 : 2;
  w.u32(version);
  w.u32(0);
  w.u64(static_cast<std::uint64_t>(surrogate.inputDim()));
  w.u64(static_cast<std::uint64_t>(surrogate.outputDim()));
  w.u64(static_cast<std::uint64_t>(surrogate.numStages()));
  if (version >= 2) {
    w.u64(coordinates.size());
    w.bytes(coordinates.data(), coordinates.size());
  }
  for (const auto& stage : surrogate.stages()) {
    w.u32(static_cast<std::uint32_t>(stage.kernel().type()));
    w.u32(0);
    w.f64(stage.kernel().gamma());
    w.u64(static_cast<std::uint64_t>(stage.numCenters()));
    if (version >= 3) {
      w.u64(static_cast<std::uint64_t>(stage.hasInputMap() ? stage.centerDim() : 0));
      if (stage.hasInputMap()) writeMatrix(w, stage.inputMap());
    }
    writeMatrix(w, stage.centers());
    writeMatrix(w, stage.coefficients());
  }
  w.finish();
}

MultiStageSurrogateTpl<double> readSurrogate(std::istream& in,
                                             const std::string& source,
                                             std::string* coordinates) {
  io::BinaryReader r(in, source, io::streamSize(in, source));
  unsigned char magic[8];
  r.bytes(magic, sizeof magic, "magic");
  if (std::memcmp(magic, kMagic, sizeof kMagic) != 0)
    r.fail("is not a KernelFeedback surrogate file (bad magic)");
  const std::uint32_t version = r.u32("format version");
  if (version < 1 || version > kSurrogateFormatVersion)
    r.fail("has surrogate format version " + std::to_string(version) +
           "; this library reads 1 to " + std::to_string(kSurrogateFormatVersion));
  if (r.u32("reserved") != 0) r.fail("is invalid: reserved header field is not 0");
  const std::uint64_t d = r.u64("input dimension"), q = r.u64("output dimension");
  if (d < 1 || d > kMaxDim || q < 1 || q > kMaxDim)
    r.fail("is invalid: dimensions " + std::to_string(d) + " -> " + std::to_string(q) +
           " outside [1, " + std::to_string(kMaxDim) + "]");
  const std::uint64_t stages = r.u64("stage count");
  if (stages > kMaxStages)
    r.fail("is invalid: " + std::to_string(stages) + " stages (at most " +
           std::to_string(kMaxStages) + ")");
  std::string tag;
  if (version >= 2) {
    // Version 2 has a tag only when it is not empty; version 3 always has the field.
    const std::uint64_t length = r.u64("coordinates tag length"), least = version == 2 ? 1 : 0;
    if (length < least || length > kMaxCoordinatesTag || length > r.payloadLeft())
      r.fail("is invalid: coordinates tag of " + std::to_string(length) + " bytes (expected " +
             std::to_string(least) + " to " + std::to_string(kMaxCoordinatesTag) +
             ", within the file)");
    tag.resize(static_cast<std::size_t>(length));
    r.bytes(tag.data(), tag.size(), "coordinates tag");
  }
  MultiStageSurrogateTpl<double> surrogate(static_cast<Eigen::Index>(d),
                                           static_cast<Eigen::Index>(q));
  for (std::uint64_t s = 0; s < stages; ++s) {
    const std::string stage = "stage " + std::to_string(s);
    const std::uint32_t type = r.u32("kernel type");
    if (type > 2)
      r.fail("is invalid: " + stage + " has kernel type " + std::to_string(type) +
             " (expected 0 linear, 1 gauss, 2 lingauss)");
    if (r.u32("reserved") != 0) r.fail("is invalid: " + stage + " reserved field is not 0");
    const double gamma = r.f64("gamma");
    const auto kernel_type = static_cast<KernelType>(type);
    if (kernel_type == KernelType::kLinear ? gamma != 0.0 : !(std::isfinite(gamma) && gamma > 0))
      r.fail("is invalid: " + stage + " has gamma = " + std::to_string(gamma) +
             (kernel_type == KernelType::kLinear ? " (expected 0 for linear)"
                                                 : " (expected finite > 0)"));
    const std::uint64_t n = r.u64("centre count");
    // With an input map (r × d) the centres have dimension r.
    const std::uint64_t map_rows = version >= 3 ? r.u64("input map rows") : 0;
    if (map_rows > kMaxDim || map_rows > r.payloadLeft() / (8 * d))
      r.fail("is invalid: " + stage + " has an input map of " + std::to_string(map_rows) +
             " rows (expected 0 to " + std::to_string(kMaxDim) + ", within the file)");
    Eigen::MatrixXd input_map = readMatrix(r, map_rows, d, stage + " input map");
    const std::uint64_t center_dim = map_rows ? map_rows : d;
    // n·(r + q)·8 bytes must be in the file: checked before allocating, without overflow.
    if (n > r.payloadLeft() / (8 * (center_dim + q)))
      r.fail("is truncated or corrupt: " + stage + " claims " + std::to_string(n) +
             " centres, more than the " + std::to_string(r.payloadLeft()) + " bytes left hold");
    Eigen::MatrixXd centers = readMatrix(r, n, center_dim, stage + " centres");
    Eigen::MatrixXd coefficients = readMatrix(r, n, q, stage + " coefficients");
    const auto kernel = KernelTpl<double>::make(kernel_type, gamma);
    if (n == 0 && map_rows == 0)
      surrogate.addStage(KernelExpansionTpl<double>(kernel, static_cast<Eigen::Index>(d),
                                                    static_cast<Eigen::Index>(q)));
    else
      surrogate.addStage(KernelExpansionTpl<double>(kernel, std::move(centers),
                                                    std::move(coefficients), std::move(input_map)));
  }
  r.finish();
  if (coordinates) *coordinates = std::move(tag);
  return surrogate;
}

void saveSurrogate(const MultiStageSurrogateTpl<double>& surrogate,
                   const std::string& path,
                   const std::string& coordinates) {
  writeFileAtomically(path,
                      [&](std::ostream& out) { writeSurrogate(surrogate, out, coordinates); });
}

MultiStageSurrogateTpl<double> loadSurrogate(const std::string& path, std::string* coordinates) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open surrogate file '" + path + "'");
  return readSurrogate(in, path, coordinates);
}

}  // namespace kfb
