// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_VERSION_HPP_
#define KFB_VERSION_HPP_

#include "kfb/config.hpp"

namespace kfb {
/// \brief Version of the compiled library (may differ from KFB_VERSION_STRING of the headers
/// a program was compiled against if the two were mixed up).
const char* compiledVersion();
}  // namespace kfb

#endif  // KFB_VERSION_HPP_
