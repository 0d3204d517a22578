// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/bvp/boundary-conditions.hpp"

namespace kfb {
template struct SeparatedBoundaryConditionsTpl<double>;
}  // namespace kfb
