// SPDX-License-Identifier: BSD-3-Clause
// A model that is not the GST, end to end through the kfb binary: the mass–spring chain with a
// wall of examples/custom-model writes itself as a Matrix Market directory, and kfb data →
// train → closed-loop run on it through the config's model.matrix_market (as do reproduce and
// robustness). The truth is the penalised open-loop optimum from the same starts (kfb open-loop):
// from rest starts between the grid's, the surrogate law must reach the target at the optimum's
// cost and stay behind the wall as the optimum does, where the obstacle-free LQR law goes far
// past it. Under a second of solves.
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "kfb_test/cli-runner.hpp"

namespace {

namespace fs = std::filesystem;

class CustomModel : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("kfb-custom-model-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const std::string write = "'" + std::string(KFB_EXAMPLE_CUSTOM_MODEL) + "' '" +
                              (dir_ / "chain").string() + "' >/dev/null";
    ASSERT_EQ(std::system(write.c_str()), 0);
    // The training grid: rest starts left of the target (the chain has no y: dy is one value).
    std::ofstream(dir_ / "config.json")
        << R"({"model": {"matrix_market": ")" + (dir_ / "chain").string() + R"("},
      "pipeline": {"grid": {"dx": [-3, -1, 0.25], "dy": [0, 0, 1]}, "sample_until": 12,
                   "lqr": {"trajectories": 200, "dx": [-3, 0], "dy": [0, 0],
                           "vx": [-2, 2], "vy": [0, 0]},
                   "vkoga": {"linear_centers": 8, "centers": 150, "gamma_grid": [0.1, 0.3, 1]}},
      "robustness": {"starts": [[-2.6, 0, 0, 0], [-1.4, 0, 0, 0]],
                     "grid": {"dx": [-2, -2, 1], "dy": [0, 0, 1], "vx": [0, 0, 1],
                              "vy": [0, 0, 1]}}})";
  }
  void TearDown() override { fs::remove_all(dir_); }

  nlohmann::json kfb(const std::string& args) {
    const auto r = kfb_test::runKfb(
        KFB_CLI_PATH, args + " --config '" + (dir_ / "config.json").string() + "'", dir_);
    EXPECT_EQ(r.exit_code, 0) << args << "\n" << r.err;
    return r.exit_code == 0 ? r.json() : nlohmann::json::object();
  }
  std::string path(const char* name) const { return "'" + (dir_ / name).string() + "'"; }

  fs::path dir_;
};

TEST_F(CustomModel, ChainWithAWallThroughDataTrainAndClosedLoop) {
  const auto data = kfb("data --out " + path("data"));
  EXPECT_EQ(data["obstacle"]["starts"], 9);
  EXPECT_EQ(data["obstacle"]["failed"], 0);
  EXPECT_EQ(data["lqr"]["trajectories"], 200);
  const auto train = kfb("train --data " + path("data") + " --out " + path("chain.kfbs"));
  EXPECT_LT(train["stage2"]["max_residual"].get<double>(),
            0.01 * train["residual_before_stage2"].get<double>());

  for (const char* x0 : {"-2.6,0,0,0", "-1.4,0,0,0"}) {
    SCOPED_TRACE(x0);
    const std::string start = std::string(" --x0 ") + x0;
    const auto optimum = kfb("open-loop" + start);
    ASSERT_EQ(optimum["status"], "converged");
    const auto surrogate = kfb("closed-loop --surrogate " + path("chain.kfbs") + start);
    const auto lqr = kfb("closed-loop --law lqr" + start);
    const double x0_norm = 2 * std::abs(std::stod(x0));  // four masses displaced alike
    EXPECT_LE(surrogate["final_state_norm"].get<double>(), 1e-2 * x0_norm);
    const double cost = optimum["cost"].get<double>();
    EXPECT_LE(surrogate["cost"].get<double>(), 1.01 * cost);
    EXPECT_GE(surrogate["cost"].get<double>(), (1 - 1e-6) * cost);  // the optimum is optimal
    const double wall_ol = std::max(0.0, optimum["max_penetration"].get<double>());
    EXPECT_LE(std::max(0.0, surrogate["max_penetration"].get<double>()), wall_ol + 1e-3);
    // The wall binds: the law that knows no wall goes far past it.
    EXPECT_GT(lqr["max_penetration"].get<double>(), wall_ol + 0.1);
  }
}

TEST_F(CustomModel, ReproduceAndRobustnessRunOnTheImportedSystem) {
  const auto table = kfb("reproduce --out " + path("results"));
  ASSERT_EQ(table["table1"].size(), 4u);  // the config's two starts, with and without the wall
  for (const auto& row : table["table1"]) EXPECT_TRUE(row["success"].get<bool>()) << row;
  EXPECT_TRUE(table["figures"].is_string());  // the GST's figures are not drawn
  const auto study = kfb("robustness --surrogate " + path("results/surrogate.kfbs") + " --out " +
                         path("robustness"));
  EXPECT_EQ(study["starts"], 3);
  // One input and no material parameters: no pulses of the gripper, no mismatched plants.
  EXPECT_TRUE(study["scenarios_not_run"].contains("pulses"));
  EXPECT_TRUE(study["scenarios_not_run"].contains("mismatch"));
  EXPECT_EQ(study["summary"][0]["scenario"], "nominal");
  EXPECT_EQ(study["summary"][0]["surrogate"]["successes"], 3);
}

}  // namespace
