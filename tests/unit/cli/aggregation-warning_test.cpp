// SPDX-License-Identifier: BSD-3-Clause
// The pipeline's warning about an aggregation whose rounds ran from a failing law.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "aggregation.hpp"

namespace {

kfb::AggregationRound round(long loops, long missed) {
  kfb::AggregationRound r;
  r.loops = loops;
  r.missed_target = missed;
  return r;
}

TEST(AggregationWarning, NamesTheFirstRoundWhoseLawMissedTheTargetFromMostOfThePool) {
  EXPECT_EQ(kfb::cli::aggregationWarning({}), "");
  EXPECT_EQ(kfb::cli::aggregationWarning({round(200, 0), round(200, 100)}), "")
      << "half the pool is not most of it";
  // The collapse measured in docs/coverage.md: the law after round 1 missed from 165 of 200.
  const std::string warning =
      kfb::cli::aggregationWarning({round(200, 0), round(200, 165), round(200, 190)});
  EXPECT_NE(warning.find("aggregation round 2: the law fitted after round 1 missed the target "
                         "from 165 of its 200 pool loops"),
            std::string::npos)
      << warning;
  EXPECT_NE(warning.find("pipeline.vkoga.gamma_grid"), std::string::npos);
  // The selection measured to hold the coverage (docs/coverage.md, "Choosing γ by closed loops").
  EXPECT_NE(warning.find("gamma_selection: validation_success"), std::string::npos) << warning;
  EXPECT_NE(kfb::cli::aggregationWarning({round(10, 6)}).find("the law fitted first"),
            std::string::npos);
}

}  // namespace
