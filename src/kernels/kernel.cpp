// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/kernels/kernel.hpp"

namespace kfb {
template class KernelTpl<double>;
}  // namespace kfb
