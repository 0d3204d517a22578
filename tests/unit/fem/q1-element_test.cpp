// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/fem/q1-element.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::PlaneStressMaterial;
using kfb::Q1Element;

Q1Element::Corners rectangle(double x0, double y0, double a, double b) {
  Q1Element::Corners c;
  c << x0, x0 + a, x0 + a, x0,  //
      y0, y0, y0 + b, y0 + b;
  return c;
}

TEST(Q1Element, UnitSquareStiffnessMatchesHandComputedValues) {
  // For the unit square, plane stress, t = 1, corners counter-clockwise from (0,0), integrating
  // the bilinear shape-function gradients by hand gives K = Y/(1−ν²)·k_pattern with the eight
  // distinct values below (e.g. K_00 = ∫ C11 (∂N1/∂x)² + C33 (∂N1/∂y)² = Y/(1−ν²)(1/3 + (1−ν)/6)).
  const double young = 100, nu = 0.3;
  const Q1Element element(PlaneStressMaterial{young, nu, 1.0, 1.0});
  const double k[8] = {0.5 - nu / 6,    0.125 + nu / 8,  -0.25 - nu / 12, -0.125 + 3 * nu / 8,
                       -0.25 + nu / 12, -0.125 - nu / 8, nu / 6,          0.125 - 3 * nu / 8};
  const int pattern[8][8] = {{0, 1, 2, 3, 4, 5, 6, 7}, {1, 0, 7, 6, 5, 4, 3, 2},
                             {2, 7, 0, 5, 6, 3, 4, 1}, {3, 6, 5, 0, 7, 2, 1, 4},
                             {4, 5, 6, 7, 0, 1, 2, 3}, {5, 4, 3, 2, 1, 0, 7, 6},
                             {6, 3, 4, 1, 2, 7, 0, 5}, {7, 2, 1, 4, 3, 6, 5, 0}};
  Q1Element::Matrix8s expected;
  for (int i = 0; i < 8; ++i)
    for (int j = 0; j < 8; ++j) expected(i, j) = young / (1 - nu * nu) * k[pattern[i][j]];
  const Q1Element::Matrix8s ke = element.stiffness(rectangle(0, 0, 1, 1));
  EXPECT_EIGEN_NEAR(ke, expected, 1e-12);
  // A few entries derived directly, e.g. K_01 = (ν + (1−ν)/2)·∫(1−y)(1−x) = Y(1+ν)/(8(1−ν²)).
  EXPECT_NEAR(ke(0, 1), young / (1 - nu * nu) * (1 + nu) / 8, 1e-12);
  EXPECT_NEAR(ke(0, 0), young / (1 - nu * nu) * (0.5 - nu / 6), 1e-12);
  EXPECT_NEAR(ke(0, 2), young / (1 - nu * nu) * (-0.25 - nu / 12), 1e-12);
  EXPECT_NEAR(ke(0, 4), young / (1 - nu * nu) * (-0.25 + nu / 12), 1e-12);
  EXPECT_NEAR(ke(0, 6), young / (1 - nu * nu) * (nu / 6), 1e-12);
}

TEST(Q1Element, StiffnessNullSpaceIsRigidMotions) {
  const Q1Element element(PlaneStressMaterial{});
  const auto corners = rectangle(0.5, -1.0, 1.5, 0.75);
  const Q1Element::Matrix8s ke = element.stiffness(corners);
  EXPECT_EIGEN_NEAR(ke, ke.transpose(), 1e-12);
  Eigen::Matrix<double, 8, 3> rigid;
  for (int a = 0; a < 4; ++a) {
    rigid.row(2 * a) << 1, 0, -corners(1, a);
    rigid.row(2 * a + 1) << 0, 1, corners(0, a);
  }
  EXPECT_EIGEN_NEAR(ke * rigid, (Eigen::Matrix<double, 8, 3>::Zero()), 1e-11);
  Eigen::SelfAdjointEigenSolver<Q1Element::Matrix8s> eig(ke);
  const auto lambda = eig.eigenvalues();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(lambda(i), 0.0, 1e-10 * lambda(7));
  EXPECT_GT(lambda(3), 1e-3 * lambda(7));  // rank 5: no spurious zero-energy mode with 2 × 2 Gauss
}

