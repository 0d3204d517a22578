// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/feedback/surrogate-feedback-law.hpp"

namespace kfb {
template class SurrogateFeedbackLawTpl<double>;
}  // namespace kfb
