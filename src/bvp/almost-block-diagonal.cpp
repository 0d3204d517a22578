// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/bvp/almost-block-diagonal.hpp"

namespace kfb {
template class AlmostBlockDiagonalSolverTpl<double>;
}  // namespace kfb
