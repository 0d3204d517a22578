// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_GST_PARAMETERS_HPP_
#define KFB_FEM_GST_PARAMETERS_HPP_

#include <Eigen/Core>

#include "kfb/fem/fwd.hpp"
#include "kfb/fem/q1-element.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Every number of the gripper–soft-tissue benchmark (docs/benchmark.md), with the spec's
/// defaults. Member names follow the config keys (docs/config.md): `mesh.nx` is `mesh.nx`.
template <typename Scalar_>
struct GstParametersTpl {
  using Scalar = Scalar_;
  using Vector2s = Eigen::Matrix<Scalar, 2, 1>;

  struct Mesh {
    Scalar Lx = Scalar(3);         ///< domain width (> 0)
    Scalar Ly = Scalar(2);         ///< domain height (> 0)
    int nx = 3;                    ///< elements along x (>= 1)
    int ny = 2;                    ///< elements along y (>= 1)
    Scalar thickness = Scalar(1);  ///< out-of-plane thickness (> 0)
  } mesh;
  struct Material {
    Scalar young = Scalar(100);    ///< Young's modulus (> 0)
    Scalar poisson = Scalar(0.3);  ///< Poisson ratio, in (−1, 0.5)
    Scalar density = Scalar(1);    ///< mass density (> 0)
  } material;
  struct Gripper {
    Scalar mass = Scalar(1);  ///< gripper mass m_s (> 0)
  } gripper;
  struct Damping {
    Scalar alpha = Scalar(0.1);  ///< Rayleigh mass coefficient α_R (>= 0)
    Scalar beta = Scalar(0.05);  ///< Rayleigh stiffness coefficient β_R (>= 0)
  } damping;
  struct Cost {
    Scalar q_pos = Scalar(1);  ///< weight of displacements in Q (> 0)
    Scalar q_vel = Scalar(1);  ///< weight of velocities in Q (> 0)
    Scalar r_u = Scalar(0.1);  ///< control weight, R = r_u·I₂ (> 0)
  } cost;
  struct Obstacle {
    Vector2s center = Vector2s(Scalar(5), Scalar(-1.5));  ///< ball centre c_ob (finite)
    Scalar radius = Scalar(2);                            ///< ball radius r_ob (> 0)
    Scalar beta = Scalar(10);                             ///< penalty β (> 0, β·r_ob² ≤ 300)
  } obstacle;
  Scalar horizon = Scalar(22);  ///< optimal-control horizon T (> 0)

  /// \brief The material law of the body (thickness comes from `mesh.thickness`).
  PlaneStressMaterialTpl<Scalar> planeStressMaterial() const {
    return {material.young, material.poisson, material.density, mesh.thickness};
  }

  /// \brief Checks every range. \throws InvalidArgument naming the config key.
  void validate() const;
};

}  // namespace kfb

#include "kfb/fem/gst-parameters.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::GstParametersTpl)

#endif  // KFB_FEM_GST_PARAMETERS_HPP_
