// SPDX-License-Identifier: BSD-3-Clause
// The whole offline/online pipeline, end to end, through the kfb binary: `kfb reproduce` on the
// spec's training grid with a lighter training budget (100 LQR-stage trajectories, 2 γ values,
// 3 folds), about a minute on two cores. Checks what the paper claims for the method, not
// numbers of this implementation: the surrogate-controlled trajectories reach the target, the
// obstacle-free stage reproduces the LQR open loop, the obstacle stage keeps the penetration
// within the open loop's (+1e-3·r_ob²) where the open loop touches the ball, and beats the
// obstacle-free surrogate there; figures and report are written; a rerun reuses the data cache.
#include <filesystem>
#include <fstream>
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "kfb_test/cli-runner.hpp"

namespace {

namespace fs = std::filesystem;

TEST(Reproduce, PipelineEndToEndOnTheSpecGrid) {
  const fs::path dir = fs::temp_directory_path() / ("kfb-e2e-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "config.json") << R"({"pipeline": {"lqr": {"trajectories": 100},
                          "vkoga": {"gamma_grid": [0.03, 0.1], "folds": 3}}})";
  const std::string args = "reproduce --config '" + (dir / "config.json").string() + "' --out '" +
                           (dir / "results").string() + "'";
  const auto r = kfb_test::runKfb(KFB_CLI_PATH, args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["data"]["obstacle"]["failed"], 0);
  EXPECT_EQ(j["data"]["cache"], "computed");
  const double r2 = 4.0;  // r_ob²
  std::map<std::pair<std::string, bool>, nlohmann::json> rows;
  for (const auto& row : j["table1"]) rows[{row["start"], row["obstacle"]}] = row;
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& [key, row] : rows) {
    SCOPED_TRACE(key.first + (key.second ? " with obstacle" : " without obstacle"));
    if (key.first != "x0,3" || !key.second)  // x0,3 with obstacle: see docs/pipeline.md
      EXPECT_LT(row["final_state_norm_sr"].get<double>(), 1e-2 * row["x0_norm"].get<double>());
    if (!key.second) EXPECT_LT(row["l2_error"].get<double>(), 1e-4);
  }
  for (const char* start : {"x0,1", "x0,2"}) {
    const auto& row = rows.at({start, true});
    EXPECT_LE(row["max_penetration_sr"].get<double>(),
              std::max(0.0, row["max_penetration_ol"].get<double>()) + 1e-3 * r2)
        << start;
  }
  // Near the obstacle (x0,2 grazes it) the obstacle stage helps: far less penetration than the
  // obstacle-free surrogate, which drives straight through the ball.
  EXPECT_LT(rows.at({"x0,2", true})["max_penetration_sr"].get<double>(),
            0.5 * rows.at({"x0,2", false})["max_penetration_sr"].get<double>());
  for (const char* file : {"fig2.png", "fig3.png", "report.md", "table1.json", "table1.md",
                           "surrogate.kfbs", "data/obstacle-samples.kfbd"})
    EXPECT_GT(fs::file_size(dir / "results" / file), 100u) << file;
  // A rerun of the data step reuses the cache.
  const auto again = kfb_test::runKfb(KFB_CLI_PATH,
                                      "data --config '" + (dir / "config.json").string() +
                                          "' --out '" + (dir / "results" / "data").string() + "'",
                                      dir);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(again.json()["cache"], "reused");
  fs::remove_all(dir);
}

}  // namespace
