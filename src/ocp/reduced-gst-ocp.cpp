// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the header).
#include "kfb/ocp/reduced-gst-ocp.hpp"

namespace kfb {
template CraigBamptonReductionTpl<double> reduceGstModel(const GstModelTpl<double>&, int);
template CraigBamptonReductionTpl<double> reduceGstModelToNeglectedEffectiveMass(
    const GstModelTpl<double>&, double);
template DescriptorOcpTpl<double> makeReducedGstOcp(const GstModelTpl<double>&,
                                                    const CraigBamptonReductionTpl<double>&);
}  // namespace kfb
