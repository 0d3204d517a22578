// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/kernels/vkoga.hpp"

namespace kfb {
template struct VkogaOptionsTpl<double>;
template class VkogaTpl<double>;
}  // namespace kfb
