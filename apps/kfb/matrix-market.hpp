// SPDX-License-Identifier: BSD-3-Clause
// Matrix Market files (coordinate, real, general or symmetric) for kfb model --export and the
// import of a user's system (config model.matrix_market).
#ifndef KFB_CLI_MATRIX_MARKET_HPP_
#define KFB_CLI_MATRIX_MARKET_HPP_

#include <string>

#include <Eigen/SparseCore>

namespace kfb::cli {

/// \brief Writes `m` with 17 significant digits (a lossless round trip), atomically.
/// \throws kfb::FileError
void writeMatrixMarket(const std::string& path, const Eigen::SparseMatrix<double>& m);
/// \brief Reads a coordinate real matrix; a symmetric one is expanded. Every malformed line,
/// index out of range, non-finite value or missing entry is an error naming the file and line.
/// \throws kfb::FileError (unreadable, malformed), kfb::InvalidArgument (more than 10⁸ entries)
Eigen::SparseMatrix<double> readMatrixMarket(const std::string& path);

}  // namespace kfb::cli

#endif  // KFB_CLI_MATRIX_MARKET_HPP_
