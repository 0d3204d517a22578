// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/bound-constraints.hpp"

namespace kfb {
template class BoundConstraintsTpl<double>;
}  // namespace kfb
