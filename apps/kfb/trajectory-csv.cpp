// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory-csv.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"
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
  std::ifstream in(path);
  if (!in) throw FileError("cannot open trajectory file '" + path + "'");
  auto fail = [&](std::size_t line, const std::string& what) {
    throw FileError("'" + path + "' line " + std::to_string(line) + ": " + what);
  };
  std::string line;
  if (!std::getline(in, line)) throw FileError("'" + path + "' is empty (no CSV header)");
  std::vector<std::string> header;
  {
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) header.push_back(f);
  }
  if (header.empty() || header[0] != "t") fail(1, "the header must start with t");
  std::size_t n = 0;
  while (n + 1 < header.size() && header[n + 1] == "x" + std::to_string(n)) ++n;
  if (n == 0) fail(1, "the header names no x columns (x0, x1, …)");
  std::vector<double> t, x;
  std::size_t number = 1;
  while (std::getline(in, line)) {
    ++number;
    if (line.empty()) continue;
    std::istringstream fields(line);
    std::string f;
    for (std::size_t c = 0; c <= n; ++c) {
      if (!std::getline(fields, f, ',')) fail(number, "fewer fields than the header");
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(f.c_str(), &end);
      if (f.empty() || *end != '\0' || errno == ERANGE || !std::isfinite(v))
        fail(number, "column " + header[c] + " = '" + f + "' is not a finite number");
      (c == 0 ? t : x).push_back(v);
    }
  }
  TrajectoryCsv out;
  out.t = Eigen::Map<const Eigen::VectorXd>(t.data(), Eigen::Index(t.size()));
  out.x = Eigen::Map<const Eigen::MatrixXd>(x.data(), Eigen::Index(n), Eigen::Index(t.size()));
  return out;
}

}  // namespace kfb::cli