TEST(Q1Element, LinearFieldGivesConstantExactStrain) {
  // Patch test on one distorted (non-rectangular) element: u = a + G X reproduces ε = sym(G).
  Q1Element::Corners corners;
  corners << 0.0, 2.0, 2.3, -0.2,  //
      0.0, 0.1, 1.7, 1.2;
  Eigen::Matrix2d grad;
  grad << 0.3, -0.2, 0.5, 0.1;
  const Eigen::Vector2d shift(1.0, -2.0);
  Eigen::Matrix<double, 8, 1> u;
  for (int a = 0; a < 4; ++a) u.segment<2>(2 * a) = shift + grad * corners.col(a);
  const Eigen::Vector3d expected(grad(0, 0), grad(1, 1), grad(0, 1) + grad(1, 0));
  for (const double xi : {-0.9, 0.0, 0.4})
    for (const double eta : {-0.5, 0.7}) {
      const auto b = Q1Element::strainDisplacement(corners, xi, eta);
      EXPECT_EIGEN_NEAR(b * u, expected, 1e-13);
    }
}

TEST(Q1Element, RectangleConsistentMassMatchesClosedForm) {
  // Closed form for a rectangle: M = ρ t A / 36 · [[4,2,1,2],[2,4,2,1],[1,2,4,2],[2,1,2,4]] ⊗ I₂.
  const double rho = 2.5, t = 0.4, a = 1.5, b = 0.75;
  const Q1Element element(PlaneStressMaterial{100, 0.3, rho, t});
  const auto me = element.mass(rectangle(3, 1, a, b));
  Eigen::Matrix4d scalar;
  scalar << 4, 2, 1, 2, 2, 4, 2, 1, 1, 2, 4, 2, 2, 1, 2, 4;
  scalar *= rho * t * a * b / 36;
  Q1Element::Matrix8s expected = Q1Element::Matrix8s::Zero();
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      expected(2 * i, 2 * j) = expected(2 * i + 1, 2 * j + 1) = scalar(i, j);
  EXPECT_EIGEN_NEAR(me, expected, 1e-14);
  EXPECT_NEAR(me.sum(), 2 * rho * t * a * b, 1e-13);  // both directions carry the element's mass
}

TEST(Q1Element, ConstitutiveMatrixIsPlaneStress) {
  const Q1Element element(PlaneStressMaterial{210, 0.25, 1, 1});
  const double f = 210 / (1 - 0.0625);
  Eigen::Matrix3d expected;
  expected << f, f * 0.25, 0, f * 0.25, f, 0, 0, 0, f * 0.375;
  EXPECT_EIGEN_NEAR(element.constitutiveMatrix(), expected, 1e-12);
}

TEST(Q1Element, RejectsBadMaterialAndInvertedElements) {
  EXPECT_THROW(Q1Element(PlaneStressMaterial{0, 0.3, 1, 1}), kfb::InvalidArgument);
  EXPECT_THROW(Q1Element(PlaneStressMaterial{100, 0.5, 1, 1}), kfb::InvalidArgument);
  EXPECT_THROW(Q1Element(PlaneStressMaterial{100, -1.0, 1, 1}), kfb::InvalidArgument);
  EXPECT_THROW(Q1Element(PlaneStressMaterial{100, 0.3, -1, 1}), kfb::InvalidArgument);
  EXPECT_THROW(Q1Element(PlaneStressMaterial{100, 0.3, 1, 0}), kfb::InvalidArgument);
  try {
    Q1Element(PlaneStressMaterial{100, 0.7, 1, 1});
    FAIL() << "no exception";
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("material.poisson"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("(-1, 0.5)"), std::string::npos) << e.what();
  }
  const Q1Element element(PlaneStressMaterial{});
  Q1Element::Corners clockwise = rectangle(0, 0, 1, 1);
  clockwise.col(1).swap(clockwise.col(3));
  EXPECT_THROW(element.stiffness(clockwise), kfb::NumericalError);
}

}  // namespace
