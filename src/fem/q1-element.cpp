// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/q1-element.hpp"

namespace kfb {
template struct PlaneStressMaterialTpl<double>;
template class Q1ElementTpl<double>;
}  // namespace kfb
