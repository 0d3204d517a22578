// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/fem/assembler.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::FemAssembler;
using kfb::PlaneStressMaterial;
using kfb::Q1Element;
using kfb::StructuredMesh;

struct Fixture : ::testing::Test {
  StructuredMesh mesh{3.0, 2.0, 3, 2};
  PlaneStressMaterial material{100.0, 0.3, 1.0, 1.0};
  Q1Element element{material};
  Eigen::MatrixXd k = Eigen::MatrixXd(FemAssembler::stiffness(mesh, element));
  Eigen::MatrixXd m = Eigen::MatrixXd(FemAssembler::mass(mesh, element));

  // Nodal field u(X) = shift + G X (a linear displacement field).
  Eigen::VectorXd linearField(const Eigen::Vector2d& shift, const Eigen::Matrix2d& g) const {
    Eigen::VectorXd u(2 * mesh.numNodes());
    for (int n = 0; n < mesh.numNodes(); ++n)
      u.segment<2>(2 * n) = shift + g * mesh.nodePosition(n);
    return u;
  }
};

using Assembler = Fixture;

TEST_F(Assembler, StiffnessIsSymmetricPsdWithExactlyThreeRigidModes) {
  EXPECT_EIGEN_NEAR(k, k.transpose(), 1e-12);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(k, Eigen::EigenvaluesOnly);
  const auto lambda = eig.eigenvalues();
  const double scale = lambda.maxCoeff();
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(lambda(i), 0.0, 1e-10 * scale);
  EXPECT_GT(lambda(3), 1e-4 * scale);
}

TEST_F(Assembler, TranslationsAndInfinitesimalRotationAreInTheNullSpace) {
  Eigen::Matrix2d rotation;
  rotation << 0, -1, 1, 0;  // δθ × X
  for (const auto& u :
       {linearField({1, 0}, Eigen::Matrix2d::Zero()), linearField({0, 1}, Eigen::Matrix2d::Zero()),
        linearField({0, 0}, rotation)})
    EXPECT_LT((k * u).cwiseAbs().maxCoeff(), 1e-11 * k.cwiseAbs().maxCoeff());
}

TEST_F(Assembler, PatchTestLinearFieldHasNoInteriorResidual) {
  // A linear field is in the Q1 space, so the discrete internal force K u vanishes at interior
  // nodes (the boundary forces are the tractions σ·n of the constant stress).
  Eigen::Matrix2d g;
  g << 0.02, -0.01, 0.03, -0.015;
  const Eigen::VectorXd f = k * linearField({0.1, -0.2}, g);
  for (int i = 1; i < mesh.nx(); ++i)
    for (int j = 1; j < mesh.ny(); ++j) {
      const int n = mesh.nodeId(i, j);
      EXPECT_LT(f.segment<2>(2 * n).norm(), 1e-12) << "interior node " << n;
    }
  // The boundary forces are not all zero: the field is strained.
  EXPECT_GT(f.norm(), 1e-3);
  // Global equilibrium: the nodal forces of a linear field add up to zero.
  double fx = 0, fy = 0;
  for (int n = 0; n < mesh.numNodes(); ++n) {
    fx += f(2 * n);
    fy += f(2 * n + 1);
  }
  EXPECT_NEAR(fx, 0.0, 1e-12);
  EXPECT_NEAR(fy, 0.0, 1e-12);
}

TEST_F(Assembler, MassIsSpdAndCarriesTheBodyMass) {
  EXPECT_EIGEN_NEAR(m, m.transpose(), 1e-14);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(m, Eigen::EigenvaluesOnly);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);
  const Eigen::VectorXd ex = linearField({1, 0}, Eigen::Matrix2d::Zero());
  const double body_mass = material.density * material.thickness * mesh.lx() * mesh.ly();
  EXPECT_NEAR(ex.dot(m * ex), body_mass, 1e-12);
}

TEST_F(Assembler, StiffnessEnergyOfUniformStretchIsAnalytic) {
  // u = (ε x, 0): strain energy ½ uᵀKu = ½ ∫ εᵀCε dV = ½ C11 ε² · t · Lx · Ly.
  const double eps = 0.01;
  Eigen::Matrix2d g = Eigen::Matrix2d::Zero();
  g(0, 0) = eps;
  const Eigen::VectorXd u = linearField({0, 0}, g);
  const double c11 = material.young / (1 - material.poisson * material.poisson);
  EXPECT_NEAR(0.5 * u.dot(k * u), 0.5 * c11 * eps * eps * mesh.lx() * mesh.ly(), 1e-12);
}

}  // namespace
