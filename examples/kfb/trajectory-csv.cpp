// SPDX-License-Identifier: BSD-3-Clause
#include "trajectory-csv.hpp"

#include "kfb/io/atomic-file.hpp"

namespace kfb::cli {

void writeTrajectoryCsv(const std::string& path,
                        const Eigen::VectorXd& t,
                        const Eigen::MatrixXd& x,
                        const Eigen::MatrixXd& p,
                        const Eigen::MatrixXd& u) {
  writeFileAtomically(
      path,
      [&](std::ostream& out) {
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
      },
      false);
}

}  // namespace kfb::cli
