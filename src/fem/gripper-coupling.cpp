// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/gripper-coupling.hpp"

namespace kfb {
template class GripperCouplingTpl<double>;
}  // namespace kfb
