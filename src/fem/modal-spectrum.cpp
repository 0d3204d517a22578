// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/fem/modal-spectrum.hpp"

namespace kfb {
template struct ModalSpectrumTpl<double>;
}  // namespace kfb
