// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/feedback/box-limited-feedback-law.hpp"

namespace kfb {
template class BoxLimitedFeedbackLawTpl<double>;
}  // namespace kfb
