// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/gst-parameters.hpp"

namespace kfb {
template struct GstParametersTpl<double>;
}  // namespace kfb
