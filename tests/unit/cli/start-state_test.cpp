// SPDX-License-Identifier: BSD-3-Clause
#include "start-state.hpp"

#include <gtest/gtest.h>

#include "kfb/errors.hpp"

namespace {

using kfb::cli::parseStartState;

TEST(CliStartState, FourNumbersAreARigidTranslation) {
  const kfb::GstModel model;
  const Eigen::VectorXd x = parseStartState("8,4,0,-10", model);
  EXPECT_EQ(x, model.startState(8, 4, 0, -10));
  EXPECT_EQ(parseStartState(" 8, 4.5e0,0,1", model), model.startState(8, 4.5, 0, 1));
}

TEST(CliStartState, AllNEntriesAreTakenAsTheState) {
  const kfb::GstModel model;
  std::string text;
  for (int i = 0; i < model.stateDim(); ++i) text += (i ? "," : "") + std::to_string(i);
  const Eigen::VectorXd x = parseStartState(text, model);
  for (int i = 0; i < model.stateDim(); ++i) EXPECT_EQ(x(i), i);
}

TEST(CliStartState, BadInputNamesTheProblem) {
  const kfb::GstModel model;
  auto error = [&](const std::string& text) {
    try {
      parseStartState(text, model);
    } catch (const kfb::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  EXPECT_NE(error("8,4,0").find("has 3 entries: expected 4"), std::string::npos);
  EXPECT_NE(error("8,4,0,0,1").find("N = 36"), std::string::npos);
  EXPECT_NE(error("8,four,0,0").find("entry 2 'four' is not a finite number"), std::string::npos);
  EXPECT_NE(error("8,4,,0").find("entry 3"), std::string::npos);
  EXPECT_NE(error("8,4,0,nan").find("entry 4"), std::string::npos);
  EXPECT_NE(error("8,4,0,1e999").find("entry 4"), std::string::npos);
  EXPECT_NE(error("8,4,0,0x").find("entry 4"), std::string::npos);
  EXPECT_NE(error("").find("entry 1"), std::string::npos);
}

}  // namespace
