// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/reduced-ball-obstacle.hpp"

namespace kfb {
template class ReducedBallObstacleTpl<double>;
}  // namespace kfb
