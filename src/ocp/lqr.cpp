// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/lqr.hpp"

namespace kfb {
template class LqrTpl<double>;
}  // namespace kfb
