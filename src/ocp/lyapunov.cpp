// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/lyapunov.hpp"

namespace kfb {
template class LyapunovSolverTpl<double>;
}  // namespace kfb
