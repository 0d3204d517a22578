// SPDX-License-Identifier: BSD-3-Clause
// Start grids, the parallel open-loop batch and the LQR-stage superposition.
#include <array>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>

#include <gtest/gtest.h>

#include "kfb/data/lqr-superposition.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/open-loop-checkpoint.hpp"
#include "kfb/data/start-grid.hpp"
#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

TEST(StartGrid, ObstacleTrainingGridLeavesOutStartsTouchingTheBall) {
  const kfb::GstModel model;
  const auto starts = kfb::obstacleTrainingStarts(model, {2, 11, 0.5}, {-1.5, 6, 0.5});
  // 19 × 16 grid points; independently: a start is left out iff some node of the 4 × 3 body
  // (reference (i, j), i = 0..3, j = 0..2, clamped nodes included) is in the closed ball.
  int kept = 0;
  for (int ix = 0; ix < 19; ++ix)
    for (int iy = 0; iy < 16; ++iy) {
      const double dx = 2 + 0.5 * ix, dy = -1.5 + 0.5 * iy;
      bool inside = false;
      for (int i = 0; i < 4; ++i)
        for (int j = 0; j < 3; ++j) inside |= std::hypot(i + dx - 5.0, j + dy + 1.5) <= 2.0;
      kept += inside ? 0 : 1;
    }
  EXPECT_EQ(static_cast<int>(starts.size()), kept);
  for (const auto& s : starts) EXPECT_EQ(s.vx, 0.0);
  EXPECT_THROW(kfb::obstacleTrainingStarts(model, {2, 1, 0.5}, {0, 1, 1}), kfb::InvalidArgument);
  EXPECT_THROW(kfb::obstacleTrainingStarts(model, {2, 3, 0}, {0, 1, 1}), kfb::InvalidArgument);
}

TEST(StartGrid, RangesWithTooManyValuesAreRejectedBeforeCounting) {
  // Found by the config fuzzer: a span beyond any integer was cast before the size check.
  EXPECT_EQ(kfb::GridRange({-1, 1, 0.5}).values("grid.dy").size(), 5u);
  for (const kfb::GridRange& r :
       {kfb::GridRange{-1, 1e59, 1}, kfb::GridRange{-1e308, 1e308, 1}, kfb::GridRange{0, 1e6, 1}})
    EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>([&] { (void)r.values("grid.dy"); },
                                                           {"grid.dy", "at most 10^6"}));
}

TEST(StartGrid, UniformStartsAreReproducibleAndInTheBox) {
  const auto a = kfb::uniformStarts(600, 1, {0, 11}, {-2, 6}, {-10, 10}, {-10, 10});
  const auto b = kfb::uniformStarts(600, 1, {0, 11}, {-2, 6}, {-10, 10}, {-10, 10});
  const auto c = kfb::uniformStarts(600, 2, {0, 11}, {-2, 6}, {-10, 10}, {-10, 10});
  double mean = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].array(), b[i].array());
    EXPECT_GE(a[i].dx, 0);
    EXPECT_LT(a[i].dx, 11);
    EXPECT_GE(a[i].vy, -10);
    EXPECT_LT(a[i].vy, 10);
    mean += a[i].dx / 600;
  }
  EXPECT_NE(a[0].array(), c[0].array());
  EXPECT_NEAR(mean, 5.5, 0.5);  // 600 uniform draws: σ of the mean ≈ 0.13
}

// Linearity: the superposed LQR-stage trajectory equals the direct obstacle-free solve.
TEST(LqrSuperposition, EqualsTheDirectSolve) {
  const kfb::GstModel model;
  kfb::OpenLoopOptions options;
  options.with_obstacle = false;
  const std::vector<kfb::StartSpec> starts = {{7.5, -1, 3, -4}, {2, 5, -6, 1}};
  std::vector<kfb::OpenLoopRecord> basis;
  const auto samples = kfb::lqrSuperposedSamples(model, options, starts, 0.5, 22.0, &basis);
  EXPECT_EQ(basis.size(), 4u);
  ASSERT_EQ(samples.size(), 2 * 45);  // t = 0, 0.5, …, 22
  const kfb::OpenLoopSolver solver(model, options);
  const auto direct = solver.solve(model.startState(2, 5, -6, 1));
  ASSERT_TRUE(direct.converged());
  for (int k = 0; k < 45; ++k) {
    EXPECT_EQ(samples.trajectory[45 + k], 1);
    EXPECT_NEAR(samples.time(45 + k), 0.5 * k, 1e-12);
    EXPECT_EIGEN_NEAR(samples.x.row(45 + k).transpose(), direct.x.col(50 * k),
                      1e-5 * direct.x.cwiseAbs().maxCoeff());
    EXPECT_EIGEN_NEAR(samples.y.row(45 + k).transpose(), direct.p.col(50 * k),
                      1e-5 * direct.p.cwiseAbs().maxCoeff());
  }
}

