// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/kernels/multi-stage-surrogate.hpp"

namespace kfb {
template class MultiStageSurrogateTpl<double>;
}  // namespace kfb
