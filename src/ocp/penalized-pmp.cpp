// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/penalized-pmp.hpp"

namespace kfb {
template class PenalizedPmpProblemTpl<double>;
}  // namespace kfb
