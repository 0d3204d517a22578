// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/riccati.hpp"

namespace kfb {
template struct CareSolutionTpl<double>;
template class CareSolverTpl<double>;
}  // namespace kfb
