// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/feedback/plan-tracking-law.hpp"

namespace kfb {
template class PlanTrackingLawTpl<double>;
}  // namespace kfb
