// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/reduced-ball-obstacle.hpp"

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/exponential-penalty.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/penalized-pmp.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

using kfb::ReducedBallObstacle;

struct Reduced {
  kfb::GstModel model;
  kfb::CraigBamptonReduction reduction = kfb::reduceGstModel(model, 6);
  ReducedBallObstacle obstacle{kfb::makeGstObstacle(model), reduction.basis(),
                               2 * static_cast<int>(reduction.reducedDim())};
  // A reduced state whose lift has the lower nodes near the ball, bent a little by the modes.
  Eigen::VectorXd nearBall() const {
    Eigen::VectorXd z = reduction.projectState(model.startState(5.0, 0.45, 0.3, -0.2));
    z.head(reduction.reducedDim()) += 0.05 * Eigen::VectorXd::Random(reduction.reducedDim());
    return z;
  }
};

// Independent truth: the full obstacle at the lifted state x = diag(T, T) z.
TEST(ReducedBallObstacle, TakesTheFullObstacleValuesAtTheLiftedState) {
  const Reduced r;
  const kfb::BallObstacle full = kfb::makeGstObstacle(r.model);
  ASSERT_EQ(r.obstacle.numConstraints(), full.numConstraints());
  ASSERT_EQ(r.obstacle.localDim(), r.reduction.reducedDim());
  const Eigen::VectorXd z = r.nearBall();
  Eigen::VectorXd c(full.numConstraints()), c_full(full.numConstraints());
  r.obstacle.values(z, c);
  full.values(r.reduction.liftState(z), c_full);
  EXPECT_EIGEN_NEAR(c, c_full, 1e-12 * c_full.cwiseAbs().maxCoeff());
  EXPECT_GT(c.maxCoeff(), -0.5);  // some node is close: the check is not on far-away values only
}

TEST(ReducedBallObstacle, GradientAndHessianMatchFiniteDifferences) {
  const Reduced r;
  const Eigen::VectorXd z = r.nearBall();
  const int k = r.obstacle.localDim();
  for (int i = 0; i < r.obstacle.numConstraints(); i += 7) {
    ReducedBallObstacle::LocalVector g;
    ReducedBallObstacle::LocalMatrix h;
    r.obstacle.evaluate(z, i, &g, &h);
    auto value = [&](const Eigen::VectorXd& local) {
      Eigen::VectorXd x = z;
      x.head(k) = local;
      return Eigen::VectorXd::Constant(1, r.obstacle.evaluate(x, i, nullptr, nullptr));
    };
    auto gradient = [&](const Eigen::VectorXd& local) {
      Eigen::VectorXd x = z;
      x.head(k) = local;
      ReducedBallObstacle::LocalVector out;
      r.obstacle.evaluate(x, i, &out, nullptr);
      return Eigen::VectorXd(out);
    };
    const Eigen::VectorXd local = z.head(k);
    const Eigen::MatrixXd fd_g = kfb_test::numericJacobian(value, local, 1e-6);
    const Eigen::MatrixXd fd_h = kfb_test::numericJacobian(gradient, local, 1e-6);
    EXPECT_EIGEN_NEAR(Eigen::VectorXd(g), Eigen::VectorXd(fd_g.transpose()), 1e-7) << i;
    EXPECT_EIGEN_NEAR(Eigen::MatrixXd(h), fd_h, 1e-7) << i;
  }
}

// Constraints that share every entry add up: the penalty's Hessian on the reduced state against
// finite differences of its gradient, and the PMP's split Jacobian against its full Jacobian.
TEST(ReducedBallObstacle, SharedEntriesAddUpInThePenaltyAndThePmpJacobian) {
  const Reduced r;
  const Eigen::VectorXd z = r.nearBall();
  const auto ocp = kfb::makeReducedGstOcp(r.model, r.reduction);
  const auto& penalty = ocp.penalty();
  auto gradient = [&](const Eigen::VectorXd& x) {
    Eigen::VectorXd g(x.size());
    penalty.gradient(x, g);
    return g;
  };
  const Eigen::MatrixXd h = penalty.hessian(z);
  const Eigen::MatrixXd fd = kfb_test::numericJacobian(gradient, z, 1e-6);
  ASSERT_GT(h.norm(), 1e-2);
  EXPECT_EIGEN_NEAR(h, fd, 1e-6 * h.norm());

  const kfb::PenalizedPmpProblem pmp(ocp, true);
  Eigen::VectorXd w(pmp.dim());
  w << z, Eigen::VectorXd::Random(z.size());
  const auto& rows = pmp.varyingJacobianRows();
  const auto& cols = pmp.varyingJacobianCols();
  ASSERT_EQ(cols.size(), std::size_t(r.obstacle.localDim()));  // distinct entries, once each
  Eigen::MatrixXd block(rows.size(), cols.size());
  pmp.varyingJacobian(0.0, w, block);
  Eigen::MatrixXd assembled = pmp.constantJacobian();
  for (std::size_t a = 0; a < rows.size(); ++a)
    for (std::size_t b = 0; b < cols.size(); ++b)
      assembled(rows[a], cols[b]) +=
          block(static_cast<Eigen::Index>(a), static_cast<Eigen::Index>(b));
  Eigen::SparseMatrix<double, Eigen::ColMajor, int> j;
  pmp.jacobian(0.0, w, j);
  EXPECT_EIGEN_NEAR(assembled, Eigen::MatrixXd(j), 1e-13 * Eigen::MatrixXd(j).norm());
}

TEST(ReducedBallObstacle, BadInputIsRefusedWithItsName) {
  const Reduced r;
  const kfb::BallObstacle full = kfb::makeGstObstacle(r.model);
  const Eigen::MatrixXd few_rows = r.reduction.basis().topRows(4);
  EXPECT_THROW(ReducedBallObstacle(full, few_rows, 2 * static_cast<int>(few_rows.cols())),
               kfb::InvalidArgument);
  const Eigen::MatrixXd& basis = r.reduction.basis();
  try {
    ReducedBallObstacle(full, basis, static_cast<int>(basis.cols()) - 1);
    ADD_FAILURE() << "a reduced state shorter than the reduced positions was accepted";
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("local dimension"), std::string::npos) << e.what();
  }
  Eigen::VectorXd inside = r.nearBall();
  inside.head(r.reduction.reducedDim()) =
      r.reduction.project(r.model.startState(5.0, 0.0, 0, 0).head(r.model.numReducedDofs()));
  try {
    r.obstacle.requireFeasible("x0", inside);
    ADD_FAILURE() << "a start through the ball was accepted";
  } catch (const kfb::InvalidArgument& e) {
    EXPECT_NE(std::string(e.what()).find("inside the obstacle"), std::string::npos) << e.what();
  }
  EXPECT_THROW(kfb::ExponentialPenalty(r.obstacle, -1.0), kfb::InvalidArgument);
}

}  // namespace
