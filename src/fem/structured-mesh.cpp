// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/structured-mesh.hpp"

namespace kfb {
template class StructuredMeshTpl<double>;
}  // namespace kfb
