// SPDX-License-Identifier: BSD-3-Clause
// Links only KernelFeedback::headers: every class template of the library is explicitly
// instantiated here for float (so each of its members compiles for another scalar type), and
// the model, its modal analysis, the LQR, the collocation solver, VKOGA and the feedback law run
// in float against their double counterparts.
#include <cmath>

#include <gtest/gtest.h>

#include "kfb/kfb.hpp"

#ifdef KFB_EXPLICIT_INSTANTIATION
#error "the header-only test must not see KFB_EXPLICIT_INSTANTIATION"
#endif

template class kfb::StructuredMeshTpl<float>;
template struct kfb::PlaneStressMaterialTpl<float>;
template class kfb::Q1ElementTpl<float>;
template class kfb::FemAssemblerTpl<float>;
template class kfb::GripperCouplingTpl<float>;
template struct kfb::GstParametersTpl<float>;
template class kfb::GstModelTpl<float>;
template class kfb::BallObstacleTpl<float>;
template class kfb::ExponentialPenaltyTpl<float>;
template struct kfb::ModalSpectrumTpl<float>;
template class kfb::LyapunovSolverTpl<float>;
template struct kfb::CareSolutionTpl<float>;
template class kfb::CareSolverTpl<float>;
template class kfb::LqrTpl<float>;
template struct kfb::SeparatedBoundaryConditionsTpl<float>;
template struct kfb::BvpSolutionTpl<float>;
template struct kfb::CollocationOptionsTpl<float>;
template class kfb::AlmostBlockDiagonalSolverTpl<float>;
template class kfb::PenalizedPmpProblemTpl<float>;
template class kfb::CollocationSolver<kfb::PenalizedPmpProblemTpl<float>>;
template struct kfb::OpenLoopOptionsTpl<float>;
template struct kfb::OpenLoopResultTpl<float>;
template class kfb::OpenLoopSolverTpl<float>;
template class kfb::KernelTpl<float>;
template class kfb::KernelExpansionTpl<float>;
template struct kfb::VkogaOptionsTpl<float>;
template struct kfb::VkogaResultTpl<float>;
template class kfb::VkogaTpl<float>;
template class kfb::MultiStageSurrogateTpl<float>;
template class kfb::GammaCrossValidationTpl<float>;
template struct kfb::SampleSetTpl<float>;
template class kfb::FeedbackLawTpl<float>;
template class kfb::LqrFeedbackLawTpl<float>;
template class kfb::SurrogateFeedbackLawTpl<float>;
template class kfb::BoxLimitedFeedbackLawTpl<float>;
template class kfb::FunctionFeedbackLawTpl<float>;

namespace {

TEST(HeaderOnly, FloatModelAgreesWithDouble) {
  const kfb::GstModelTpl<double> md;
  const kfb::GstModelTpl<float> mf;
  EXPECT_EQ(md.stateDim(), mf.stateDim());
  EXPECT_NEAR(mf.totalMass(), md.totalMass(), 1e-5);
  const auto sd = kfb::ModalSpectrumTpl<double>::compute(md.stiffnessGS(), md.massGS());
  const auto sf = kfb::ModalSpectrumTpl<float>::compute(mf.stiffnessGS(), mf.massGS(), 1e-5f);
  EXPECT_EQ(sf.num_rigid_modes, 2);
  EXPECT_NEAR(sf.omega_min, sd.omega_min, 1e-3 * sd.omega_min);
  EXPECT_NEAR(sf.omega_max, sd.omega_max, 1e-3 * sd.omega_max);
}

TEST(HeaderOnly, LqrInstantiatesWithoutTheCompiledLibrary) {
  const kfb::LqrTpl<double> lqr{kfb::GstModelTpl<double>()};
  EXPECT_LE(lqr.solution().relative_residual, 1e-10);
}

// The same computations in float agree with double to float's accuracy (a few ulp of the
// conditioning): what the explicit instantiations above only compile, these run.
class HeaderOnlyFloat : public ::testing::Test {
 protected:
  const kfb::GstModelTpl<double> md;
  const kfb::GstModelTpl<float> mf;
};

TEST_F(HeaderOnlyFloat, LqrValueAndControl) {
  const kfb::LqrTpl<double> ld(md);
  const kfb::LqrTpl<float> lf(mf);
  const Eigen::VectorXd x = md.startState(8, 4, 0, -10);
  const Eigen::VectorXf xf = x.cast<float>();
  EXPECT_NEAR(lf.value(xf), ld.value(x), 1e-4 * ld.value(x));
  EXPECT_LE((lf.control(xf).cast<double>() - ld.control(x)).norm(), 1e-3 * ld.control(x).norm());
}

TEST_F(HeaderOnlyFloat, OpenLoopSolveWithoutTheObstacle) {
  kfb::OpenLoopOptionsTpl<double> od;
  kfb::OpenLoopOptionsTpl<float> of;
  od.with_obstacle = of.with_obstacle = false;
  od.rel_tol = 1e-3;
  of.rel_tol = 1e-3f;  // float's round-off allows no tighter mesh control
  const auto rd = kfb::OpenLoopSolverTpl<double>(md, od).solve(md.startState(8, 4, 0, 0));
  const auto rf = kfb::OpenLoopSolverTpl<float>(mf, of).solve(mf.startState(8, 4, 0, 0));
  ASSERT_TRUE(rd.converged()) << rd.message;
  ASSERT_TRUE(rf.converged()) << rf.message;
  EXPECT_NEAR(rf.cost, rd.cost, 1e-3 * rd.cost);
}

TEST_F(HeaderOnlyFloat, VkogaAndTheSurrogateLaw) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(300, 36);
  const kfb::LqrTpl<double> lqr(md);
  const Eigen::MatrixXd y = 2 * x * lqr.p();  // ∇v of the LQR value, rows
  kfb::VkogaOptionsTpl<double> o;
  kfb::VkogaOptionsTpl<float> of;
  o.max_centers = of.max_centers = 20;
  const auto fd = kfb::VkogaTpl<double>(o).fit(kfb::KernelTpl<double>::linearGaussian(0.5), x, y);
  const auto ff = kfb::VkogaTpl<float>(of).fit(kfb::KernelTpl<float>::linearGaussian(0.5f),
                                               x.cast<float>(), y.cast<float>());
  ASSERT_EQ(ff.centers.size(), fd.centers.size());
  const double scale = y.cwiseAbs().maxCoeff();
  EXPECT_LE(std::abs(ff.max_residual - fd.max_residual), 1e-3 * scale);

  kfb::MultiStageSurrogateTpl<double> sd(36, 36);
  kfb::MultiStageSurrogateTpl<float> sf(36, 36);
  sd.addStage(fd.expansion);
  sf.addStage(ff.expansion);
  const kfb::SurrogateFeedbackLawTpl<double> law_d(sd, md);
  const kfb::SurrogateFeedbackLawTpl<float> law_f(sf, mf);
  Eigen::VectorXd ud(2);
  Eigen::VectorXf uf(2);
  auto wd = law_d.makeWorkspace();
  auto wf = law_f.makeWorkspace();
  const Eigen::VectorXd x0 = x.row(7).transpose();
  law_d.evaluate(x0, ud, wd);
  law_f.evaluate(x0.cast<float>(), uf, wf);
  EXPECT_LE((uf.cast<double>() - ud).norm(), 1e-3 * (1 + ud.norm()));
}

}  // namespace
