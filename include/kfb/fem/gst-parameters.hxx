// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_GST_PARAMETERS_HXX_
#define KFB_FEM_GST_PARAMETERS_HXX_

#include "kfb/fem/structured-mesh.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void GstParametersTpl<Scalar>::validate() const {
  // The classes that consume each group own its checks; constructing them validates.
  StructuredMeshTpl<Scalar>(mesh.Lx, mesh.Ly, mesh.nx, mesh.ny);
  planeStressMaterial().validate();
  requirePositive("gripper.mass", gripper.mass);
  requireNonNegative("damping.alpha", damping.alpha);
  requireNonNegative("damping.beta", damping.beta);
  requirePositive("cost.q_pos", cost.q_pos);
  requirePositive("cost.q_vel", cost.q_vel);
  requirePositive("cost.r_u", cost.r_u);
  // The same checks as BallObstacleTpl and its penalty make (ocp/), so that a model is refused
  // before it is assembled.
  requireAllFinite("obstacle.center", obstacle.center);
  requirePositive("obstacle.radius", obstacle.radius);
  requirePositive("obstacle.beta", obstacle.beta);
  requirePenaltyExponent("obstacle.beta * obstacle.radius^2",
                         obstacle.beta * obstacle.radius * obstacle.radius);
  requirePositive("horizon", horizon);
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_GST_PARAMETERS_HXX_
