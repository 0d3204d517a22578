// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory-csv.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <system_error>

#include "kfb/errors.hpp"

namespace kfb::cli {

void writeTrajectoryCsv(const std::string& path,
                        const Eigen::VectorXd& t,
                        const Eigen::MatrixXd& x,
                        const Eigen::MatrixXd& p,
                        const Eigen::MatrixXd& u) {
  const std::string temporary = path + ".tmp";
  {
    std::ofstream out(temporary);
    if (!out) throw FileError("cannot write '" + temporary + "'");
    out.precision(17);
    out << "t";
    for (Eigen::Index i = 0; i < x.rows(); ++i) out << ",x" << i;
    for (Eigen::Index i = 0; i < p.rows(); ++i) out << ",p" << i;
    for (Eigen::Index i = 0; i < u.rows(); ++i) out << ",u" << i;
    out << "\n";
    for (Eigen::Index k = 0; k < t.size(); ++k) {
      out << t(k);
      for (Eigen::Index i = 0; i < x.rows(); ++i) out << "," << x(i, k);
      for (Eigen::Index i = 0; i < p.rows(); ++i) out << "," << p(i, k);
      for (Eigen::Index i = 0; i < u.rows(); ++i) out << "," << u(i, k);
      out << "\n";
    }
    if (!out) throw FileError("cannot write '" + temporary + "'");
  }
  std::error_code ec;
  std::filesystem::rename(temporary, path, ec);
  if (ec) throw FileError("cannot rename into '" + path + "': " + ec.message());
}

}  // namespace kfb::cli
