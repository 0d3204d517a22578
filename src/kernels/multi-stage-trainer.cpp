// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/kernels/multi-stage-trainer.hpp"

namespace kfb {
template struct StageSpecTpl<double>;
template class MultiStageTrainerTpl<double>;
}  // namespace kfb
