// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/fem/gst-model.hpp"

#include <gtest/gtest.h>
#include <Eigen/Eigenvalues>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::GstModel;
using kfb::GstParameters;

GstParameters meshOf(int nx, int ny) {
  GstParameters p;
  p.mesh.nx = nx;
  p.mesh.ny = ny;
  return p;
}

TEST(GstModel, DimensionsFollowTheSpec) {
  // N = 2·n_q, n_q = 2·n_free + 2, n_free = (nx+1)·ny.
  for (const auto& [nx, ny, n] : {std::tuple{3, 2, 36}, {6, 4, 116}, {12, 8, 420}, {1, 1, 12}}) {
    const GstModel model(meshOf(nx, ny));
    EXPECT_EQ(model.stateDim(), n) << nx << " × " << ny;
    EXPECT_EQ(model.numFreeNodes(), (nx + 1) * ny);
    EXPECT_EQ(model.numReducedDofs(), 2 * model.numFreeNodes() + 2);
    EXPECT_EQ(model.obstacleNodes().dofs.size(), std::size_t(model.numFreeNodes()));
    EXPECT_EQ(model.bodyNodes().dofs.size(), std::size_t(model.mesh().numNodes()));
  }
}

TEST(GstModel, TotalMassIsBodyPlusGripper) {
  GstParameters p;
  EXPECT_NEAR(GstModel(p).totalMass(), 7.0, 1e-12);
  p.material.density = 2.0;
  p.mesh.thickness = 0.5;
  p.gripper.mass = 3.0;
  p.mesh.nx = 5;
  EXPECT_NEAR(GstModel(p).totalMass(), 2.0 * 0.5 * 3 * 2 + 3.0, 1e-12);
}

TEST(GstModel, CoupledStiffnessHasOnlyTheTwoGripperTranslationsAsRigidModes) {
  const GstModel model;
  const Eigen::MatrixXd k = Eigen::MatrixXd(model.stiffnessGS());
  const Eigen::MatrixXd m = Eigen::MatrixXd(model.massGS());
  EXPECT_EIGEN_NEAR(k, k.transpose(), 1e-12);
  EXPECT_EIGEN_NEAR(m, m.transpose(), 1e-14);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> ek(k, Eigen::EigenvaluesOnly);
  const double scale = ek.eigenvalues().maxCoeff();
  EXPECT_NEAR(ek.eigenvalues()(0), 0, 1e-10 * scale);
  EXPECT_NEAR(ek.eigenvalues()(1), 0, 1e-10 * scale);
  EXPECT_GT(ek.eigenvalues()(2), 1e-4 * scale);  // rotation is no longer free: Γ_N is clamped
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> em(m, Eigen::EigenvaluesOnly);
  EXPECT_GT(em.eigenvalues().minCoeff(), 0.0);
  // Rigid translations of q (all entries equal) are in the null space of K_GS.
  const Eigen::VectorXd x0 = model.startState(1.0, -2.0, 0, 0);
  EXPECT_LT((k * x0.head(model.numReducedDofs())).norm(), 1e-11 * scale);
}

TEST(GstModel, FirstOrderBlocksAreAssembledAsSpecified) {
  const GstModel model;
  const int nq = model.numReducedDofs();
  const Eigen::MatrixXd e = Eigen::MatrixXd(model.E());
  const Eigen::MatrixXd a = Eigen::MatrixXd(model.A());
  const Eigen::MatrixXd d = Eigen::MatrixXd(model.D());
  const Eigen::MatrixXd m = Eigen::MatrixXd(model.massGS());
  const Eigen::MatrixXd k = Eigen::MatrixXd(model.stiffnessGS());
  const GstParameters p;
  EXPECT_EIGEN_NEAR(e.topLeftCorner(nq, nq), Eigen::MatrixXd::Identity(nq, nq), 0);
  EXPECT_EIGEN_NEAR(e.bottomRightCorner(nq, nq), m, 0);
  EXPECT_EIGEN_NEAR(e.topRightCorner(nq, nq), Eigen::MatrixXd::Zero(nq, nq), 0);
  EXPECT_EIGEN_NEAR(a.topLeftCorner(nq, nq), Eigen::MatrixXd::Zero(nq, nq), 0);
  EXPECT_EIGEN_NEAR(a.topRightCorner(nq, nq), Eigen::MatrixXd::Identity(nq, nq), 0);
  EXPECT_EIGEN_NEAR(a.bottomLeftCorner(nq, nq), -k, 1e-14);
  EXPECT_EIGEN_NEAR(a.bottomRightCorner(nq, nq), -(p.damping.alpha * m + p.damping.beta * k),
                    1e-13);
  // D places u on the gripper's two velocity rows only.
  Eigen::MatrixXd d_expected = Eigen::MatrixXd::Zero(2 * nq, 2);
  d_expected(nq + nq - 2, 0) = d_expected(nq + nq - 1, 1) = 1;
  EXPECT_EIGEN_NEAR(d, d_expected, 0);
  // The gripper row of M_GS = Tᵀ M T + m_s sums the lumped share ρt∫N_n dA of the clamped nodes:
  // on the 1 × 1 cells of the default mesh, two top corners (1/4 each) and two mid-edge nodes
  // (1/2 each) give 1.5, plus the gripper's own mass 1.
  EXPECT_NEAR(m.row(nq - 2).sum(), 2.5, 1e-12);
}

