// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/kernels/power-function.hpp"

namespace kfb {
template class PowerFunctionTpl<double>;
}  // namespace kfb