// Start 1 lies beside the ball, where meeting the tolerance takes more than 365 mesh nodes (the
// others need fewer than 300): its solve fails numerically, is recorded, and the batch goes on.
TEST(OpenLoopBatch, FullStatesGiveWhatTheirShorthandGivesAndMayStartInsideTheBall) {
  const kfb::GstModel model;
  const std::vector<kfb::StartSpec> starts = {{8, 4, 0, -10}, {9, 0, 0, 0}};
  std::vector<Eigen::VectorXd> states;
  for (const auto& s : starts) states.push_back(model.startState(s.dx, s.dy, s.vx, s.vy));
  const kfb::OpenLoopBatch batch(model, kfb::OpenLoopOptions(), 0.5, 16.0, 2);
  const auto by_start = batch.run(starts);
  const auto by_state = batch.runStates(states);
  ASSERT_EQ(by_state.records.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    ASSERT_TRUE(by_state.records[i].converged) << by_state.records[i].message;
    EXPECT_EQ(by_state.records[i].cost, by_start.records[i].cost);
    EXPECT_EQ(by_state.records[i].start.array(), (std::array<double, 4>{0, 0, 0, 0}));
  }
  EXPECT_TRUE(by_state.samples.x == by_start.samples.x);
  EXPECT_TRUE(by_state.samples.y == by_start.samples.y);
  // A state a closed loop reaches inside the ball (the body's corner 0.5 deep, moving down):
  // refused by default, solved when allowed — the optimum leaves the ball at once.
  const Eigen::VectorXd inside = model.startState(4.6, 0.2, -2, -3);
  const auto body = kfb::makeGstObstacle(model);
  ASSERT_GT(body.maxConstraint(inside), 0);
  EXPECT_THROW(batch.runStates({inside}), kfb::InvalidArgument);
  kfb::OpenLoopOptions allowed;
  allowed.allow_infeasible_start = true;
  const auto from_inside = kfb::OpenLoopBatch(model, allowed, 0.5, 16.0, 1).runStates({inside});
  ASSERT_TRUE(from_inside.records[0].converged) << from_inside.records[0].message;
  EXPECT_TRUE(std::isfinite(from_inside.records[0].cost));
  EXPECT_GE(from_inside.records[0].max_penetration, body.maxConstraint(inside) - 1e-12);
  const auto& x = from_inside.samples.x;
  EXPECT_LT(body.maxConstraint(x.row(2).transpose()), 0) << "out of the ball by t = 1";
  EXPECT_THROW(batch.runStates({Eigen::VectorXd::Zero(3)}), kfb::InvalidArgument);
}

TEST(OpenLoopBatch, IsIdenticalForAnyThreadCountAndRecordsFailures) {
  const kfb::GstModel model;
  kfb::OpenLoopOptions options;
  options.max_nodes = 365;
  const std::vector<kfb::StartSpec> starts = {
      {8, 4, 0, 0}, {9, -1.5, 0, 0}, {11, 6, 0, 0}, {2, 3, 0, 0}};
  const auto one = kfb::OpenLoopBatch(model, options, 0.2, 22.0, 1).run(starts);
  std::vector<std::pair<long, long>> calls;
  const auto two =
      kfb::OpenLoopBatch(model, options, 0.2, 22.0, 2).run(starts, [&](long done, long total) {
        calls.emplace_back(done, total);
      });
  ASSERT_EQ(calls.size(), 5u);  // (0, 4) first, then one call per finished start, in order
  for (long k = 0; k < 5; ++k) EXPECT_EQ(calls[k], std::make_pair(k, 4L));
  ASSERT_EQ(one.records.size(), 4u);
  EXPECT_EQ(one.numFailed(), 1u);
  EXPECT_FALSE(one.records[1].converged);
  EXPECT_EQ(one.records[1].status, "max_nodes");
  EXPECT_NE(one.records[1].message.find("more than max_nodes = 365"), std::string::npos)
      << one.records[1].message;
  for (std::size_t i : {0u, 2u, 3u})
    EXPECT_TRUE(one.records[i].converged) << one.records[i].message;
  // Samples of the converged starts only, ids = start indices, in order; bit-identical.
  EXPECT_EQ(one.samples.size(), 3 * 111);
  EXPECT_EQ(one.samples.trajectory.front(), 0);
  EXPECT_EQ(one.samples.trajectory.back(), 3);
  EXPECT_TRUE(one.samples.x == two.samples.x);
  EXPECT_TRUE(one.samples.y == two.samples.y);
  EXPECT_EQ(one.samples.trajectory, two.samples.trajectory);
  EXPECT_THROW(kfb::OpenLoopBatch(model, options, 0.015, 22.0, 1), kfb::InvalidArgument);
  // Bad input is no failed solve: it ends the batch with the solver's own message.
  const kfb::OpenLoopBatch batch(model, kfb::OpenLoopOptions(), 0.2, 22.0, 2);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] {
        batch.run({{8, 4, 0, 0}, {nan, 0, 0, 0}});
      },
      {"dx = nan"}));
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] {
        batch.run({{4, -2, 0, 0}});
      },
      {"x0 starts inside the obstacle"}));
  // Sampling up to t = 10 keeps t = 0, 0.2, …, 10.
  const auto early = kfb::OpenLoopBatch(model, options, 0.2, 10.0, 2).run({{8, 4, 0, 0}});
  EXPECT_EQ(early.samples.size(), 51);
  EXPECT_NEAR(early.samples.time(50), 10.0, 1e-12);
}

