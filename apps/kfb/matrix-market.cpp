// SPDX-License-Identifier: BSD-3-Clause
#include "matrix-market.hpp"

#include <cmath>
#include <fstream>
#include <sstream>
#include <vector>

#include <unsupported/Eigen/SparseExtra>

#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"

namespace kfb::cli {
namespace {

// Entries beyond this are refused before anything is allocated for them (1.6 GB of triplets).
constexpr long long kMaxEntries = 100000000;

[[noreturn]] void malformed(const std::string& path, long line, const std::string& what) {
  throw FileError("'" + path + "' line " + std::to_string(line) + ": " + what);
}

}  // namespace

void writeMatrixMarket(const std::string& path, const Eigen::SparseMatrix<double>& m) {
  writeFileAtomicallyByName(path, [&](const std::string& temporary) {
    if (!Eigen::saveMarket(m, temporary)) throw FileError("cannot write '" + temporary + "'");
  });
}

Eigen::SparseMatrix<double> readMatrixMarket(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw FileError("cannot open Matrix Market file '" + path + "'");
  std::string line;
  long number = 1;
  if (!std::getline(in, line)) malformed(path, number, "empty file");
  std::istringstream header(line);
  std::string banner, object, format, field, symmetry;
  header >> banner >> object >> format >> field >> symmetry;
  if (banner != "%%MatrixMarket" || object != "matrix" || format != "coordinate" ||
      (field != "real" && field != "integer") || (symmetry != "general" && symmetry != "symmetric"))
    malformed(path, number,
              "expected the header '%%MatrixMarket matrix coordinate real general|symmetric'");
  while (std::getline(in, line) && (line.empty() || line[0] == '%')) ++number;
  ++number;
  long long rows = 0, cols = 0, entries = 0;
  {
    std::istringstream size(line);
    std::string rest;
    if (!(size >> rows >> cols >> entries) || (size >> rest) || rows < 1 || cols < 1 ||
        entries < 0 || rows > 1000000000 || cols > 1000000000)
      malformed(path, number, "expected the size line 'rows cols entries' with positive sizes");
  }
  if (entries > kMaxEntries)
    throw InvalidArgument("'" + path + "' has " + std::to_string(entries) +
                          " entries: more than the " + std::to_string(kMaxEntries) + " accepted");
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(static_cast<std::size_t>(symmetry == "symmetric" ? 2 * entries : entries));
  for (long long k = 0; k < entries; ++k) {
    ++number;
    if (!std::getline(in, line)) malformed(path, number, "the file ends before its entries do");
    std::istringstream entry(line);
    long long i = 0, j = 0;
    double v = 0;
    std::string rest;
    if (!(entry >> i >> j >> v) || (entry >> rest))
      malformed(path, number, "expected an entry 'row column value'");
    if (i < 1 || i > rows || j < 1 || j > cols)
      malformed(path, number,
                "index (" + std::to_string(i) + ", " + std::to_string(j) + ") outside the " +
                    std::to_string(rows) + " × " + std::to_string(cols) + " matrix");
    if (!std::isfinite(v)) malformed(path, number, "the value is not finite");
    triplets.emplace_back(int(i - 1), int(j - 1), v);
    if (symmetry == "symmetric" && i != j) triplets.emplace_back(int(j - 1), int(i - 1), v);
  }
  Eigen::SparseMatrix<double> m(static_cast<Eigen::Index>(rows), static_cast<Eigen::Index>(cols));
  m.setFromTriplets(triplets.begin(), triplets.end());
  return m;
}

}  // namespace kfb::cli
