// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory-csv.hpp"

#include <fstream>
#include <string_view>

#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
#include "kfb/io/csv-fields.hpp"
#include "kfb/io/csv-writer.hpp"

namespace kfb::cli {

void writeTrajectoryCsv(const std::string& path,
                        const Eigen::VectorXd& t,
                        const Eigen::MatrixXd& x,
                        const Eigen::MatrixXd& p,
                        const Eigen::MatrixXd& u) {
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
        CsvWriter csv(out);
        csv.field("t").names("x", x.rows()).names("p", p.rows()).names("u", u.rows()).endRow();
        for (Eigen::Index k = 0; k < t.size(); ++k) {
          csv.field(t(k));
          for (Eigen::Index i = 0; i < x.rows(); ++i) csv.field(x(i, k));
          for (Eigen::Index i = 0; i < p.rows(); ++i) csv.field(p(i, k));
          for (Eigen::Index i = 0; i < u.rows(); ++i) csv.field(u(i, k));
          csv.endRow();
        }
        csv.flush();
      },
      false);
}

TrajectoryCsv readTrajectoryCsv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open trajectory file '" + path + "'");
  auto fail = [&](std::size_t line, const std::string& what) {
    throw FileError("'" + path + "' line " + std::to_string(line) + ": " + what);
  };
  std::vector<std::string> header;
  std::vector<std::string_view> fields;
  std::size_t n = 0, number = 0;
  std::vector<double> t, x;
  const bool read = forEachLine(in, [&](std::string_view line) {
    splitCsvLine(line, fields);
    if (++number == 1) {
      header.assign(fields.begin(), fields.end());
      if (header[0] != "t") fail(1, "the header must start with t");
      while (n + 1 < header.size() && header[n + 1] == "x" + std::to_string(n)) ++n;
      if (n == 0) fail(1, "the header names no x columns (x0, x1, …)");
      return;
    }
    if (isBlankCsvLine(line)) return;
    if (fields.size() < n + 1) fail(number, "fewer fields than the header");
    for (std::size_t c = 0; c <= n; ++c) {
      double v = 0;
      if (!parseCsvNumber(fields[c], v))
        fail(number,
             "column " + header[c] + " = '" + std::string(fields[c]) + "' is not a finite number");
      (c == 0 ? t : x).push_back(v);
    }
  });
  if (!read) throw FileError("'" + path + "' could not be read");
  if (number == 0) throw FileError("'" + path + "' is empty (no CSV header)");
  if (t.empty())
    return {Eigen::VectorXd(0), Eigen::MatrixXd(Eigen::Index(n), 0)};  // no Map of null
  TrajectoryCsv out;
  out.t = Eigen::Map<const Eigen::VectorXd>(t.data(), Eigen::Index(t.size()));
  out.x = Eigen::Map<const Eigen::MatrixXd>(x.data(), Eigen::Index(n), Eigen::Index(t.size()));
  return out;
}

}  // namespace kfb::cli
