// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/bvp/bvp-solution.hpp"

namespace kfb {
template struct BvpSolutionTpl<double>;
}  // namespace kfb
