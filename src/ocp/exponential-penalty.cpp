// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/exponential-penalty.hpp"

namespace kfb {
template class ExponentialPenaltyTpl<double>;
}  // namespace kfb
