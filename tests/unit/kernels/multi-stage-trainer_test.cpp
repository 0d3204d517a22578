// SPDX-License-Identifier: BSD-3-Clause
// The multi-stage trainer: each stage fits what the stages before it leave, γ from the grid's
// least cross-validated error, and the same surrogate as VKOGA and the cross-validation run by
// hand (the trainer adds no arithmetic of its own).
#include "kfb/kernels/multi-stage-trainer.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::KernelType;
using kfb::MultiStageTrainer;
using kfb::StageSpec;

struct Data {
  Eigen::MatrixXd x, y;
  std::vector<long long> groups;
};

// y = Wx + 0.3 sin(2 x₁) e₀: a linear part the linear stage takes, a smooth rest for the second.
Data syntheticData(Eigen::Index points) {
  Data d;
  d.x = Eigen::MatrixXd::Random(points, 4);
  const Eigen::MatrixXd w = Eigen::MatrixXd::Random(3, 4);
  d.y = d.x * w.transpose();
  d.y.col(0).array() += 0.3 * (2 * d.x.col(1).array()).sin();
  for (Eigen::Index i = 0; i < points; ++i) d.groups.push_back(i / 20);  // "trajectories"
  return d;
}

StageSpec linearSpec() {
  StageSpec s;
  s.name = "linear";
  s.vkoga.max_centers = 4;
  return s;
}

StageSpec residualSpec() {
  StageSpec s;
  s.name = "residual";
  s.kernel = KernelType::kLinearGaussian;
  s.gamma_grid = {0.1, 1, 10};
  s.folds = 3;
  s.vkoga.max_centers = 60;
  return s;
}

TEST(MultiStageTrainer, EachStageFitsTheResidualOfTheStagesBeforeIt) {
  const Data d = syntheticData(400);
  MultiStageTrainer trainer(4, 3);
  std::vector<std::string> activities;
  const auto progress = [&](const std::string& activity, Eigen::Index, Eigen::Index) {
    if (activities.empty() || activities.back() != activity) activities.push_back(activity);
  };
  const auto first = trainer.addStage(linearSpec(), d.x, d.y, {}, progress);
  const auto second = trainer.addStage(residualSpec(), d.x, d.y, d.groups, progress);
  ASSERT_EQ(trainer.surrogate().numStages(), 2);
  ASSERT_EQ(trainer.reports().size(), 2u);

  // What each stage fitted, and what it left: the residual of the surrogate itself.
  EXPECT_NEAR(first.max_residual_before, d.y.rowwise().norm().maxCoeff(), 1e-14);
  EXPECT_NEAR(second.max_residual_before, first.fit.max_residual, 1e-12);
  const double left = trainer.surrogate().residual(d.x, d.y).rowwise().norm().maxCoeff();
  EXPECT_NEAR(second.fit.max_residual, left, 1e-12);
  EXPECT_LT(left, 0.25 * second.max_residual_before);  // 60 centres take most of the rest

  // γ is the grid's value of least cross-validated RMS error, and the stage uses it.
  ASSERT_TRUE(second.cross_validation.has_value());
  EXPECT_FALSE(first.cross_validation.has_value());
  const auto& rms = second.cross_validation->rms_error;
  const std::size_t best = std::size_t(std::min_element(rms.begin(), rms.end()) - rms.begin());
  EXPECT_EQ(second.fit.expansion.kernel().gamma(), residualSpec().gamma_grid[best]);
  EXPECT_EQ(second.fit.expansion.kernel().type(), KernelType::kLinearGaussian);

  // Progress names the stage and what it does.
  ASSERT_EQ(activities.size(), 3u);
  EXPECT_NE(activities[0].find("linear"), std::string::npos);
  EXPECT_NE(activities[1].find("cross-validating"), std::string::npos);
  EXPECT_NE(activities[2].find("residual"), std::string::npos);
}

TEST(MultiStageTrainer, GivesTheSurrogateOfVkogaAndCrossValidationByHand) {
  const Data d = syntheticData(300);
  MultiStageTrainer trainer(4, 3);
  trainer.addStage(linearSpec(), d.x, d.y);
  trainer.addStage(residualSpec(), d.x, d.y, d.groups);

  kfb::MultiStageSurrogate manual(4, 3);
  manual.addStage(kfb::Vkoga(linearSpec().vkoga).fit(kfb::Kernel::linear(), d.x, d.y).expansion);
  const Eigen::MatrixXd residual = manual.residual(d.x, d.y);
  const StageSpec spec = residualSpec();
  const double gamma = kfb::GammaCrossValidation(spec.vkoga, spec.folds)
                           .run(spec.kernel, spec.gamma_grid, d.x, residual, d.groups)
                           .bestGamma();
  manual.addStage(
      kfb::Vkoga(spec.vkoga).fit(kfb::Kernel::linearGaussian(gamma), d.x, residual).expansion);

  const Eigen::MatrixXd probe = Eigen::MatrixXd::Random(50, 4);
  EXPECT_EQ(trainer.surrogate().evaluateRows(probe), manual.evaluateRows(probe));
}

