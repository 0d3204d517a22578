// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_GST_OCP_HPP_
#define KFB_OCP_GST_OCP_HPP_

#include "kfb/fem/gst-model.hpp"
#include "kfb/macros.hpp"
#include "kfb/ocp/ball-obstacle.hpp"
#include "kfb/ocp/descriptor-ocp.hpp"
#include "kfb/ocp/fwd.hpp"

namespace kfb {

/// \brief The GST benchmark's optimal control problem (docs/benchmark.md §4): the model's E, A,
/// D; the cost weights Q = diag(q_pos I, q_vel I) on positions and velocities and R = r_u I₂
/// (config `cost`); the horizon T (`horizon`); and the ball obstacle on every node not on Γ_N
/// with the exponential penalty of sharpness β (`obstacle.beta`).
template <typename Scalar>
DescriptorOcpTpl<Scalar> makeGstOcp(const GstModelTpl<Scalar>& model);
/// \brief The obstacle of the OCP: the ball of config `obstacle` watching every node not on Γ_N.
template <typename Scalar>
BallObstacleTpl<Scalar> makeGstObstacle(const GstModelTpl<Scalar>& model);
/// \brief The same ball watching every node of the body, clamped ones included (they move with
/// the gripper): to reject start states that touch the ball.
template <typename Scalar>
BallObstacleTpl<Scalar> makeGstBodyObstacle(const GstModelTpl<Scalar>& model);

}  // namespace kfb

#include "kfb/ocp/gst-ocp.hxx"

#ifdef KFB_EXPLICIT_INSTANTIATION
namespace kfb {
extern template DescriptorOcpTpl<double> makeGstOcp(const GstModelTpl<double>&);
extern template BallObstacleTpl<double> makeGstObstacle(const GstModelTpl<double>&);
extern template BallObstacleTpl<double> makeGstBodyObstacle(const GstModelTpl<double>&);
}  // namespace kfb
#endif

#endif  // KFB_OCP_GST_OCP_HPP_
