// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/open-loop-solver.hpp"

namespace kfb {
template struct OpenLoopOptionsTpl<double>;
template struct OpenLoopAttemptTpl<double>;
template struct OpenLoopResultTpl<double>;
template class OpenLoopSolverTpl<double>;
}  // namespace kfb
