// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/assembler.hpp"

namespace kfb {
template class FemAssemblerTpl<double>;
}  // namespace kfb
