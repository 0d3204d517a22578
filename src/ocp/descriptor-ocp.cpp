// SPDX-License-Identifier: BSD-3-Clause
// Explicit instantiations for double (declared extern in the headers).
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/gst-ocp.hpp"

namespace kfb {
template class DescriptorOcpTpl<double>;
template DescriptorOcpTpl<double> makeGstOcp(const GstModelTpl<double>&);
template BallObstacleTpl<double> makeGstObstacle(const GstModelTpl<double>&);
template BallObstacleTpl<double> makeGstBodyObstacle(const GstModelTpl<double>&);
}  // namespace kfb
