// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/data/sample-set.hpp"

namespace kfb {
template struct SampleSetTpl<double>;
}  // namespace kfb
