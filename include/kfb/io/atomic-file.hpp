// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_IO_ATOMIC_FILE_HPP_
#define KFB_IO_ATOMIC_FILE_HPP_

#include <functional>
#include <ostream>
#include <string>

namespace kfb {

/// \brief Writes a file so that it is never seen half-written: `body` writes to a temporary file
/// beside `path`, which is renamed onto `path` only when `body` returned and the stream is good.
/// On any failure the temporary is removed, `path` is left as it was, and the error propagates
/// (a write error as FileError naming the file).
/// \param[in] path the file to write
/// \param[in] body writes the contents to the stream it is given
/// \param[in] binary open the temporary in binary mode (else text)
void writeFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& body,
                         bool binary = true);

/// \brief The same for writers that take a file name (e.g. Eigen::saveMarket): `body` writes
/// the file it is given (a temporary beside `path`), which then replaces `path`.
void writeFileAtomicallyByName(const std::string& path,
                               const std::function<void(const std::string& temporary)>& body);

}  // namespace kfb

#endif  // KFB_IO_ATOMIC_FILE_HPP_
