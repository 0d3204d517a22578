// SPDX-License-Identifier: BSD-3-Clause
#include "config.hpp"

#include <gtest/gtest.h>

#include "kfb/errors.hpp"

namespace {

using kfb::cli::parseConfig;

std::string errorOf(const std::string& text) {
  try {
    parseConfig(text, "<test>");
  } catch (const kfb::InvalidArgument& e) {
    return e.what();
  }
  return "no exception";
}

// Every default against the benchmark's definition (docs/benchmark.md §1–5), not against the
// library's own defaults.
TEST(CliConfig, EmptyObjectGivesTheSpecDefaults) {
  const auto c = parseConfig("{}", "<test>").gst;
  EXPECT_EQ(c.mesh.Lx, 3);
  EXPECT_EQ(c.mesh.Ly, 2);
  EXPECT_EQ(c.mesh.thickness, 1);
  EXPECT_EQ(c.mesh.nx, 3);
  EXPECT_EQ(c.mesh.ny, 2);
  EXPECT_EQ(c.material.young, 100);
  EXPECT_EQ(c.material.poisson, 0.3);
  EXPECT_EQ(c.material.density, 1);
  EXPECT_EQ(c.gripper.mass, 1);
  EXPECT_EQ(c.damping.alpha, 0.1);
  EXPECT_EQ(c.damping.beta, 0.05);
  EXPECT_EQ(c.cost.q_pos, 1);
  EXPECT_EQ(c.cost.q_vel, 1);
  EXPECT_EQ(c.cost.r_u, 0.1);
  EXPECT_EQ(c.obstacle.center(0), 5);
  EXPECT_EQ(c.obstacle.center(1), -1.5);
  EXPECT_EQ(c.obstacle.radius, 2);
  EXPECT_EQ(c.obstacle.beta, 10);
  EXPECT_EQ(c.horizon, 22);
}

TEST(CliConfig, DefaultJsonRoundTrips) {
  // What `kfb config` prints parses back to the same values, key for key.
  const auto printed = kfb::cli::toJson(kfb::cli::Config{});
  const auto reparsed = kfb::cli::toJson(parseConfig(printed.dump(), "<test>"));
  EXPECT_EQ(printed, reparsed);
  EXPECT_EQ(printed["obstacle"]["radius"], 2.0);
  EXPECT_EQ(printed["cost"]["r_u"], 0.1);
  // Without reduction.modes, r comes from the default tolerance; with it, the tolerance is unused.
  EXPECT_EQ(printed["reduction"]["tol"], kfb::cli::ReductionConfig::kDefaultTol);
  EXPECT_TRUE(printed["reduction"]["modes"].is_null());
  const auto fixed = kfb::cli::toJson(parseConfig(R"({"reduction": {"modes": 4}})", "<test>"));
  EXPECT_EQ(fixed["reduction"]["modes"], 4);
  EXPECT_TRUE(fixed["reduction"]["tol"].is_null());
  EXPECT_EQ(kfb::cli::toJson(parseConfig(fixed.dump(), "<test>")), fixed);
}

TEST(CliConfig, ValuesAreRead) {
  const auto c = parseConfig(
                     R"({"mesh": {"nx": 6, "ny": 4.0, "Lx": 2.5}, "obstacle": {"center": [1, 2]},
          "damping": {"alpha": 0}, "horizon": 30})",
                     "<test>")
                     .gst;
  EXPECT_EQ(c.mesh.nx, 6);
  EXPECT_EQ(c.mesh.ny, 4);
  EXPECT_EQ(c.mesh.Lx, 2.5);
  EXPECT_EQ(c.obstacle.center(1), 2);
  EXPECT_EQ(c.damping.alpha, 0);
  EXPECT_EQ(c.horizon, 30);
}

TEST(CliConfig, ErrorsNameTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"{", "not valid JSON"},
      // Found by the config fuzzer: a number that overflows a double is a JSON error, not a crash.
      {R"({"horizon": 1E400})", "not valid JSON"},
      {R"({"obstacle": {"center": [1, "x"]}})", "obstacle.center[1]"},
      {R"({"pipeline": {"vkoga": {"gamma_grid": [0.1, -1]}}})", "gamma_grid"},
      {R"({"pipeline": {"grid": {"dx": [2, 1, 0.5]}}})", "pipeline.grid.dx"},
      {"[1, 2]", "must be an object"},
      {R"({"mesh": {"nz": 3}})", "unknown config key 'mesh.nz'"},
      {R"({"meshes": {}})", "unknown config key 'meshes'"},
      {R"({"mesh": 3})", "'mesh' must be an object"},
      {R"({"mesh": {"nx": 3.5}})", "'mesh.nx' must be an integer"},
      {R"({"mesh": {"nx": "3"}})", "'mesh.nx' must be an integer, got a string"},
      {R"({"mesh": {"nx": 1e12}})", "'mesh.nx'"},
      {R"({"mesh": {"nx": 0}})", "mesh.nx = 0 is out of range"},
      {R"({"material": {"young": -1}})", "material.young = -1 is out of range"},
      {R"({"material": {"young": true}})", "'material.young' must be a number, got a boolean"},
      {R"({"material": {"poisson": 0.5}})",
       "material.poisson = 0.5 is out of range: expected a number in (-1, 0.5)"},
      {R"({"material": {"poisson": -1}})", "material.poisson"},
      {R"({"obstacle": {"center": [1, 2, 3]}})", "'obstacle.center' must be an array of 2 numbers"},
      {R"({"obstacle": {"center": [1, null]}})", "'obstacle.center[1]' must be a number"},
      {R"({"horizon": null})", "'horizon' must be a number, got null"},
      {R"({"horizon": -22})", "horizon = -22 is out of range"},
      {R"({"reduction": {"tol": 1}})",
       "'reduction.tol' = 1 is out of range: expected a number in (0, 1)"},
      {R"({"reduction": {"modes": 4, "tol": 0.01}})",
       "'reduction.modes' and 'reduction.tol' both set"},
      {R"({"coverage": {"replanning": {"plan_tol": 0.01}}})",
       "'coverage.replanning.plan_tol' = 0.01 is out of range: expected a number in [1e-13, 1e-3]"},
      {R"({"coverage": {"replanning": {"deviation": -0.1}}})", "coverage.replanning.deviation"},
      {R"({"coverage": {"replanning": {"warm_start": 1}}})",
       "'coverage.replanning.warm_start' must be true or false"},
  };
  for (const auto& [text, expected] : cases)
    EXPECT_NE(errorOf(text).find(expected), std::string::npos)
        << "config " << text << " gave: " << errorOf(text);
}

TEST(CliConfig, MissingFileIsAFileError) {
  EXPECT_THROW(kfb::cli::loadConfig("no/such/config.json"), kfb::FileError);
}

}  // namespace
