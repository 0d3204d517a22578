// SPDX-License-Identifier: BSD-3-Clause
// The success rule of Table 1 and kfb robustness, on hand-made cases with known verdicts.
#include <limits>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop-verdict.hpp"

namespace {

const Eigen::Vector3d x0(3, 0, 4);  // ‖x0‖ = 5

kfb::ClosedLoopVerdict judge(const Eigen::Vector3d& x_final, double c, double c_open_loop) {
  kfb::ClosedLoopVerdictRule rule;
  rule.success_factor = 1e-2;
  rule.penetration_allowance = 4e-3;
  return kfb::judgeClosedLoop(x0, x_final, c, c_open_loop, rule);
}

TEST(ClosedLoopVerdict, ReachedMeansTheFinalStateWithinTheFactorOfTheStart) {
  const auto at_limit = judge(Eigen::Vector3d(0.05, 0, 0), -1, -1);  // 0.05 = 1e-2 · 5
  EXPECT_DOUBLE_EQ(at_limit.final_state_ratio, 0.01);
  EXPECT_TRUE(at_limit.reached);
  EXPECT_TRUE(at_limit.success());
  const auto beyond = judge(Eigen::Vector3d(0, 0.051, 0), -1, -1);
  EXPECT_FALSE(beyond.reached);
  EXPECT_TRUE(beyond.penetration_ok);
  EXPECT_FALSE(beyond.success());
}

TEST(ClosedLoopVerdict, PenetrationIsMeasuredAgainstTheOpenLoopsPlusTheAllowance) {
  const Eigen::Vector3d done = Eigen::Vector3d::Zero();
  EXPECT_TRUE(judge(done, 0.004, -2).penetration_ok);  // outside for the open loop: max(C*,0)=0
  EXPECT_FALSE(judge(done, 0.0041, -2).penetration_ok);
  EXPECT_TRUE(judge(done, 0.2, 0.197).penetration_ok);  // the open loop itself grazes the ball
  EXPECT_FALSE(judge(done, 3.75, 0.34).penetration_ok);
  EXPECT_TRUE(judge(done, -5, 0.34).penetration_ok);  // never inside
}

TEST(ClosedLoopVerdict, NonFiniteResultsFail) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const auto blown_up = judge(Eigen::Vector3d(nan, 0, 0), nan, 0.1);
  EXPECT_FALSE(blown_up.reached);
  EXPECT_FALSE(blown_up.penetration_ok);
  EXPECT_FALSE(judge(Eigen::Vector3d::Zero(), 0, nan).penetration_ok);
  EXPECT_FALSE(
      judge(Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), 0, 0).reached);
}

TEST(ClosedLoopVerdict, TheCostIsJudgedAgainstTheOptimumOnlyWithAFiniteFactor) {
  const Eigen::Vector3d done = Eigen::Vector3d::Zero();
  kfb::ClosedLoopVerdictRule rule;
  const auto unjudged = kfb::judgeClosedLoop(x0, done, -1.0, -1.0, 2000.0, 1000.0, rule);
  EXPECT_DOUBLE_EQ(unjudged.cost_ratio, 2.0);
  EXPECT_TRUE(unjudged.cost_ok);  // cost_factor = ∞
  EXPECT_TRUE(unjudged.success());
  rule.cost_factor = 1.05;
  EXPECT_TRUE(kfb::judgeClosedLoop(x0, done, -1.0, -1.0, 1050.0, 1000.0, rule).success());
  const auto dear = kfb::judgeClosedLoop(x0, done, -1.0, -1.0, 1050.5, 1000.0, rule);
  EXPECT_FALSE(dear.cost_ok);
  EXPECT_TRUE(dear.reached && dear.penetration_ok);
  EXPECT_FALSE(dear.success());
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(kfb::judgeClosedLoop(x0, done, -1.0, -1.0, nan, 1000.0, rule).cost_ok);
  // Without costs the verdict is the old one: the cost is not judged.
  EXPECT_TRUE(kfb::judgeClosedLoop(x0, done, -1.0, -1.0, rule).cost_ok);
  EXPECT_THROW(kfb::judgeClosedLoop(x0, done, -1.0, -1.0, 1.0, 0.0, rule), kfb::InvalidArgument);
  rule.cost_factor = 0.99;
  EXPECT_THROW(kfb::judgeClosedLoop(x0, done, -1.0, -1.0, 1.0, 1.0, rule), kfb::InvalidArgument);
}

TEST(ClosedLoopVerdict, RejectsABadRuleOrMismatchedStates) {
  kfb::ClosedLoopVerdictRule rule;
  rule.success_factor = 0;
  EXPECT_THROW(kfb::judgeClosedLoop(x0, x0, 0.0, 0.0, rule), kfb::InvalidArgument);
  rule = {};
  rule.penetration_allowance = -1;
  EXPECT_THROW(kfb::judgeClosedLoop(x0, x0, 0.0, 0.0, rule), kfb::InvalidArgument);
  EXPECT_THROW(
      kfb::judgeClosedLoop(x0, Eigen::Vector2d(0, 0), 0.0, 0.0, kfb::ClosedLoopVerdictRule()),
      kfb::InvalidArgument);
}

}  // namespace
