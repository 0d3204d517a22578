// SPDX-License-Identifier: BSD-3-Clause
// The whole offline/online pipeline, end to end, through the kfb binary: `kfb reproduce` on the
// spec's training grid with a lighter training budget (100 LQR-stage trajectories, 2 γ values,
// 3 folds), about a minute on two cores. Checks what the paper claims for the method, not
// numbers of this implementation: the 260 grid starts of the spec all solve; the
// surrogate-controlled trajectories reach the target, the obstacle-free stage reproduces the LQR
// open loop, the obstacle stage tracks the open loop (L2 ≤ 1e-2, cost within 2 % above the
// optimum) and keeps the penetration within the open loop's (+1e-3·r_ob²) where the open loop
// touches the ball, and beats the obstacle-free surrogate there; every row carries its verdict;
// figures and report are written; a rerun reuses the data cache.
//
// Today x0,3 with the obstacle fails (the body goes through the ball: the training data have no
// velocities, docs/pipeline.md). The test asserts that verdict, so it must change when the
// coverage work fixes the row.
#include <algorithm>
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
                          "vkoga": {"gamma_grid": [0.03, 0.1], "folds": 3}},
                          "coverage": {"starts": 20}})";
  const std::string args = "reproduce --config '" + (dir / "config.json").string() + "' --out '" +
                           (dir / "results").string() + "'";
  const auto r = kfb_test::runKfb(KFB_CLI_PATH, args, dir);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["data"]["obstacle"]["starts"], 260);  // the spec's grid (reference values)
  EXPECT_EQ(j["data"]["obstacle"]["failed"], 0);
  EXPECT_EQ(j["data"]["cache"], "computed");
  const double r2 = 4.0;  // r_ob²
  std::map<std::pair<std::string, bool>, nlohmann::json> rows;
  for (const auto& row : j["table1"]) rows[{row["start"], row["obstacle"]}] = row;
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& [key, row] : rows) {
    SCOPED_TRACE(key.first + (key.second ? " with obstacle" : " without obstacle"));
    const bool expected_failure = key.first == "x0,3" && key.second;
    EXPECT_EQ(row["success"].get<bool>(), !expected_failure) << row;
    EXPECT_EQ(row["reached"].get<bool>(),
              row["final_state_norm_sr"].get<double>() <= 1e-2 * row["x0_norm"].get<double>());
    EXPECT_EQ(row["success"].get<bool>(),
              row["reached"].get<bool>() && row["penetration_ok"].get<bool>());
    if (!key.second) EXPECT_LT(row["l2_error"].get<double>(), 1e-4);
    if (expected_failure) {
      // Through the ball: far deeper than the open loop, which goes around it.
      EXPECT_FALSE(row["penetration_ok"].get<bool>());
      EXPECT_GT(row["max_penetration_sr"].get<double>(), 1.0);
      continue;
    }
    EXPECT_LT(row["final_state_norm_sr"].get<double>(), 1e-2 * row["x0_norm"].get<double>());
    const double cost_ol = row["cost_ol"].get<double>(), cost_sr = row["cost_sr"].get<double>();
    EXPECT_LE(cost_sr, 1.02 * cost_ol);
    EXPECT_GE(cost_sr, (1 - 1e-6) * cost_ol);  // the open loop is optimal
  }
  EXPECT_EQ(j["table1_failed_rows"], 1);
  for (const char* start : {"x0,1", "x0,2"})
    EXPECT_LE(rows.at({start, true})["l2_error"].get<double>(), 1e-2) << start;
  // The failed row is visible where the table is shown, and warned about on stderr.
  const std::string markdown = kfb_test::slurp(dir / "results" / "table1.md");
  EXPECT_EQ(std::count_if(markdown.begin(), markdown.end(), [](char c) { return c == '\n'; }),
            8);  // header, rule, six rows
  EXPECT_NE(markdown.find("| x0,3 | yes |"), std::string::npos);
  EXPECT_NE(markdown.find("**FAILED**"), std::string::npos);
  EXPECT_NE(kfb_test::slurp(dir / "results" / "report.md").find("1 of 6 rows failed"),
            std::string::npos);
  EXPECT_NE(r.err.find("kfb: warning: Table 1 row x0,3 with obstacle failed"), std::string::npos)
      << r.err;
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
  // The coverage study ran on the trained surrogate: every start judged (its optimum converged),
  // the rate its successes, and the report shows the table.
  const auto& coverage = j["coverage"];
  EXPECT_EQ(coverage["starts"], 20);
  EXPECT_EQ(coverage["open_loop"]["failed"], 0);
  EXPECT_EQ(coverage["offline_open_loop_solves"], 260);
  for (const char* law : {"surrogate", "lqr"}) {
    EXPECT_EQ(coverage[law]["judged"], 20) << law;
    EXPECT_DOUBLE_EQ(coverage[law]["success_rate"].get<double>(),
                     coverage[law]["successes"].get<double>() / 20)
        << law;
  }
  EXPECT_NE(kfb_test::slurp(dir / "results" / "report.md").find("## Coverage"), std::string::npos);
  EXPECT_TRUE(fs::exists(dir / "results" / "coverage" / "coverage.json"));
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
