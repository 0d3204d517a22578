// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/descriptor-lu.hpp"

namespace kfb {
template class DescriptorLuTpl<double>;
}  // namespace kfb