TEST(GstModel, StartStateIsARigidTranslation) {
  const GstModel model;
  const Eigen::VectorXd x = model.startState(8, 4, 0.5, -10);
  const int nq = model.numReducedDofs();
  for (int k = 0; k < nq; k += 2) {
    EXPECT_EQ(x(k), 8);
    EXPECT_EQ(x(k + 1), 4);
    EXPECT_EQ(x(nq + k), 0.5);
    EXPECT_EQ(x(nq + k + 1), -10);
  }
  // A rigid translation at rest feels no elastic force: A x has zero acceleration rows.
  const Eigen::VectorXd at_rest = model.startState(8, 4, 0, 0);
  EXPECT_LT((model.A() * at_rest).norm(), 1e-10);
  EXPECT_THROW(model.startState(std::nan(""), 0, 0, 0), kfb::InvalidArgument);
}

TEST(GstModel, ModelMatricesStaySparse) {
  // nnz grows linearly with the mesh, far below N².
  const GstModel fine(meshOf(12, 8));
  const auto n = static_cast<double>(fine.stateDim());
  EXPECT_LT(fine.A().nonZeros(), 40 * n);
  EXPECT_LT(fine.E().nonZeros(), 20 * n);
}

TEST(GstParameters, EveryRangeErrorNamesItsKey) {
  const auto message = [](auto&& mutate) {
    GstParameters p;
    mutate(p);
    try {
      p.validate();
    } catch (const kfb::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  const std::vector<std::pair<std::string, std::function<void(GstParameters&)>>> cases = {
      {"mesh.Lx", [](GstParameters& p) { p.mesh.Lx = -3; }},
      {"mesh.nx", [](GstParameters& p) { p.mesh.nx = 0; }},
      {"mesh.thickness", [](GstParameters& p) { p.mesh.thickness = 0; }},
      {"material.young", [](GstParameters& p) { p.material.young = 0; }},
      {"material.poisson", [](GstParameters& p) { p.material.poisson = 0.5; }},
      {"material.density", [](GstParameters& p) { p.material.density = -1; }},
      {"gripper.mass", [](GstParameters& p) { p.gripper.mass = 0; }},
      {"damping.alpha", [](GstParameters& p) { p.damping.alpha = -0.1; }},
      {"damping.beta", [](GstParameters& p) { p.damping.beta = INFINITY; }},
      {"cost.q_pos", [](GstParameters& p) { p.cost.q_pos = 0; }},
      {"cost.q_vel", [](GstParameters& p) { p.cost.q_vel = -1; }},
      {"cost.r_u", [](GstParameters& p) { p.cost.r_u = 0; }},
      {"obstacle.center", [](GstParameters& p) { p.obstacle.center(1) = NAN; }},
      {"obstacle.radius", [](GstParameters& p) { p.obstacle.radius = 0; }},
      {"obstacle.beta", [](GstParameters& p) { p.obstacle.beta = -10; }},
      {"obstacle.beta * obstacle.radius^2", [](GstParameters& p) { p.obstacle.beta = 1000; }},
      {"horizon", [](GstParameters& p) { p.horizon = 0; }},
  };
  for (const auto& [key, mutate] : cases) {
    const std::string what = message(mutate);
    EXPECT_EQ(what.rfind(key, 0), 0u)
        << "expected a message starting with '" << key << "', got '" << what << "'";
  }
  EXPECT_EQ(message([](GstParameters&) {}), "no exception");
}

}  // namespace