// A checkpoint in memory that asks to stop once `stop_after` parts are saved.
class MemoryCheckpoint : public kfb::OpenLoopCheckpoint {
 public:
  std::optional<kfb::OpenLoopPart> load(long index) override {
    const auto it = parts.find(index);
    return it == parts.end() ? std::nullopt : std::optional<kfb::OpenLoopPart>(it->second);
  }
  void save(long index, const kfb::OpenLoopPart& part) override {
    parts[index] = part;
    ++saves;
  }
  bool stopRequested() const override { return stop_after >= 0 && saves >= stop_after; }

  std::map<long, kfb::OpenLoopPart> parts;
  std::atomic<long> saves{0};
  long stop_after = -1;
};

// Stopped half way, a batch keeps what it finished; resumed, it solves only the rest and gives
// the result of an uninterrupted run, bit for bit, whatever the threads.
TEST(OpenLoopBatch, ResumesFromItsCheckpointToTheUninterruptedResult) {
  const kfb::GstModel model;
  const std::vector<kfb::StartSpec> starts = {{8, 4, 0, 0}, {11, 6, 0, 0}, {2, 3, 0, 0},
                                              {6, 5, 0, 0}, {10, 4, 0, 0}, {4, 6, 0, 0}};
  kfb::OpenLoopOptions options;
  options.rel_tol = 1e-3;
  const auto whole = kfb::OpenLoopBatch(model, options, 0.5, 22.0, 1).run(starts);
  EXPECT_EQ(whole.resumed, 0);

  MemoryCheckpoint checkpoint;
  checkpoint.stop_after = 2;
  const kfb::OpenLoopBatch batch(model, options, 0.5, 22.0, 2);
  EXPECT_TRUE(kfb_test::throwsWith<kfb::Interrupted>([&] { batch.run(starts, {}, &checkpoint); },
                                                     {"stopped on request", "of 6 solves"}));
  const long kept = static_cast<long>(checkpoint.parts.size());
  ASSERT_GE(kept, 2);  // the running solves finish and are saved
  ASSERT_LT(kept, 6);

  checkpoint.stop_after = -1;
  checkpoint.saves = 0;
  std::vector<long> progress;
  const auto resumed = batch.run(
      starts, [&](long done, long) { progress.push_back(done); }, &checkpoint);
  EXPECT_EQ(resumed.resumed, kept);
  EXPECT_EQ(checkpoint.saves, 6 - kept);  // each missing start solved once, nothing twice
  EXPECT_EQ(progress.front(), kept);
  EXPECT_EQ(progress.back(), 6);
  EXPECT_TRUE(resumed.samples.x == whole.samples.x);
  EXPECT_TRUE(resumed.samples.y == whole.samples.y);
  EXPECT_EQ(resumed.samples.trajectory, whole.samples.trajectory);
  for (std::size_t i = 0; i < starts.size(); ++i)
    EXPECT_EQ(resumed.records[i].cost, whole.records[i].cost) << i;

  // Full states resume the same way.
  std::vector<Eigen::VectorXd> states;
  for (const auto& s : starts) states.push_back(model.startState(s.dx, s.dy, s.vx, s.vy));
  MemoryCheckpoint from_states;
  from_states.parts[3] = checkpoint.parts.at(3);
  const auto by_state = batch.runStates(states, {}, &from_states);
  EXPECT_EQ(by_state.resumed, 1);
  EXPECT_EQ(from_states.saves, 5);
  EXPECT_TRUE(by_state.samples.x == whole.samples.x);
}

}  // namespace
