// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/craig-bampton-reduction.hpp"

namespace kfb {
template class CraigBamptonReductionTpl<double>;
}  // namespace kfb
