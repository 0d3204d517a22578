// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/ball-obstacle.hpp"

namespace kfb {
template class BallObstacleTpl<double>;
}  // namespace kfb
