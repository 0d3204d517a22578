// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/version.hpp"

namespace kfb {
const char* compiledVersion() { return KFB_VERSION_STRING; }
}  // namespace kfb
