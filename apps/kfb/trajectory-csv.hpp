// SPDX-License-Identifier: BSD-3-Clause
// Trajectory CSV files: one row per time, columns t, x_0…x_{N−1}, p_0…p_{N−1}, u_0, u_1.
#ifndef KFB_CLI_TRAJECTORY_CSV_HPP_
#define KFB_CLI_TRAJECTORY_CSV_HPP_

#include <string>
#include <vector>

#include <Eigen/Core>

namespace kfb::cli {

/// \brief Writes the CSV through a temporary file renamed into place. \throws kfb::FileError
void writeTrajectoryCsv(const std::string& path,
                        const Eigen::VectorXd& t,
                        const Eigen::MatrixXd& x,
                        const Eigen::MatrixXd& p,
                        const Eigen::MatrixXd& u);

/// \brief A trajectory read back from such a CSV: t (K) and x (N × K), N from the header's
/// x-columns (p- and u-columns are skipped). \throws kfb::FileError naming the line and column.
struct TrajectoryCsv {
  Eigen::VectorXd t;
  Eigen::MatrixXd x;
};
TrajectoryCsv readTrajectoryCsv(const std::string& path);

}  // namespace kfb::cli

#endif  // KFB_CLI_TRAJECTORY_CSV_HPP_
