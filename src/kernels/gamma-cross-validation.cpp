// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/kernels/gamma-cross-validation.hpp"

namespace kfb {
template class GammaCrossValidationTpl<double>;
}  // namespace kfb