TEST(MultiStageTrainer, AnInputMapIsTheKernelOfTheMappedPoints) {
  // With L = √a·I, k_γ(Lx, Ly) = a·⟨x, y⟩·exp(−γa‖x − y‖²) = a·k_{γa}(x, y): a kernel scaled by
  // a constant has the same greedy choices and interpolant, so the mapped stage with γ must be
  // the unmapped one with γ·a — evaluated on x, not on Lx.
  const Data d = syntheticData(240);
  const double a = 0.25, gamma = 2;
  StageSpec mapped = residualSpec();
  mapped.gamma_grid.clear();
  mapped.gamma = gamma;
  mapped.input_map = std::sqrt(a) * Eigen::MatrixXd::Identity(4, 4);
  StageSpec plain = mapped;
  plain.input_map.resize(0, 0);
  plain.gamma = gamma * a;
  MultiStageTrainer with_map(4, 3), without(4, 3);
  const auto& report = with_map.addStage(mapped, d.x, d.y);
  without.addStage(plain, d.x, d.y);
  EXPECT_TRUE(report.fit.expansion.hasInputMap());
  EXPECT_EQ(report.fit.centers, without.reports().back().fit.centers);
  const Eigen::MatrixXd probe = Eigen::MatrixXd::Random(50, 4);
  const Eigen::MatrixXd expected = without.surrogate().evaluateRows(probe);
  EXPECT_EIGEN_NEAR(with_map.surrogate().evaluateRows(probe), expected,
                    1e-9 * expected.cwiseAbs().maxCoeff());
  // A general map: the stage interpolates its target at its centres, taken in x.
  StageSpec general = mapped;
  general.vkoga.max_centers = 30;
  general.input_map = Eigen::MatrixXd::Random(3, 4);
  MultiStageTrainer trainer(4, 3);
  const auto& fit = trainer.addStage(general, d.x, d.y).fit;
  for (const Eigen::Index c : fit.centers)
    EXPECT_EIGEN_NEAR(trainer.surrogate().evaluate(d.x.row(c).transpose()), d.y.row(c).transpose(),
                      1e-8 * (1 + d.y.cwiseAbs().maxCoeff()));
  StageSpec wrong = mapped;
  wrong.input_map = Eigen::MatrixXd::Identity(3, 3);
  EXPECT_THROW(trainer.addStage(wrong, d.x, d.y), kfb::InvalidArgument);
}

TEST(MultiStageTrainer, StartsFromABaseSurrogateAndKeepsItsStages) {
  const Data d = syntheticData(200);
  MultiStageTrainer first(4, 3);
  first.addStage(linearSpec(), d.x, d.y);
  MultiStageTrainer trainer(first.surrogate());
  StageSpec fixed = residualSpec();
  fixed.gamma_grid.clear();
  fixed.gamma = 1;
  const auto report = trainer.addStage(fixed, d.x, d.y);
  EXPECT_EQ(trainer.surrogate().numStages(), 2);
  EXPECT_EQ(trainer.reports().size(), 1u);
  EXPECT_FALSE(report.cross_validation.has_value());
  EXPECT_EQ(report.fit.expansion.kernel().gamma(), 1.0);
  EXPECT_NEAR(report.max_residual_before,
              first.surrogate().residual(d.x, d.y).rowwise().norm().maxCoeff(), 1e-14);
}

TEST(MultiStageTrainer, RejectsSpecsAndDataThatDoNotFit) {
  const Data d = syntheticData(100);
  MultiStageTrainer trainer(4, 3);
  auto expectMessage = [&](const StageSpec& spec, const Eigen::MatrixXd& x,
                           const Eigen::MatrixXd& y, const std::string& part) {
    try {
      trainer.addStage(spec, x, y);
      ADD_FAILURE() << "no exception; expected '" << part << "'";
    } catch (const kfb::InvalidArgument& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  StageSpec linear_with_gamma = linearSpec();
  linear_with_gamma.gamma = 0.5;
  expectMessage(linear_with_gamma, d.x, d.y, "linear kernel has no gamma");
  StageSpec no_gamma = residualSpec();
  no_gamma.gamma_grid.clear();
  expectMessage(no_gamma, d.x, d.y, "residual: gamma = 0 is out of range");
  StageSpec negative = residualSpec();
  negative.gamma_grid = {1, -2};
  expectMessage(negative, d.x, d.y, "residual: gamma = -2 is out of range");
  StageSpec one_fold = residualSpec();
  one_fold.folds = 1;
  expectMessage(one_fold, d.x, d.y, "residual: folds = 1 is out of range");
  expectMessage(linearSpec(), d.x.leftCols(3), d.y, "for a surrogate R^4 -> R^3");
  expectMessage(linearSpec(), d.x, d.y.topRows(99), "y 99");
  expectMessage(linearSpec(), d.x.topRows(0), d.y.topRows(0), "no data");
  EXPECT_EQ(trainer.surrogate().numStages(), 0) << "a rejected stage was added";
}

}  // namespace
