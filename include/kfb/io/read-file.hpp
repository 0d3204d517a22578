// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_IO_READ_FILE_HPP_
#define KFB_IO_READ_FILE_HPP_

#include <string>

namespace kfb {

/// \brief The whole contents of a file, byte for byte.
/// \param[in] path the file
/// \param[in] what what the file is, for the message (e.g. "config file")
/// \throws FileError "cannot open <what> '<path>'" or "cannot read <what> '<path>'"
std::string readFile(const std::string& path, const std::string& what);

}  // namespace kfb

#endif  // KFB_IO_READ_FILE_HPP_
