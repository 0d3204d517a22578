// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/state-constraints.hpp"

namespace kfb {
template class StateConstraintsTpl<double>;
}  // namespace kfb
