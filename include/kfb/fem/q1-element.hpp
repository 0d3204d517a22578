// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_Q1_ELEMENT_HPP_
#define KFB_FEM_Q1_ELEMENT_HPP_

#include <Eigen/Core>

#include "kfb/fem/fwd.hpp"
#include "kfb/macros.hpp"

namespace kfb {

/// \brief Isotropic linear-elastic material in plane stress, with the body's thickness.
template <typename Scalar_>
struct PlaneStressMaterialTpl {
  using Scalar = Scalar_;
  Scalar young = Scalar(100);    ///< Young's modulus Y (> 0); config key `material.young`
  Scalar poisson = Scalar(0.3);  ///< Poisson ratio ν ∈ (−1, 0.5); config key `material.poisson`
  Scalar density = Scalar(1);    ///< mass density ρ (> 0); config key `material.density`
  Scalar thickness = Scalar(1);  ///< out-of-plane thickness t (> 0); config key `mesh.thickness`

  /// \throws InvalidArgument naming the offending config key.
  void validate() const;
};

/// \brief Bilinear quadrilateral (Q1) element for plane-stress elasticity.
///
/// Element dofs are ordered (u_x, u_y) per corner, corners counter-clockwise:
/// [u_1x, u_1y, u_2x, u_2y, u_3x, u_3y, u_4x, u_4y]. Stiffness and consistent mass use 2 × 2
/// Gauss quadrature, which is exact for both on parallelograms (docs/math/fem.md).
template <typename Scalar_>
class Q1ElementTpl {
 public:
  using Scalar = Scalar_;
  using Material = PlaneStressMaterialTpl<Scalar>;
  using Corners = Eigen::Matrix<Scalar, 2, 4>;
  using Matrix3s = Eigen::Matrix<Scalar, 3, 3>;
  using Matrix8s = Eigen::Matrix<Scalar, 8, 8>;
  using StrainDisplacement = Eigen::Matrix<Scalar, 3, 8>;
  using Vector4s = Eigen::Matrix<Scalar, 4, 1>;

  /// \throws InvalidArgument if the material is out of range.
  explicit Q1ElementTpl(const Material& material);

  /// \brief Plane-stress constitutive matrix Y/(1−ν²)·[[1, ν, 0], [ν, 1, 0], [0, 0, (1−ν)/2]]
  /// mapping Voigt strain (ε_xx, ε_yy, γ_xy) to stress (σ_xx, σ_yy, σ_xy).
  Matrix3s constitutiveMatrix() const;

  /// \brief Element stiffness ∫ Bᵀ C B t dA (8 × 8).
  /// \param[in] corners corner positions (2 × 4), counter-clockwise.
  /// \throws NumericalError if the element is degenerate or inverted (det J ≤ 0).
  Matrix8s stiffness(const Corners& corners) const;

  /// \brief Consistent element mass ∫ ρ t Nᵀ N dA (8 × 8).
  Matrix8s mass(const Corners& corners) const;

  /// \brief Shape function values N_a(ξ, η) on the reference square [−1, 1]².
  static Vector4s shapeFunctions(Scalar xi, Scalar eta);

  /// \brief Strain-displacement matrix B (3 × 8) at reference point (ξ, η); optionally det J.
  static StrainDisplacement strainDisplacement(const Corners& corners,
                                               Scalar xi,
                                               Scalar eta,
                                               Scalar* det_jacobian = nullptr);

  const Material& material() const { return material_; }

 private:
  Material material_;
};

}  // namespace kfb

#include "kfb/fem/q1-element.hxx"
KFB_DECLARE_EXTERN_TEMPLATE_STRUCT(kfb::PlaneStressMaterialTpl)
KFB_DECLARE_EXTERN_TEMPLATE_CLASS(kfb::Q1ElementTpl)

#endif  // KFB_FEM_Q1_ELEMENT_HPP_
