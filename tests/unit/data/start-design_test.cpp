// SPDX-License-Identifier: BSD-3-Clause
// Start designs in a box: the Halton sequence's defining property, the uniform draws against
// uniformStarts(), and the feasibility filter against the body obstacle.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "kfb/data/start-design.hpp"
#include "kfb/data/start-shorthand.hpp"
#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"

namespace {

TEST(StartDesign, RadicalInverseMirrorsTheDigits) {
  EXPECT_EQ(kfb::radicalInverse(0, 2), 0.0);
  EXPECT_EQ(kfb::radicalInverse(1, 2), 0.5);
  EXPECT_EQ(kfb::radicalInverse(6, 2), 0.375);              // 110₂ → 0.011₂
  EXPECT_NEAR(kfb::radicalInverse(5, 3), 7.0 / 9, 1e-15);   // 12₃ → 0.21₃
  EXPECT_NEAR(kfb::radicalInverse(8, 7), 8.0 / 49, 1e-15);  // 11₇ → 0.11₇
}

TEST(StartDesign, HaltonPointsFillEachCoordinateEvenly) {
  // Without constraints: 2⁶ consecutive points of base 2 hit each of the 64 dyadic intervals
  // once, 3⁴ of base 3 each of the 81 triadic ones (van der Corput).
  const kfb::StartBox box{{0, 64}, {0, 81}, {-1, 1}, {-1, 1}};
  const kfb::StartShorthand shorthand{{{{0}, {1}, {2}, {3}}}};
  std::size_t draws = 0;
  const auto starts =
      kfb::feasibleStarts(kfb::StartSequence::kHalton, 81, 63, box, shorthand, 4, nullptr, &draws);
  EXPECT_EQ(draws, 81u);
  std::set<int> x_cells, y_cells;
  for (std::size_t k = 1; k <= 64; ++k)
    x_cells.insert(int(std::floor(starts[k].dx + 1e-9)));  // indices 65 … 128
  for (const auto& s : starts) y_cells.insert(int(std::floor(s.dy + 1e-9)));
  EXPECT_EQ(x_cells.size(), 64u);
  EXPECT_EQ(y_cells.size(), 81u);
}

// Weighted entries: the value times the weight; without weights every weight is 1.
TEST(StartShorthand, WeightedEntriesScaleTheValue) {
  kfb::StartShorthand s{{{{0, 2}, {1}, {}, {3}}}};
  EXPECT_EQ(s.apply({2, 3, 4, 5}, 4), Eigen::Vector4d(2, 3, 2, 5));
  s.weights[0] = {0.5, -1};
  s.weights[3] = {3};
  EXPECT_EQ(s.apply({2, 3, 4, 5}, 4), Eigen::Vector4d(1, 3, -2, 15));
  EXPECT_EQ(s.atRest(Eigen::Vector4d(1, 3, -2, 15)), Eigen::Vector4d(1, 3, -2, 0));
  s.weights[1] = {1, 2};
  EXPECT_THROW(s.apply({2, 3, 4, 5}, 4), kfb::InvalidArgument);
}

TEST(StartDesign, UniformDrawsAreUniformStartsAndSkipStartsInTheBall) {
  const kfb::GstModel model;
  const auto body = kfb::makeGstBodyObstacle(model);
  const kfb::StartBox box{{2, 11}, {-1.5, 6}, {-10, 10}, {-10, 10}};
  std::size_t draws = 0;
  const auto starts =
      kfb::feasibleStarts(kfb::StartSequence::kUniform, 50, 7, box, kfb::gstStartShorthand(model),
                          model.stateDim(), &body, &draws);
  ASSERT_EQ(starts.size(), 50u);
  EXPECT_GT(draws, 50u);  // some of the box puts a node in the ball
  const auto all = kfb::uniformStarts(draws, 7, box.dx, box.dy, box.vx, box.vy);
  std::size_t kept = 0;
  for (const auto& s : all) {
    const bool outside = body.maxConstraint(model.startState(s.dx, s.dy, s.vx, s.vy)) < 0;
    if (!outside) continue;
    ASSERT_LT(kept, starts.size());
    EXPECT_EQ(starts[kept].dx, s.dx);
    EXPECT_EQ(starts[kept].vy, s.vy);
    ++kept;
  }
  EXPECT_EQ(kept, starts.size());
  // A box inside the ball has no feasible start: refused, saying so.
  const kfb::StartBox inside{{4, 4.5}, {-2, -1.5}, {0, 0}, {0, 0}};
  EXPECT_THROW(kfb::feasibleStarts(kfb::StartSequence::kHalton, 3, 0, inside,
                                   kfb::gstStartShorthand(model), model.stateDim(), &body),
               kfb::InvalidArgument);
  EXPECT_THROW(kfb::feasibleStarts(kfb::StartSequence::kHalton, 3, 0,
                                   kfb::StartBox{{1, 0}, {0, 0}, {0, 0}, {0, 0}},
                                   kfb::gstStartShorthand(model), model.stateDim(), nullptr),
               kfb::InvalidArgument);
}

}  // namespace
