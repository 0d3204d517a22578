// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_FEM_Q1_ELEMENT_HXX_
#define KFB_FEM_Q1_ELEMENT_HXX_

#include <cmath>

#include <Eigen/LU>

#include "kfb/errors.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {
namespace internal {

// Reference corners of the Q1 square, counter-clockwise from (−1, −1).
template <typename Scalar>
constexpr Scalar kQ1CornerXi[4] = {Scalar(-1), Scalar(1), Scalar(1), Scalar(-1)};
template <typename Scalar>
constexpr Scalar kQ1CornerEta[4] = {Scalar(-1), Scalar(-1), Scalar(1), Scalar(1)};

}  // namespace internal

template <typename Scalar>
void PlaneStressMaterialTpl<Scalar>::validate() const {
  requirePositive("material.young", young);
  using std::isfinite;
  if (!isfinite(poisson) || !(poisson > Scalar(-1)) || !(poisson < Scalar(0.5)))
    internal::throwOutOfRange("material.poisson", poisson, "a number in (-1, 0.5)");
  requirePositive("material.density", density);
  requirePositive("mesh.thickness", thickness);
}

template <typename Scalar>
Q1ElementTpl<Scalar>::Q1ElementTpl(const Material& material) : material_(material) {
  material_.validate();
}

template <typename Scalar>
typename Q1ElementTpl<Scalar>::Matrix3s Q1ElementTpl<Scalar>::constitutiveMatrix() const {
  const Scalar nu = material_.poisson;
  const Scalar factor = material_.young / (Scalar(1) - nu * nu);
  Matrix3s c;
  c << Scalar(1), nu, Scalar(0),  //
      nu, Scalar(1), Scalar(0),   //
      Scalar(0), Scalar(0), (Scalar(1) - nu) / Scalar(2);
  return factor * c;
}

template <typename Scalar>
typename Q1ElementTpl<Scalar>::Vector4s Q1ElementTpl<Scalar>::shapeFunctions(Scalar xi,
                                                                             Scalar eta) {
  Vector4s n;
  for (int a = 0; a < 4; ++a)
    n(a) = Scalar(0.25) * (Scalar(1) + internal::kQ1CornerXi<Scalar>[a] * xi) *
           (Scalar(1) + internal::kQ1CornerEta<Scalar>[a] * eta);
  return n;
}

template <typename Scalar>
typename Q1ElementTpl<Scalar>::StrainDisplacement Q1ElementTpl<Scalar>::strainDisplacement(
    const Corners& corners, Scalar xi, Scalar eta, Scalar* det_jacobian) {
  // Reference gradients: row a = (∂N_a/∂ξ, ∂N_a/∂η).
  Eigen::Matrix<Scalar, 4, 2> d_ref;
  for (int a = 0; a < 4; ++a) {
    const Scalar xa = internal::kQ1CornerXi<Scalar>[a];
    const Scalar ea = internal::kQ1CornerEta<Scalar>[a];
    d_ref(a, 0) = Scalar(0.25) * xa * (Scalar(1) + ea * eta);
    d_ref(a, 1) = Scalar(0.25) * ea * (Scalar(1) + xa * xi);
  }
  const Eigen::Matrix<Scalar, 2, 2> jacobian = corners * d_ref;  // ∂(x, y)/∂(ξ, η)
  const Scalar det = jacobian.determinant();
  if (!(det > Scalar(0)))
    throw NumericalError(
        "Q1 element is degenerate or inverted: det J = " + internal::formatValue(det) +
        " (expected > 0; corners must be "
        "counter-clockwise)");
  if (det_jacobian) *det_jacobian = det;
  const Eigen::Matrix<Scalar, 4, 2> d_phys = d_ref * jacobian.inverse();  // ∇_x N = J⁻ᵀ ∇_ξ N
  StrainDisplacement b = StrainDisplacement::Zero();
  for (int a = 0; a < 4; ++a) {
    b(0, 2 * a) = d_phys(a, 0);
    b(1, 2 * a + 1) = d_phys(a, 1);
    b(2, 2 * a) = d_phys(a, 1);
    b(2, 2 * a + 1) = d_phys(a, 0);
  }
  return b;
}

template <typename Scalar>
typename Q1ElementTpl<Scalar>::Matrix8s Q1ElementTpl<Scalar>::stiffness(
    const Corners& corners) const {
  using std::sqrt;
  const Scalar g = Scalar(1) / sqrt(Scalar(3));  // 2-point Gauss abscissa, weight 1
  const Matrix3s c = constitutiveMatrix();
  Matrix8s k = Matrix8s::Zero();
  for (const Scalar xi : {-g, g})
    for (const Scalar eta : {-g, g}) {
      Scalar det = 0;
      const StrainDisplacement b = strainDisplacement(corners, xi, eta, &det);
      k.noalias() += (material_.thickness * det) * b.transpose() * c * b;
    }
  return k;
}

template <typename Scalar>
typename Q1ElementTpl<Scalar>::Matrix8s Q1ElementTpl<Scalar>::mass(const Corners& corners) const {
  using std::sqrt;
  const Scalar g = Scalar(1) / sqrt(Scalar(3));
  Matrix8s m = Matrix8s::Zero();
  for (const Scalar xi : {-g, g})
    for (const Scalar eta : {-g, g}) {
      Scalar det = 0;
      strainDisplacement(corners, xi, eta, &det);  // for det J and the orientation check
      const Vector4s n = shapeFunctions(xi, eta);
      const Eigen::Matrix<Scalar, 4, 4> nn =
          (material_.density * material_.thickness * det) * n * n.transpose();
      for (int a = 0; a < 4; ++a)
        for (int b = 0; b < 4; ++b) {
          m(2 * a, 2 * b) += nn(a, b);
          m(2 * a + 1, 2 * b + 1) += nn(a, b);
        }
    }
  return m;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_FEM_Q1_ELEMENT_HXX_
