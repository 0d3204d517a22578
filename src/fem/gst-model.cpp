// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/gst-model.hpp"

namespace kfb {
template class GstModelTpl<double>;
}  // namespace kfb
