// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/ocp/lqr.hpp"

#include <gtest/gtest.h>
#include <Eigen/SparseLU>
#include <unsupported/Eigen/MatrixFunctions>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/finite-difference.hpp"

namespace {

using kfb::GstModel;
using kfb::Lqr;

struct GstLqr : ::testing::Test {
  static void SetUpTestSuite() {
    model = new GstModel();
    lqr = new Lqr(*model);
  }
  static void TearDownTestSuite() {
    delete lqr;
    delete model;
  }
  static GstModel* model;
  static Lqr* lqr;
};
GstModel* GstLqr::model = nullptr;
Lqr* GstLqr::lqr = nullptr;

TEST_F(GstLqr, RiccatiResidualAndStability) {
  EXPECT_LE(lqr->solution().relative_residual, 1e-10);
  EXPECT_LT(lqr->solution().spectral_abscissa, 0.0);
  EXPECT_EIGEN_NEAR(lqr->p(), lqr->p().transpose(), 1e-10);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(lqr->p(), Eigen::EigenvaluesOnly);
  EXPECT_GT(eig.eigenvalues().minCoeff(), 0.0);  // Q > 0 ⇒ P > 0
}

TEST_F(GstLqr, ValuesAgreeWithTheIndependentImplementation) {
  // docs/benchmark.md §8 (scipy's solve_continuous_are on a dense assembly).
  EXPECT_NEAR(lqr->value(model->startState(8, 4, 0, 0)), 1163.784577, 1e-6);
  EXPECT_NEAR(lqr->value(model->startState(9, 0, 0, 0)), 1184.367550, 1e-6);
  EXPECT_NEAR(lqr->value(model->startState(8, 4, 0, -10)), 1635.715260, 1e-6);
}

TEST_F(GstLqr, ValueEqualsTheClosedLoopCostIntegral) {
  // v(x0) = ∫₀^∞ xᵀ(Q + KᵀRK)x dt along x(t) = exp((Ã − B̃K)t) x0: exact propagation by the
  // matrix exponential, composite Simpson quadrature, tail beyond t = 40 below e^{−80}.
  const Eigen::VectorXd x0 = model->startState(8, 4, 0, -10);
  const Eigen::MatrixXd f = lqr->aTilde() - lqr->bTilde() * lqr->gain();
  const Eigen::MatrixXd w = Eigen::MatrixXd(kfb::makeGstOcp(*model).Q()) +
                            lqr->gain().transpose() * kfb::makeGstOcp(*model).R() * lqr->gain();
  const double h = 1e-3;
  const int steps = 40000;
  const Eigen::MatrixXd step = (f * h).exp();
  Eigen::VectorXd x = x0;
  double integral = 0;
  for (int k = 0; k <= steps; ++k) {
    const double weight = (k == 0 || k == steps) ? 1 : (k % 2 ? 4 : 2);
    integral += weight * x.dot(w * x);
    x = step * x;
  }
  integral *= h / 3;
  EXPECT_NEAR(integral, lqr->value(x0), 1e-6 * lqr->value(x0));
}

TEST_F(GstLqr, GradientAndFeedbackLaw) {
  const Eigen::VectorXd x = Eigen::VectorXd::Random(model->stateDim());
  auto v = [&](const Eigen::VectorXd& y) { return lqr->value(y); };
  EXPECT_EIGEN_NEAR(lqr->valueGradient(x), kfb_test::numericGradient(v, x, 1e-4), 1e-6);
  // The paper's law u = −½ R⁻¹ Dᵀ E⁻ᵀ ∇v, with E⁻ᵀ applied by a sparse solve of Eᵀ.
  Eigen::SparseLU<Eigen::SparseMatrix<double, Eigen::ColMajor, int>> lu;
  lu.compute(model->E().transpose());
  const Eigen::VectorXd e_inv_t_grad = lu.solve(lqr->valueGradient(x));
  const Eigen::Vector2d u_paper = -0.5 * kfb::makeGstOcp(*model).R().inverse() *
                                  (Eigen::MatrixXd(model->D()).transpose() * e_inv_t_grad);
  EXPECT_EIGEN_NEAR(lqr->control(x), u_paper, 1e-10);
}

TEST(Lqr, FinerMeshKeepsResidualSmall) {
  kfb::GstParameters p;
  p.mesh.nx = 6;
  p.mesh.ny = 4;
  const Lqr lqr{GstModel(p)};
  EXPECT_EQ(lqr.stateDim(), 116);
  EXPECT_LE(lqr.solution().relative_residual, 1e-10);
  EXPECT_LT(lqr.solution().spectral_abscissa, 0.0);
}

TEST(Lqr, SingularEIsReported) {
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  Sparse e(2, 2), a(2, 2), d(2, 1), q(2, 2);
  e.insert(0, 0) = 1;  // second row empty: singular
  a.insert(0, 1) = 1;
  d.insert(1, 0) = 1;
  q.setIdentity();
  EXPECT_THROW(Lqr(e, a, d, q, Eigen::MatrixXd::Identity(1, 1)), kfb::InvalidArgument);
  EXPECT_THROW(Lqr(e, a, Sparse(3, 1), q, Eigen::MatrixXd::Identity(1, 1)), kfb::InvalidArgument);
}

}  // namespace
