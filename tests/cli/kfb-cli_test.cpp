// SPDX-License-Identifier: BSD-3-Clause
// Runs the real kfb binary and checks what a user sees: exit code, stdout JSON, stderr message.
#include <sys/wait.h>

#include <algorithm>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unsupported/Eigen/SparseExtra>
#include "kfb_test/cli-runner.hpp"
#include "kfb_test/eigen-matchers.hpp"

#include "kfb/bvp/collocation-solver.hpp"
#include "kfb/data/sample-set-file.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"

namespace {

namespace fs = std::filesystem;

using kfb_test::CliResult;
using kfb_test::slurp;

class KfbCli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ =
        fs::temp_directory_path() /
        ("kfb-cli-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
         "-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path writeConfig(const std::string& text) {
    const fs::path p = dir_ / "config.json";
    std::ofstream(p) << text;
    return p;
  }

  CliResult run(const std::string& args) { return kfb_test::runKfb(KFB_CLI_PATH, args, dir_); }

  // Bad input: exit code 2, nothing on stdout, one line on stderr containing `expected`.
  void expectBadInput(const std::string& args, const std::string& expected) {
    const CliResult r = run(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\nstderr: " << r.err;
    EXPECT_TRUE(r.out.empty()) << args << "\nstdout: " << r.out;
    EXPECT_NE(r.err.find(expected), std::string::npos) << args << "\nstderr: " << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << args << "\nstderr: " << r.err;
  }

  fs::path dir_;
};

TEST_F(KfbCli, ModelReportsTheSpecDimensions) {
  const CliResult r = run("model");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["N"], 36);
  EXPECT_EQ(j["n_free_nodes"], 8);
  EXPECT_NEAR(j["total_mass"].get<double>(), 7.0, 1e-12);
  // docs/benchmark.md §8
  EXPECT_NEAR(j["omega_min"].get<double>(), 6.089118, 1e-6);
  EXPECT_NEAR(j["omega_max"].get<double>(), 40.587265, 1e-6);
  EXPECT_EQ(j["rigid_modes"], 2);

  const CliResult fine =
      run("model --config '" + writeConfig(R"({"mesh": {"nx": 6, "ny": 4}})").string() + "'");
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(fine.json()["N"], 116);
}

// kfb reduce: every mode kept reproduces the full model (frequencies, LQR values of the test
// starts — x0,1's is the reference value 1163.784577); fewer modes bound the frequencies from
// above (Rayleigh–Ritz); bad input names the flag or the key.
TEST_F(KfbCli, ReduceComparesReductionsWithTheFullModel) {
  const CliResult r = run("reduce --modes 4,16");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["full"]["N"], 36);
  EXPECT_NEAR(j["full"]["lqr"][0]["value"].get<double>(), 1163.784577, 1e-6);
  ASSERT_EQ(j["reductions"].size(), 2u);
  const auto& few = j["reductions"][0];
  const auto& all = j["reductions"][1];
  EXPECT_EQ(few["reduced_N"], 12);
  EXPECT_EQ(all["reduced_N"], 36);
  EXPECT_TRUE(all["first_neglected_omega"].is_null());
  EXPECT_GT(few["first_neglected_omega"].get<double>(), 0);
  for (const auto& e : all["omega"]["relative_error"]) EXPECT_LT(std::abs(e.get<double>()), 1e-9);
  for (const auto& e : few["omega"]["relative_error"]) EXPECT_GT(e.get<double>(), -1e-10);
  for (const auto& v : all["lqr"]) EXPECT_LT(std::abs(v["relative_error"].get<double>()), 1e-10);
  for (const auto& v : few["lqr"]) EXPECT_LT(std::abs(v["relative_error"].get<double>()), 1e-3);
  expectBadInput("reduce --modes 17", "reduction modes = 17");
  const fs::path exported = dir_ / "exported";
  ASSERT_EQ(run("model --export '" + exported.string() + "'").exit_code, 0);
  expectBadInput(
      "reduce --config '" +
          writeConfig(R"({"model": {"matrix_market": ")" + exported.string() + R"("}})").string() +
          "'",
      "needs the GST model's mesh");
}

// kfb reduce --open-loop compare: the full-order costs are the reference values (x0,2 runs into
// the ball: 1195.2147 by scipy); every mode kept gives them in other coordinates, four modes to
// the relative error the row reports.
TEST_F(KfbCli, ReduceComparesOpenLoopCostsWithTheObstacle) {
  const CliResult r = run("reduce --modes 4,16 --open-loop compare");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  const auto& full = j["full"]["open_loop"];
  ASSERT_EQ(full.size(), 3u);
  EXPECT_NEAR(full[1]["cost"].get<double>(), 1195.2147, 1e-5 * 1195.2147);
  EXPECT_NEAR(full[1]["max_penetration"].get<double>(), 0.197, 1e-3);
  const auto& few = j["reductions"][0]["open_loop"];
  const auto& all = j["reductions"][1]["open_loop"];
  for (std::size_t k = 0; k < full.size(); ++k) {
    ASSERT_TRUE(all[k]["converged"].get<bool>()) << all[k];
    const double exact = (all[k]["cost"].get<double>() - full[k]["cost"].get<double>()) /
                         full[k]["cost"].get<double>();
    EXPECT_NEAR(all[k]["relative_error"].get<double>(), exact, 1e-15);
    EXPECT_LT(std::abs(exact), 1e-7) << all[k];
    EXPECT_LT(std::abs(few[k]["relative_error"].get<double>()), 1e-3) << few[k];
  }
  const CliResult reduced_only = run("reduce --modes 4 --open-loop reduced");
  ASSERT_EQ(reduced_only.exit_code, 0) << reduced_only.err;
  EXPECT_FALSE(reduced_only.json()["full"].contains("open_loop"));
  EXPECT_FALSE(reduced_only.json()["reductions"][0]["open_loop"][0].contains("relative_error"));
  expectBadInput("reduce --open-loop both", "--open-loop: expected 'reduced' or 'compare'");
}

TEST_F(KfbCli, ModelExportWritesMatrixMarketFiles) {
  const fs::path out = dir_ / "matrices";
  const CliResult r = run("model --export '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each file, read back, is the matrix the library builds for the default configuration.
  const kfb::GstModel model;
  const kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  const std::map<std::string, Eigen::SparseMatrix<double>> expected = {{"E", model.E()},
                                                                       {"A", model.A()},
                                                                       {"D", model.D()},
                                                                       {"Q", ocp.Q()},
                                                                       {"R", ocp.R().sparseView()}};
  for (const auto& [name, matrix] : expected) {
    const std::string text = slurp(out / (name + ".mtx"));
    EXPECT_EQ(text.rfind("%%MatrixMarket matrix coordinate", 0), 0u) << name;
    Eigen::SparseMatrix<double> loaded;
    ASSERT_TRUE(Eigen::loadMarket(loaded, (out / (name + ".mtx")).string())) << name;
    ASSERT_EQ(loaded.rows(), matrix.rows()) << name;
    ASSERT_EQ(loaded.cols(), matrix.cols()) << name;
    EXPECT_EQ(loaded.nonZeros(), matrix.nonZeros()) << name;
    EXPECT_LE((Eigen::MatrixXd(loaded) - Eigen::MatrixXd(matrix)).cwiseAbs().maxCoeff(),
              1e-12 * Eigen::MatrixXd(matrix).cwiseAbs().maxCoeff())
        << name;
  }
  // The constrained nodes: with them the exported state reproduces maxConstraint.
  std::istringstream csv(slurp(out / "obstacle.csv"));
  std::string line;
  std::getline(csv, line);
  EXPECT_EQ(line, "dof,x,y");
  const auto obstacle = kfb::makeGstObstacle(model);
  const Eigen::VectorXd x = model.startState(4, -1, 0, 0);
  double worst = -1e300;
  int rows = 0;
  for (char comma; std::getline(csv, line); ++rows) {
    std::istringstream row(line);
    int dof = 0;
    double px = 0, py = 0;
    row >> dof >> comma >> px >> comma >> py;
    const Eigen::Vector2d w = obstacle.center() - Eigen::Vector2d(px, py) - x.segment<2>(dof);
    worst = std::max(worst, obstacle.radius() * obstacle.radius() - w.squaredNorm());
  }
  EXPECT_EQ(rows, obstacle.numConstraints());
  EXPECT_NEAR(worst, obstacle.maxConstraint(x), 1e-12);
  const auto problem = nlohmann::json::parse(slurp(out / "problem.json"));
  EXPECT_EQ(problem["N"], 36);
  EXPECT_EQ(problem["obstacle"]["beta"], 10.0);
  EXPECT_EQ(problem["horizon"], 22.0);
}

TEST_F(KfbCli, LqrPrintsValueAndResidual) {
  const CliResult r = run("lqr --x0 8,4,0,0");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_NEAR(j["value"].get<double>(), 1163.784577, 1e-6);
  EXPECT_LE(j["riccati_residual"].get<double>(), 1e-10);
  EXPECT_LT(j["closed_loop_spectral_abscissa"].get<double>(), 0);
  const CliResult fine = run("lqr --x0 8,4,0,-10 --config '" +
                             writeConfig(R"({"mesh": {"nx": 6, "ny": 4}})").string() + "'");
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_LE(fine.json()["riccati_residual"].get<double>(), 1e-10);
}

TEST_F(KfbCli, OpenLoopPrintsSummaryAndWritesTheTrajectoryCsv) {
  const fs::path csv = dir_ / "traj.csv";
  const CliResult r = run("open-loop --x0 8,4,0,0 --no-obstacle --out '" + csv.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_TRUE(j["converged"].get<bool>());
  EXPECT_NEAR(j["cost"].get<double>(), 1163.784577, 1e-5 * 1163.8);  // the LQR value
  EXPECT_GE(j["mesh_nodes"].get<int>(), 61);                         // refined from the initial 61
  EXPECT_GE(j["newton_iterations"].get<int>(), 1);
  EXPECT_GE(j["factorizations"].get<int>(), 1);
  EXPECT_GT(j["seconds"].get<double>(), 0);
  // The time breakdown: each part is a share of the solve (none counted twice), the
  // factorisations a positive one.
  EXPECT_GT(j["time"]["factorizations"].get<double>(), 0);
  for (const char* part : {"mesh", "newton_other", "outside_collocation"}) {
    EXPECT_GE(j["time"][part].get<double>(), 0) << part;
    EXPECT_LT(j["time"][part].get<double>(), j["seconds"].get<double>()) << part;
  }
  std::istringstream text(slurp(csv));
  std::string header, line;
  std::getline(text, header);
  EXPECT_EQ(header.rfind("t,x0,x1,", 0), 0u);
  EXPECT_NE(header.find(",p35,u0,u1"), std::string::npos);
  // Penetration from the CSV's states and the spec's geometry (the 8 free nodes of the 3 × 2
  // mesh of unit squares, the ball at (5, −1.5) with r = 2): the solver's max over the grid, the
  // mesh and the midpoints is at least the grid's, and close to it.
  int rows = 0;
  double grid_penetration = -1e300;
  while (std::getline(text, line)) {
    ++rows;
    std::istringstream row(line);
    std::vector<double> v;
    for (std::string cell; std::getline(row, cell, ',');) v.push_back(std::stod(cell));
    ASSERT_EQ(v.size(), 1u + 36 + 36 + 2);
    for (int node = 0; node < 8; ++node) {
      const double px = node % 4 + v[1 + 2 * node], py = node / 4 + v[2 + 2 * node];
      grid_penetration =
          std::max(grid_penetration, 4.0 - (5 - px) * (5 - px) - (-1.5 - py) * (-1.5 - py));
    }
  }
  EXPECT_EQ(rows, 2201);  // 0, 0.01, …, 22
  EXPECT_GE(j["max_penetration"].get<double>(), grid_penetration - 1e-12);
  EXPECT_LE(j["max_penetration"].get<double>(), grid_penetration + 1e-3);
  EXPECT_LT(j["max_penetration"].get<double>(), 0);  // x0,1 stays clear of the ball
  expectBadInput("open-loop --x0 8,4,0,0 --tol 0", "--tol");
  expectBadInput("open-loop --x0 8,4", "--x0 has 2 entries");
  expectBadInput("open-loop --x0 8,4,0,0 --order 5", "--order");
  expectBadInput("open-loop --x0 8,4,0,0 --threads -1", "--threads");
  // One thread (the default uses all cores): the same solve bit for bit.
  const CliResult one = run("open-loop --x0 8,4,0,0 --no-obstacle --threads 1");
  ASSERT_EQ(one.exit_code, 0) << one.err;
  EXPECT_EQ(one.json()["cost"].get<double>(), j["cost"].get<double>());
  EXPECT_EQ(one.json()["mesh_nodes"], j["mesh_nodes"]);
  // The order-6 formula: the same LQR value on fewer mesh nodes.
  const CliResult six = run("open-loop --x0 8,4,0,0 --no-obstacle --order 6");
  ASSERT_EQ(six.exit_code, 0) << six.err;
  EXPECT_EQ(six.json()["order"], 6);
  EXPECT_NEAR(six.json()["cost"].get<double>(), 1163.784577, 1e-5 * 1163.8);
  EXPECT_LT(six.json()["mesh_nodes"].get<int>(), j["mesh_nodes"].get<int>());
}

// A hard start with a further anchor below the ball: both local optima are reported, each
// converged one in its own CSV, and the answer is the cheaper one.
TEST_F(KfbCli, OpenLoopWithAllStrategiesWritesEachLocalOptimum) {
  const fs::path csv = dir_ / "hard.csv";
  const CliResult r =
      run("open-loop --x0 9,0.34,1.2,-8.3 --all-strategies --anchor 9,-7,0,0 "
          "--anchor 5,-1.5,0,0 --out '" +
          csv.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  const auto& optima = j["local_optima"];
  ASSERT_EQ(optima.size(), 4u);  // β, from rest, from below the ball, from inside the ball
  EXPECT_EQ(optima[3]["status"], "not_converged");
  EXPECT_EQ(optima[3]["message"], "the anchor violates a constraint");
  double cheapest = 1e300;
  std::string cheapest_csv;
  int converged = 0;
  for (const auto& o : optima) {
    if (o["status"] != "converged") {
      EXPECT_FALSE(o.contains("csv"));
      continue;
    }
    ++converged;
    ASSERT_TRUE(fs::exists(o["csv"].get<std::string>())) << o;
    if (o["cost"].get<double>() < cheapest) {
      cheapest = o["cost"].get<double>();
      cheapest_csv = o["csv"].get<std::string>();
    }
  }
  EXPECT_GE(converged, 2);
  EXPECT_EQ(j["cost"].get<double>(), cheapest);
  EXPECT_EQ(slurp(csv), slurp(cheapest_csv));
  expectBadInput("open-loop --x0 9,0,0,0 --anchor 9,0", "--anchor has 2 entries");
  expectBadInput("open-loop --x0 9,0,0,0 --anchor 9,x,0,0", "--anchor: entry 2 'x'");
}

// A solve that fails is a numerical failure: exit 3, the JSON still on stdout (saying why), one
// line on stderr, and no trajectory CSV unless asked for.
TEST_F(KfbCli, OpenLoopThatDoesNotConvergeExitsThree) {
  const fs::path csv = dir_ / "traj.csv";
  // 70 nodes are too few for x0,2 (the LQ step alone needs 74 at the continuation tolerance).
  const std::string args = "open-loop --x0 9,0,0,0 --max-nodes 70 --out '" + csv.string() + "'";
  CliResult r = run(args);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  const auto j = r.json();
  EXPECT_FALSE(j["converged"].get<bool>());
  EXPECT_EQ(j["status"], "max_nodes");
  EXPECT_NE(j["failure"].get<std::string>().find("max_nodes = 70"), std::string::npos) << j;
  EXPECT_EQ(r.err.rfind("kfb: numerical failure: the open-loop solve did not converge", 0), 0u)
      << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  EXPECT_FALSE(fs::exists(csv));
  r = run(args + " --write-failed");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_TRUE(fs::exists(csv));
  // A converged solve under the same flags exits 0 and writes the file.
  fs::remove(csv);
  r = run("open-loop --x0 9,0,0,0 --no-obstacle --max-nodes 400 --out '" + csv.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(r.json().contains("failure"));
  EXPECT_TRUE(fs::exists(csv));
  // Absurd starts are bad input, not a failed solve.
  expectBadInput("open-loop --x0 1e308,4,0,0", "--x0: entry 1 = 1e308 is out of range");
  expectBadInput("closed-loop --law lqr --x0 8,4,0,-2e6", "--x0: entry 4 = -2e6 is out of range");
}

TEST_F(KfbCli, ConfigPrintsTheDefaultsThatModelAccepts) {
  const CliResult r = run("config");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["mesh"]["nx"], 3);
  EXPECT_EQ(r.json()["obstacle"]["center"][1], -1.5);
  const CliResult again = run("model --config '" + writeConfig(r.out).string() + "'");
  EXPECT_EQ(again.exit_code, 0) << again.err;
}

TEST_F(KfbCli, BadInputExitsTwoWithAClearMessage) {
  auto with = [&](const std::string& text) {
    return "--config '" + writeConfig(text).string() + "'";
  };
  expectBadInput("model " + with("{\"mesh\": {"), "not valid JSON");
  expectBadInput("model " + with(R"({"mesh": {"nxx": 3}})"), "unknown config key 'mesh.nxx'");
  expectBadInput("model " + with(R"({"material": {"young": 0}})"),
                 "material.young = 0 is out of range");
  expectBadInput("model " + with(R"({"material": {"young": -5}})"), "material.young");
  expectBadInput("model " + with(R"({"material": {"poisson": 0.5}})"), "material.poisson");
  expectBadInput("model " + with(R"({"material": {"poisson": -1.2}})"), "material.poisson");
  expectBadInput("model " + with(R"({"mesh": {"nx": 0}})"), "mesh.nx = 0 is out of range");
  expectBadInput("lqr --x0 8,4,0", "--x0 has 3 entries");
  expectBadInput("lqr --x0 8,4,zero,0", "--x0: entry 3 'zero' is not a finite number");
  expectBadInput("lqr --x0 8,nan,0,0", "--x0: entry 2 'nan' is not a finite number");
  expectBadInput("lqr", "--x0 is required");
  expectBadInput("open-loop --x0 4,-2,0,0", "x0 starts inside the obstacle");
  expectBadInput("closed-loop --law lqr --x0 4,-2,0,0", "x0 starts inside the obstacle");
  expectBadInput("open-loop --x0 9,0,0,0 --tol 0", "tol");
  expectBadInput("open-loop --x0 9,0,0,0 --frobnicate", "--frobnicate");
  expectBadInput("model --config no-such-file.json", "no-such-file.json");
  expectBadInput("frobnicate", "frobnicate");
}

}  // namespace

namespace {

// Trajectory-like samples R³ → R² with a linear part and a smooth nonlinear residual.
kfb::SampleSet syntheticSamples() {
  auto samples = kfb::SampleSet::empty(3, 2);
  for (int id = 0; id < 12; ++id) {
    const Eigen::Vector3d start = Eigen::Vector3d::Random();
    Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(25, 0.0, 2.4);
    Eigen::MatrixXd x(25, 3), y(25, 2);
    for (int k = 0; k < 25; ++k) {
      x.row(k) = (start.array() * Eigen::Array3d(std::exp(-t(k)), std::cos(t(k)), 1.0)).matrix();
      y(k, 0) = 2 * x(k, 0) + x(k, 1) + 0.3 * std::sin(3 * x(k, 2));
      y(k, 1) = x(k, 1) - x(k, 2) + 0.2 * std::exp(-x(k, 0) * x(k, 0));
    }
    samples.appendTrajectory(id, t, x, y);
  }
  return samples;
}

}  // namespace

// Bring your own model: the exported default GST problem, imported through the config, is the
// same problem — the LQR value and the open-loop costs agree to 1e-12 relative — and bad files
// are named.
TEST_F(KfbCli, ExportedModelImportedThroughTheConfigIsTheSameProblem) {
  const fs::path dir = dir_ / "exported", config = dir_ / "imported.json";
  ASSERT_EQ(run("model --export '" + dir.string() + "'").exit_code, 0);
  std::ofstream(config) << nlohmann::json{{"model", {{"matrix_market", dir.string()}}}}.dump();
  const std::string imported = "--config '" + config.string() + "' ";
  auto relativeGap = [](const nlohmann::json& a, const nlohmann::json& b, const char* key) {
    const double x = a[key].get<double>(), y = b[key].get<double>();
    return std::abs(x - y) / std::abs(x);
  };
  for (const std::string& x0 : {std::string("8,4,0,-10"), std::string("9,0,0,0")}) {
    const CliResult own = run("lqr --x0 " + x0), other = run("lqr " + imported + "--x0 " + x0);
    ASSERT_EQ(other.exit_code, 0) << other.err;
    EXPECT_LE(relativeGap(own.json(), other.json(), "value"), 1e-12) << x0;
    EXPECT_NE(other.json()["model"].get<std::string>().find("matrix_market"), std::string::npos);
    for (const std::string& obstacle : {std::string(), std::string(" --no-obstacle")}) {
      const CliResult a = run("open-loop --x0 " + x0 + obstacle),
                      b = run("open-loop " + imported + "--x0 " + x0 + obstacle);
      ASSERT_EQ(b.exit_code, 0) << b.err;
      EXPECT_LE(relativeGap(a.json(), b.json(), "cost"), 1e-12) << x0 << obstacle;
    }
  }
  // All N entries work as well as the shorthand (problem.json's start_shorthand).
  const kfb::GstModel model;
  const Eigen::VectorXd x = model.startState(8, 4, 0, -10);
  std::string full;
  for (Eigen::Index i = 0; i < x.size(); ++i) full += (i ? "," : "") + std::to_string(x(i));
  const CliResult shorthand = run("closed-loop " + imported + "--law lqr --x0 8,4,0,-10"),
                  entries = run("closed-loop " + imported + "--law lqr --x0 " + full);
  ASSERT_EQ(entries.exit_code, 0) << entries.err;
  EXPECT_LE(relativeGap(shorthand.json(), entries.json(), "cost"), 1e-12);
  EXPECT_LE(relativeGap(run("closed-loop --law lqr --x0 8,4,0,-10").json(), entries.json(), "cost"),
            1e-12);

  // The training data of the imported system are those of the GST model (two grid starts, ten
  // LQR-stage trajectories), and what needs the GST model itself says so.
  const nlohmann::json small = {
      {"pipeline",
       {{"grid", {{"dx", {8, 9, 1}}, {"dy", {4, 4, 1}}}}, {"lqr", {{"trajectories", 10}}}}}};
  nlohmann::json small_imported = small;
  small_imported["model"]["matrix_market"] = dir.string();
  std::ofstream(dir_ / "small.json") << small.dump();
  std::ofstream(dir_ / "small-imported.json") << small_imported.dump();
  for (const char* name : {"small", "small-imported"})
    ASSERT_EQ(run(std::string("data --config '") + (dir_ / name).string() + ".json' --out '" +
                  (dir_ / name).string() + "-data'")
                  .exit_code,
              0)
        << name;
  for (const char* file : {"lqr-samples.kfbd", "obstacle-samples.kfbd"}) {
    const auto own = kfb::loadSampleSet((dir_ / "small-data" / file).string());
    const auto other = kfb::loadSampleSet((dir_ / "small-imported-data" / file).string());
    ASSERT_EQ(own.size(), other.size()) << file;
    EXPECT_EQ(own.trajectory, other.trajectory) << file;
    EXPECT_EIGEN_NEAR(other.x, own.x, 1e-12 * own.x.cwiseAbs().maxCoeff()) << file;
    EXPECT_EIGEN_NEAR(other.y, own.y, 1e-12 * own.y.cwiseAbs().maxCoeff()) << file;
  }
  expectBadInput("model " + imported, "model.matrix_market");
  // Broken files are named with their line.
  const std::string a_text = slurp(dir / "A.mtx");
  std::ofstream(dir / "A.mtx") << a_text.substr(0, a_text.size() / 2);
  expectBadInput("lqr " + imported + "--x0 8,4,0,0", "A.mtx' line");
  std::ofstream(dir / "A.mtx") << a_text;
  std::ofstream(dir / "problem.json") << R"({"N": 35, "horizon": 22})";
  expectBadInput("lqr " + imported + "--x0 8,4,0,0", "problem.json says N = 35");
  std::ofstream(dir / "problem.json") << R"({"N": 36, "horizon": 22})";
  expectBadInput("lqr " + imported + "--x0 8,4,0,0", "expected N = 36");  // no shorthand now
}

// The linear kernel on full-rank data in R³⁶: f/P-greedy picks nearly dependent centres whose
// coefficients cancel, and the expansion misses its own centres (docs/math/vkoga.md); kfb fit
// says so, P-greedy's fit does not need to. The miss is measured here on the saved surrogate.
TEST_F(KfbCli, FitWarnsWhenTheExpansionMissesItsOwnCentres) {
  std::mt19937 generator(0);
  std::uniform_real_distribution<double> uniform(-1, 1);
  Eigen::MatrixXd x(400, 36), y(400, 2);
  for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = uniform(generator);
  y.col(0) = (x.col(0).array() * 2).sin() * x.col(1).array().cos();
  y.col(1) = (x.col(2).array().square() + x.col(0).array()).exp();
  auto samples = kfb::SampleSet::empty(36, 2);
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(20, 0.0, 1.9);
  for (int id = 0; id < 20; ++id)
    samples.appendTrajectory(id, t, x.middleRows(20 * id, 20), y.middleRows(20 * id, 20));
  const fs::path data = dir_ / "rank.kfbd", out = dir_ / "rank.kfbs";
  kfb::saveSampleSet(samples, data.string());
  // The largest ‖s(c) − y‖ over the saved surrogate's centres, each found among the samples.
  const auto missAtCentres = [&] {
    const kfb::MultiStageSurrogate s = kfb::loadSurrogate(out.string());
    const Eigen::MatrixXd& c = s.stages()[0].centers();
    double miss = 0;
    for (Eigen::Index j = 0; j < c.rows(); ++j) {
      Eigen::Index row = 0;
      (x.rowwise() - c.row(j)).rowwise().squaredNorm().minCoeff(&row);
      miss = std::max(miss, (s.evaluateRows(c.row(j)) - y.row(row)).norm());
    }
    return miss;
  };
  const double scale = y.rowwise().norm().maxCoeff();
  for (const std::string rule : {"fp", "p"}) {
    SCOPED_TRACE("rule " + rule);
    const CliResult r = run("fit --data '" + data.string() + "' --kernel linear --rule " + rule +
                            " --max-centers 100 --out '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto j = r.json();
    const double miss = missAtCentres();
    // Both are rounding noise where the sum cancels: equal to its first digits, not bit for bit.
    EXPECT_NEAR(j["center_error"].get<double>(), miss, 1e-9 * scale + 1e-3 * miss);
    if (rule == "fp") {
      EXPECT_GT(miss, 1e-3 * scale);
      ASSERT_TRUE(j.contains("warning")) << j.dump(1);
      EXPECT_NE(r.err.find("kfb: warning: kfb fit: the fitted expansion misses its own centres"),
                std::string::npos)
          << r.err;
    } else {
      EXPECT_LT(miss, 1e-10 * scale);
      EXPECT_FALSE(j.contains("warning")) << j.dump(1);
      EXPECT_EQ(r.err.find("warning"), std::string::npos) << r.err;
    }
  }
}

TEST_F(KfbCli, FitTwoStagesFromCsvWithCrossValidatedGamma) {
  const kfb::SampleSet samples = syntheticSamples();
  const fs::path data = dir_ / "samples.csv", s1 = dir_ / "s1.kfbs", s2 = dir_ / "s2.kfbs",
                 history = dir_ / "history.csv";
  kfb::saveSampleSetCsv(samples, data.string());
  CliResult r = run("fit --data '" + data.string() + "' --kernel linear --max-centers 3 --out '" +
                    s1.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  EXPECT_EQ(j["centers"], 3);
  EXPECT_EQ(j["stages"], 1);
  r = run("fit --data '" + data.string() + "' --kernel lingauss --gamma-cv 0.1,1,10 --folds 3 " +
          "--max-centers 40 --base '" + s1.string() + "' --out '" + s2.string() + "' --history '" +
          history.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  j = r.json();
  EXPECT_EQ(j["stages"], 2);
  EXPECT_EQ(j["centers"], 40);
  EXPECT_GE(j["trajectories"].get<int>(), 2);
  EXPECT_EQ(j["cross_validation"]["gammas"].size(), 3u);
  const auto& rms = j["cross_validation"]["rms_error"];
  const double best = j["gamma"].get<double>();
  const std::vector<double> grid = {0.1, 1, 10};
  for (std::size_t k = 0; k < 3; ++k)  // the chosen γ has the smallest CV error
    EXPECT_LE(rms[std::find(grid.begin(), grid.end(), best) - grid.begin()].get<double>(),
              rms[k].get<double>());
  // The saved surrogate's residual on the data is the reported one.
  const kfb::MultiStageSurrogate loaded = kfb::loadSurrogate(s2.string());
  ASSERT_EQ(loaded.numStages(), 2);
  const double max_residual = loaded.residual(samples.x, samples.y).rowwise().norm().maxCoeff();
  EXPECT_NEAR(j["max_residual"].get<double>(), max_residual, 1e-9 * (1 + max_residual));
  EXPECT_LT(max_residual, j["max_residual_before"].get<double>());
  // One history line per centre, after the header.
  const std::string text = slurp(history);
  EXPECT_EQ(std::count(text.begin(), text.end(), '\n'), 41);
}

TEST_F(KfbCli, FitRejectsBadInput) {
  const fs::path data = dir_ / "samples.kfbd", out = dir_ / "s.kfbs";
  kfb::saveSampleSet(syntheticSamples(), data.string());
  const std::string base = "fit --data '" + data.string() + "' --out '" + out.string() + "' ";
  expectBadInput(base + "--kernel rbf", "rbf");
  expectBadInput(base + "--gamma 0", "gamma = 0 is out of range");
  expectBadInput(base + "--kernel linear --gamma-cv 1,2", "linear kernel has no gamma");
  expectBadInput(base + "--gamma-cv 1,-2", "gamma = -2 is out of range");
  expectBadInput(base + "--folds 20 --gamma-cv 1", "distinct groups");
  // A truncated data file, and a base surrogate of other dimensions.
  const std::string bytes = slurp(data);
  std::ofstream(dir_ / "cut.kfbd", std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  expectBadInput("fit --data '" + (dir_ / "cut.kfbd").string() + "' --out '" + out.string() + "'",
                 "truncated");
  kfb::MultiStageSurrogate other(4, 2);
  kfb::saveSurrogate(other, (dir_ / "other.kfbs").string());
  expectBadInput(base + "--base '" + (dir_ / "other.kfbs").string() + "'", "--base surrogate");
  kfb::saveSampleSet(kfb::SampleSet::empty(3, 2), (dir_ / "empty.kfbd").string());
  expectBadInput("fit --data '" + (dir_ / "empty.kfbd").string() + "' --out '" + out.string() + "'",
                 "empty");
  EXPECT_FALSE(fs::exists(out)) << "a failed fit wrote its output";
}

TEST_F(KfbCli, ClosedLoopWithTheLqrLawOrAnExactSurrogateMatchesTheOpenLoop) {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const fs::path reference = dir_ / "ol.csv", out = dir_ / "cl.csv", s = dir_ / "exact.kfbs";
  ASSERT_EQ(
      run("open-loop --x0 9,0,0,0 --no-obstacle --out '" + reference.string() + "'").exit_code, 0);
  CliResult r = run("closed-loop --law lqr --x0 9,0,0,0 --no-obstacle --reference '" +
                    reference.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  auto j = r.json();
  const double v = lqr.value(model.startState(9, 0, 0, 0));
  EXPECT_NEAR(j["cost"].get<double>(), v, 1e-4 * v);
  EXPECT_LT(j["l2_error"].get<double>(), 1e-4);  // LQR law vs finite-horizon optimum
  EXPECT_GT(j["rhs_evaluations"].get<long>(), 0);
  const std::string csv = slurp(out);
  EXPECT_EQ(std::count(csv.begin(), csv.end(), '\n'), 2202);  // header + 2201 grid points
  // The exact ∇v = 2Px as a one-stage linear-kernel surrogate gives the same loop.
  kfb::MultiStageSurrogate exact(36, 36);
  exact.addStage(
      kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(36, 36), 2 * lqr.p()));
  kfb::saveSurrogate(exact, s.string());
  r = run("closed-loop --surrogate '" + s.string() + "' --x0 9,0,0,0 --no-obstacle --reference '" +
          reference.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NEAR(r.json()["cost"].get<double>(), j["cost"].get<double>(), 1e-6 * v);
  EXPECT_NEAR(r.json()["l2_error"].get<double>(), j["l2_error"].get<double>(), 1e-6);
}

// x0,3 moves fast onto the ball, far from a stage of two centres at rest: --replan hands over
// at a check (every 0.05) to the optimum over the rest of the horizon. The law's loop up to the
// handover is the same, the rest optimal, so the cost is at most the law's own and at least the
// optimum's from the start; without a handover nothing would change.
TEST_F(KfbCli, ClosedLoopReplansWhereTheSurrogatesDataEnd) {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  kfb::MultiStageSurrogate surrogate(36, 36);
  surrogate.addStage(
      kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(36, 36), 2 * lqr.p()));
  Eigen::MatrixXd centres(2, 36);
  centres.row(0) = model.startState(8, 4, 0, 0).transpose();
  centres.row(1) = model.startState(9, 0, 0, 0).transpose();
  surrogate.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.1), centres,
                                          Eigen::MatrixXd::Constant(2, 36, 1e-3)));
  const fs::path s = dir_ / "two-centres.kfbs", reference = dir_ / "x03.csv";
  kfb::saveSurrogate(surrogate, s.string());
  const CliResult optimum = run("open-loop --x0 8,4,0,-10 --out '" + reference.string() + "'");
  ASSERT_EQ(optimum.exit_code, 0) << optimum.err;
  const std::string args = "closed-loop --surrogate '" + s.string() +
                           "' --x0 8,4,0,-10 --reference '" + reference.string() + "'";
  const CliResult alone = run(args), replanned = run(args + " --replan");
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  ASSERT_EQ(replanned.exit_code, 0) << replanned.err;
  const auto j = replanned.json(), plan = j["replanning"];
  EXPECT_FALSE(alone.json().contains("replanning"));
  ASSERT_FALSE(plan["replanned_at"].is_null()) << j;
  const double at = plan["replanned_at"].get<double>();
  EXPECT_NEAR(at / 0.05, std::round(at / 0.05), 1e-9);
  EXPECT_EQ(plan["plan_status"], "converged");
  EXPECT_GE(plan["trigger_power"].get<double>(), 0.3);
  const double cost = j["cost"].get<double>(), best = optimum.json()["cost"].get<double>();
  EXPECT_LE(cost, alone.json()["cost"].get<double>() * (1 + 1e-6));
  EXPECT_GE(cost, best * (1 - 1e-5));
  EXPECT_LT(j["l2_error"].get<double>(), alone.json()["l2_error"].get<double>());
  expectBadInput("closed-loop --law lqr --x0 9,0,0,0 --replan", "--replan");
}

TEST_F(KfbCli, ClosedLoopRejectsBadInput) {
  const fs::path s = dir_ / "small.kfbs";
  kfb::saveSurrogate(kfb::MultiStageSurrogate(4, 4), s.string());
  expectBadInput("closed-loop --x0 9,0,0,0", "exactly one of --surrogate");
  expectBadInput("closed-loop --law pid --x0 9,0,0,0", "--law = \"pid\"");
  expectBadInput("closed-loop --surrogate '" + s.string() + "' --x0 9,0,0,0",
                 "the surrogate maps R^4");
  expectBadInput("closed-loop --law lqr --x0 9,0,0", "x0");
  std::ofstream(dir_ / "short.csv") << "t,x0\n0,1\n";
  expectBadInput(
      "closed-loop --law lqr --x0 9,0,0,0 --reference '" + (dir_ / "short.csv").string() + "'",
      "not on the grid");
}

// With the exact LQR value gradient as the surrogate, the surrogate law is the LQR law: every
// scenario must give the same verdicts and costs for both (two code paths, one law), the open-loop
// optimum bounds the cost of the unperturbed plants from below, and σ = 0 noise changes nothing.
// Costs agree to 1e-4 only: through the ball the penalty e^{βC} (costs up to 1e10) amplifies the
// integrator's 1e-6 differences.
TEST_F(KfbCli, RobustnessStudyIsConsistentForTheExactLqrSurrogate) {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const fs::path s = dir_ / "exact.kfbs", out = dir_ / "robustness";
  kfb::MultiStageSurrogate exact(36, 36);
  exact.addStage(
      kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(36, 36), 2 * lqr.p()));
  kfb::saveSurrogate(exact, s.string());
  const fs::path config = writeConfig(R"({"robustness": {
      "starts": [[4, -2, 0, 0]],
      "grid": {"dx": [10, 10, 1], "dy": [1, 1, 1], "vx": [-2, -2, 1], "vy": [2, 2, 1]},
      "noise": {"sigma": 0, "hold": 0.05}}})");
  const CliResult r = run("robustness --config '" + config.string() + "' --surrogate '" +
                          s.string() + "' --out '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["starts"], 1);
  ASSERT_EQ(j["skipped_inside_obstacle"].size(), 1u);  // [4 −2 0 0] is inside the ball
  ASSERT_EQ(j["summary"].size(), 7u);
  for (const auto& scenario : j["summary"]) {
    EXPECT_EQ(scenario["surrogate"]["runs"], 1);
    EXPECT_EQ(scenario["surrogate"]["successes"], scenario["lqr"]["successes"]) << scenario;
  }
  const auto all = nlohmann::json::parse(slurp(out / "robustness.json"));
  std::map<std::string, nlohmann::json> by_key;
  for (const auto& row : all["runs"]) {
    ASSERT_FALSE(row.contains("message")) << row;
    EXPECT_EQ(row["success"].get<bool>(),
              row["reached"].get<bool>() && row["penetration_ok"].get<bool>());
    EXPECT_EQ(row["reached"].get<bool>(), row["final_state_ratio"].get<double>() <= 1e-2);
    const std::string scenario = row["scenario"];
    if (scenario != "pulses" && scenario != "noise")
      EXPECT_GE(row["cost_ratio"].get<double>(), 1 - 1e-5) << row;  // the optimum is a bound
    by_key[row["start"].dump() + scenario + row["law"].get<std::string>()] = row;
  }
  for (const auto& [key, row] : by_key) {
    if (row["law"] != "surrogate") continue;
    const auto& twin = by_key.at(row["start"].dump() + row["scenario"].get<std::string>() + "lqr");
    EXPECT_NEAR(row["cost"].get<double>(), twin["cost"].get<double>(),
                1e-4 * twin["cost"].get<double>())
        << key;
    EXPECT_NEAR(row["penetration"].get<double>(), twin["penetration"].get<double>(), 1e-5);
    const auto& clean = by_key.at(row["start"].dump() + "nominal" + "surrogate");
    if (row["scenario"] == "noise")
      EXPECT_NEAR(row["cost"].get<double>(), clean["cost"].get<double>(),
                  1e-4 * clean["cost"].get<double>());
  }
  EXPECT_TRUE(fs::exists(out / "robustness.md"));
  EXPECT_TRUE(fs::exists(out / "robustness.gp"));
  expectBadInput("robustness --surrogate '" + s.string() + "' --config '" +
                     writeConfig(R"({"robustness": {"mismatch": 1.5}})").string() + "'",
                 "robustness.mismatch");
  expectBadInput("robustness --surrogate '" + s.string() + "' --config '" +
                     writeConfig(R"({"robustness": {"pulses": [{"start": 1, "duration": 0,
                                   "force": [0, 1]}]}})")
                         .string() +
                     "'",
                 "robustness.pulses[0].duration");
}

// Shards and their merge give the data set of one process, bit for bit (the MPI variant of the
// same is the ctest mpi.distributed-data).
TEST_F(KfbCli, CoverageJudgesEachStartAgainstItsOpenLoopOptimum) {
  // With the exact LQR surrogate both laws are the same law: equal verdicts and costs. The box
  // reaches into the ball, so some draws are skipped.
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const fs::path s = dir_ / "exact.kfbs", out = dir_ / "coverage";
  kfb::MultiStageSurrogate exact(36, 36);
  exact.addStage(
      kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(36, 36), 2 * lqr.p()));
  kfb::saveSurrogate(exact, s.string());
  const fs::path config = writeConfig(R"({"coverage": {"starts": 4, "seed": 3,
      "box": {"dx": [3, 9], "dy": [-3, 1], "vx": [-2, 2], "vy": [-2, 2]}}})");
  const std::string args = "coverage --config '" + config.string() + "' --surrogate '" +
                           s.string() + "' --out '" + out.string() + "'";
  const CliResult r = run(args);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["starts"], 4);
  EXPECT_GT(j["draws"].get<int>(), 4);  // the box reaches into the ball
  EXPECT_EQ(j["surrogate"]["successes"], j["lqr"]["successes"]);
  const auto all = nlohmann::json::parse(slurp(out / "coverage.json"));
  ASSERT_EQ(all["rows"]["surrogate"].size(), 4u);
  for (std::size_t i = 0; i < 4; ++i) {
    const auto& row = all["rows"]["surrogate"][i];
    const auto& twin = all["rows"]["lqr"][i];
    ASSERT_TRUE(row["open_loop_converged"].get<bool>()) << row;
    const auto start = row["start"];
    EXPECT_GE(start[0].get<double>(), 3);
    EXPECT_LE(start[1].get<double>(), 1);
    // Outside the ball with every node: the lower-left corner at least (the ball at (5, −1.5),
    // r = 2).
    EXPECT_GT(std::hypot(start[0].get<double>() - 5, start[1].get<double>() + 1.5), 2);
    const double ratio = row["cost_ratio"].get<double>();
    EXPECT_GE(ratio, 1 - 1e-5) << row;  // the optimum is a lower bound
    EXPECT_EQ(row["cost_ok"].get<bool>(), ratio <= 1.05) << row;
    EXPECT_EQ(row["success"].get<bool>(), row["reached"].get<bool>() &&
                                              row["penetration_ok"].get<bool>() &&
                                              row["cost_ok"].get<bool>());
    EXPECT_NEAR(row["cost"].get<double>(), twin["cost"].get<double>(),
                1e-4 * twin["cost"].get<double>());
    EXPECT_EQ(row["success"], twin["success"]);
    // The replanning law: the surrogate's loop where it did not replan, else a handover at a
    // check time (every 0.05) to a plan that converged.
    const auto& replanned = all["rows"]["replanning"][i];
    EXPECT_EQ(replanned["start"], start);
    if (replanned["replanned_at"].is_null()) {
      EXPECT_FALSE(replanned.contains("plan_status")) << replanned;
      EXPECT_EQ(replanned["cost"], row["cost"]);
    } else {
      const double at = replanned["replanned_at"].get<double>();
      EXPECT_NEAR(at / 0.05, std::round(at / 0.05), 1e-9) << replanned;
      EXPECT_GE(replanned["trigger_power"].get<double>(), 0.3) << replanned;
      EXPECT_EQ(replanned["plan_status"], "converged") << replanned;
      EXPECT_GE(replanned["cost_ratio"].get<double>(), 1 - 1e-5) << replanned;
    }
  }
  long replans = 0;
  for (const auto& row : all["rows"]["replanning"]) replans += row.contains("plan_status");
  EXPECT_EQ(j["replanning"]["replanned_loops"], replans);
  for (const char* file : {"coverage.md", "coverage.csv", "coverage.gp"})
    EXPECT_TRUE(fs::exists(out / file)) << file;
  EXPECT_FALSE(fs::exists(out / "reference-parts"));  // the optima's checkpoint, done with
  // The same seed, the same starts.
  const CliResult again = run(args);
  ASSERT_EQ(again.exit_code, 0) << again.err;
  EXPECT_EQ(nlohmann::json::parse(slurp(out / "coverage.json"))["rows"]["lqr"][3]["start"],
            all["rows"]["lqr"][3]["start"]);
  expectBadInput("coverage --surrogate '" + s.string() + "' --config '" +
                     writeConfig(R"({"coverage": {"starts": 2,
                                   "box": {"dx": [4, 4.5], "dy": [-2, -1.5]}}})")
                         .string() +
                     "'",
                 "coverage.box: only 0 of");
  expectBadInput("coverage --surrogate '" + s.string() + "' --config '" +
                     writeConfig(R"({"coverage": {"cost_factor": 0.9}})").string() + "'",
                 "coverage.cost_factor");
  expectBadInput("coverage --surrogate '" + s.string() + "' --config '" +
                     writeConfig(R"({"coverage": {"replanning": {"threshold": 1.5}}})").string() +
                     "'",
                 "coverage.replanning.threshold");
}

// kfb data stopped by SIGTERM keeps the solves it finished (exit 143, one line saying how many
// and how to resume); --status counts them; the rerun solves only the rest — a truncated part
// is reported and solved again — and writes the data set an uninterrupted run writes, byte for
// byte. The parts the rerun loaded are not rewritten: their records (with their solve times)
// are those of the first run.
TEST_F(KfbCli, InterruptedDataResumesWhereItStopped) {
  const std::string config =
      "--config '" +
      writeConfig(R"({"pipeline": {"grid": {"dx": [2, 12, 2], "dy": [4, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                   "threads": 1}})")
          .string() +
      "' ";
  const fs::path whole = dir_ / "whole", resumed = dir_ / "resumed", parts = resumed / "parts";
  ASSERT_EQ(run("data " + config + "--out '" + whole.string() + "'").exit_code, 0);
  const long starts = nlohmann::json::parse(slurp(whole / "data.json"))["obstacle"]["starts"];
  ASSERT_EQ(starts, 12);
  EXPECT_FALSE(fs::exists(whole / "parts"));  // merged and removed

  auto saved_parts = [&] {
    std::map<std::string, std::string> records;
    if (fs::exists(parts))
      for (const auto& e : fs::directory_iterator(parts))
        if (e.path().extension() == ".json") records[e.path().filename()] = slurp(e.path());
    return records;
  };
  const std::string data = "data " + config + "--out '" + resumed.string() + "'";
  const CliResult stopped = kfb_test::runKfbSignalled(
      KFB_CLI_PATH, data, dir_, [&] { return saved_parts().size() >= 3; }, SIGTERM);
  ASSERT_EQ(stopped.exit_code, 143) << stopped.err;
  EXPECT_TRUE(stopped.out.empty()) << stopped.out;
  EXPECT_NE(stopped.err.find("kfb: interrupted by SIGTERM: "), std::string::npos) << stopped.err;
  EXPECT_NE(stopped.err.find("rerun the same command to resume"), std::string::npos);
  EXPECT_FALSE(fs::exists(resumed / "data.json"));
  EXPECT_FALSE(fs::exists(resumed / "obstacle-samples.kfbd"));
  auto before = saved_parts();
  const long saved = static_cast<long>(before.size());
  ASSERT_GE(saved, 3);
  ASSERT_LT(saved, starts) << "the run finished before the signal took effect";
  EXPECT_NE(stopped.err.find(std::to_string(saved) + " of 12 solves saved in"), std::string::npos)
      << stopped.err;

  CliResult status = run(data + " --status");
  ASSERT_EQ(status.exit_code, 0) << status.err;
  EXPECT_EQ(status.json()["saved"], saved);
  EXPECT_EQ(status.json()["missing"], starts - saved);
  EXPECT_EQ(status.json()["complete"], false);

  // A crash mid-write on a file system without ordered writes: a part cut short.
  const std::string torn = before.begin()->first;
  const fs::path torn_samples = parts / fs::path(torn).replace_extension(".kfbd");
  fs::resize_file(torn_samples, fs::file_size(torn_samples) / 2);
  before.erase(torn);

  const CliResult rerun = run(data + " --keep-parts");
  ASSERT_EQ(rerun.exit_code, 0) << rerun.err;
  EXPECT_NE(rerun.err.find("checksum mismatch"), std::string::npos) << rerun.err;
  EXPECT_NE(rerun.err.find("solving it again"), std::string::npos) << rerun.err;
  EXPECT_EQ(rerun.json()["obstacle"]["resumed"], saved - 1);
  const auto after = saved_parts();
  EXPECT_EQ(static_cast<long>(after.size()), starts);
  for (const auto& [name, record] : before) EXPECT_EQ(after.at(name), record) << name;
  for (const char* f : {"obstacle-samples.kfbd", "lqr-samples.kfbd"})
    EXPECT_TRUE(slurp(whole / f) == slurp(resumed / f)) << f;
  status = run(data + " --status");
  EXPECT_EQ(status.json()["complete"], true);
  EXPECT_EQ(status.json()["missing"], 0);
  EXPECT_TRUE(fs::exists(parts));  // --keep-parts
}

TEST_F(KfbCli, DataShardsMergeIntoTheSingleProcessDataSet) {
  const std::string config =
      "--config '" +
      // Three starts clear of the ball, a loose tolerance: equality does not depend on either,
      // and the test stays quick in the sanitizer build too.
      writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3}})")
          .string() +
      "' ";
  const fs::path one = dir_ / "one", split = dir_ / "split";
  ASSERT_EQ(run("data " + config + "--out '" + one.string() + "'").exit_code, 0);
  const std::string out = "--out '" + split.string() + "' ";
  CliResult r = run("data " + config + out + "--shard 1/2");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["solved"], 1);  // starts 0, 1, 2: shard 1 of 2 holds start 1
  expectBadInput("data merge " + config + out, "2 of 3 parts are missing");
  ASSERT_EQ(run("data " + config + out + "--shard 0/2").exit_code, 0);
  r = run("data " + config + out + "--shard 0/2");  // rerun: nothing left to do
  EXPECT_EQ(r.json()["solved"], 0);
  EXPECT_EQ(r.json()["already_there"], 2);
  ASSERT_EQ(run("data merge " + config + out + "--keep-parts").exit_code, 0);
  for (const char* f : {"obstacle-samples.kfbd", "lqr-samples.kfbd"})
    EXPECT_TRUE(slurp(one / f) == slurp(split / f)) << f;
  expectBadInput("data " + config + out + "--shard 2/2", "--shard = \"2/2\" is invalid");
  expectBadInput("data --out '" + split.string() + "' --shard 0/2", "are of another config");
  ASSERT_EQ(run("data merge " + config + out).exit_code, 0);  // without --keep-parts
  EXPECT_FALSE(fs::exists(split / "parts"));
  EXPECT_TRUE(slurp(one / "obstacle-samples.kfbd") == slurp(split / "obstacle-samples.kfbd"));
}

// Failed training solves are a numerical failure of kfb data (exit 3, the records kept) unless
// --allow-failures; the commands that train refuse such data the same way; a resumed shard run
// solves the failed starts again instead of keeping their parts. The mesh cap of 365 nodes sits
// between what the obstacle-free unit solves need (≤ 345) and what the two starts beside the
// ball need (≥ 384), so two of the four starts fail for a reason the test controls.
TEST_F(KfbCli, FailedTrainingSolvesExitThreeUnlessAllowed) {
  const std::string config =
      "--config '" +
      writeConfig(R"({"pipeline": {"grid": {"dx": [8, 10, 2], "dy": [-1.5, 6, 7.5]},
                                   "lqr": {"trajectories": 5}, "open_loop_max_nodes": 365,
                                   "vkoga": {"gamma_grid": [0.1], "folds": 2}}})")
          .string() +
      "' ";
  const fs::path data = dir_ / "data", surrogate = dir_ / "s.kfbs";
  CliResult r = run("data " + config + "--out '" + data.string() + "'");
  ASSERT_EQ(r.exit_code, 3) << r.err;
  auto j = r.json();
  EXPECT_EQ(j["obstacle"]["failed"], 2);
  EXPECT_NE(j["failure"].get<std::string>().find("2 of 4 training solves failed"),
            std::string::npos)
      << j;
  EXPECT_NE(r.err.find("more than max_nodes = 365"), std::string::npos) << r.err;
  const auto records = nlohmann::json::parse(slurp(data / "data.json"))["obstacle"]["records"];
  ASSERT_EQ(records.size(), 4u);
  for (const auto& record : records)  // the starts beside the ball (dy = −1.5) failed
    EXPECT_EQ(record["converged"].get<bool>(), record["start"][1].get<double>() > 0) << record;

  r = run("data " + config + "--out '" + data.string() + "' --allow-failures");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_FALSE(r.json().contains("failure"));
  const std::string train =
      "train " + config + "--data '" + data.string() + "' --out '" + surrogate.string() + "'";
  r = run(train);
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_NE(r.err.find("--allow-failures"), std::string::npos) << r.err;
  EXPECT_FALSE(fs::exists(surrogate));
  r = run(train + " --allow-failures");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(surrogate));

  const std::string shard = "data " + config + "--out '" + (dir_ / "parts").string() + "' ";
  r = run(shard + "--shard 0/1");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.json()["solved"], 4);
  EXPECT_EQ(r.json()["failed"], 2);
  r = run(shard + "--shard 0/1");  // the rerun keeps the converged parts, retries the others
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.json()["already_there"], 2);
  EXPECT_EQ(r.json()["solved"], 2);
  r = run(shard + "--shard 0/1 --allow-failures");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

// Requests too large for the machine are refused before any work, naming the config key, the
// estimate and the limit (exit 2); a limit hit while refining a mesh is a failed solve (exit 3).
TEST_F(KfbCli, OverLargeRequestsAreRefusedUpFront) {
  const std::string big =
      "--config '" + writeConfig(R"({"mesh": {"nx": 2000, "ny": 2000}})").string() + "' ";
  expectBadInput("lqr " + big + "--x0 8,4,0,0",
                 "config mesh.nx = 2000, mesh.ny = 2000 (N = 16008004): the LQR (dense Riccati "
                 "solve) needs about");
  expectBadInput("open-loop " + big + "--x0 8,4,0,0", "open-loop solves' collocation");
  expectBadInput("model " + big + "--max-memory 8G",
                 "the assembly of the model needs about 20 GB, more than the memory limit set "
                 "(8 GB)");
  expectBadInput("reproduce " + big + "--out '" + (dir_ / "r").string() + "'", "mesh.nx = 2000");
  EXPECT_FALSE(fs::exists(dir_ / "r"));
  const std::string long_horizon =
      "--config '" + writeConfig(R"({"horizon": 1e9})").string() + "' ";
  expectBadInput("open-loop " + long_horizon + "--x0 8,4,0,0",
                 "config horizon = 1000000000: the open-loop results on the output grid");
  expectBadInput("closed-loop --law lqr " + long_horizon + "--x0 8,4,0,0",
                 "the closed-loop simulation needs about");
  expectBadInput("lqr --x0 8,4,0,0 --max-memory 12x", "--max-memory = \"12x\" is invalid");
  expectBadInput("lqr --x0 8,4,0,0 --max-memory 100k", "more than the memory limit set (100 kB)");
  // Room for a coarse mesh only: the solve stops refining at the limit, a numerical failure.
  const CliResult r = run("open-loop --x0 8,4,0,0 --max-memory 10M");
  EXPECT_EQ(r.exit_code, 3) << r.err;
  EXPECT_EQ(r.json()["status"], "max_nodes");
  EXPECT_NE(r.err.find("more than the memory limit set (10 MB)"), std::string::npos) << r.err;
}

// The estimates the refusals rest on, against the peak resident memory of the real runs (above
// the baseline of a kfb process that computes nothing): upper bounds to within 10 %, and not
// more than 1.6 times the measured need. Instrumented builds use far more memory per
// allocation: there the comparison means nothing and is skipped.
TEST_F(KfbCli, MemoryEstimatesMatchTheMeasuredPeaks) {
#if defined(__SANITIZE_ADDRESS__)
  GTEST_SKIP() << "AddressSanitizer's shadow memory inflates the resident set";
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
  GTEST_SKIP() << "AddressSanitizer's shadow memory inflates the resident set";
#endif
#endif
  const double baseline = 1024.0 * run("config").max_rss_kb;
  auto expectNear = [&](const std::string& what, double estimate, const CliResult& r) {
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const double used = 1024.0 * r.max_rss_kb - baseline;
    EXPECT_GE(estimate, 0.9 * used) << what << ": measured " << used;
    EXPECT_LE(estimate, 1.6 * used) << what << ": measured " << used;
  };
  kfb::GstParameters p;
  p.mesh.nx = p.mesh.ny = 150;
  expectNear(
      "assembly", kfb::GstModel::assemblyMemoryEstimate(p),
      run("model --config '" + writeConfig(R"({"mesh": {"nx": 150, "ny": 150}})").string() + "'"));
  expectNear("LQR at N = 420", kfb::Lqr::memoryEstimate(420),
             run("lqr --x0 8,4,0,0 --config '" +
                 writeConfig(R"({"mesh": {"nx": 12, "ny": 8}})").string() + "'"));
  const CliResult ol = run("open-loop --x0 9,0,0,0");
  ASSERT_EQ(ol.exit_code, 0) << ol.err;
  kfb::CollocationOptions collocation;
  expectNear("collocation at x0,2",
             collocation.memoryEstimate(72, ol.json()["mesh_nodes"].get<int>()), ol);
}

// The pipeline's commands on a few starts (three grid starts, five LQR-stage trajectories, a
// loose tolerance): small enough for the sanitizer build, so that kfb data, train and reproduce —
// figures and report included — run instrumented too. Checks that the steps fit together: the
// surrogate kfb train writes is the one reproduce trains on the same data, and every output says
// what it claims.
TEST_F(KfbCli, PipelineOnAFewStarts) {
  const std::string config =
      "--config '" +
      writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                   "vkoga": {"gamma_grid": [0.1], "folds": 3, "centers": 40}},
                      "coverage": {"starts": 2}})")
          .string() +
      "' ";
  const fs::path results = dir_ / "results", data = results / "data";
  CliResult r = run("data " + config + "--out '" + data.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["obstacle"]["starts"], 3);
  EXPECT_EQ(r.json()["lqr"]["trajectories"], 5);
  r = run("train " + config + "--data '" + data.string() + "' --out '" +
          (dir_ / "s.kfbs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto train = r.json();
  EXPECT_EQ(train["stage2"]["centers"], 40);
  const kfb::MultiStageSurrogate trained = kfb::loadSurrogate((dir_ / "s.kfbs").string());
  EXPECT_EQ(trained.numStages(), 2);

  r = run("reproduce " + config + "--out '" + results.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["data"]["cache"], "reused");  // kfb data wrote the same data
  EXPECT_EQ(j["train"]["stage2"]["max_residual"], train["stage2"]["max_residual"]);
  ASSERT_EQ(j["table1"].size(), 6u);
  int failed = 0;
  for (const auto& row : j["table1"]) {
    EXPECT_EQ(row["success"].get<bool>(),
              row["reached"].get<bool>() && row["penetration_ok"].get<bool>())
        << row;
    failed += row["success"].get<bool>() ? 0 : 1;
  }
  EXPECT_EQ(j["table1_failed_rows"], failed);
  const std::string table = slurp(results / "table1.md");
  EXPECT_EQ(std::count(table.begin(), table.end(), '\n'), 8);
  EXPECT_EQ(table.find("**FAILED**") != std::string::npos, failed > 0);
  const std::string report = slurp(results / "report.md");
  EXPECT_NE(report.find("## Table 1"), std::string::npos);
  EXPECT_NE(report.find("![Figure 3](fig3.png)"), std::string::npos);
  for (const char* file : {"fig2.gp", "fig3.gp", "fig3.csv", "summary.json", "surrogate.kfbs"})
    EXPECT_TRUE(fs::exists(results / file)) << file;
  // The same surrogate as kfb train's, bit for bit: the steps are one recipe.
  EXPECT_TRUE(slurp(results / "surrogate.kfbs") == slurp(dir_ / "s.kfbs"));

  // pipeline.vkoga.velocity_scale: stage 2 in z = (q, 0.5·q̇). Its centres are the obstacle
  // samples seen through that map, the linear stage is untouched, and the file says version 3.
  const std::string scaled =
      "--config '" +
      writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                   "vkoga": {"gamma_grid": [0.1], "folds": 3, "centers": 40,
                                             "velocity_scale": 0.5}}})")
          .string() +
      "' ";
  r = run("train " + scaled + "--data '" + data.string() + "' --out '" +
          (dir_ / "scaled.kfbs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(slurp(dir_ / "scaled.kfbs")[8], 3);
  const kfb::MultiStageSurrogate s = kfb::loadSurrogate((dir_ / "scaled.kfbs").string());
  ASSERT_EQ(s.numStages(), 2);
  EXPECT_TRUE(s.stages()[0].centers() == trained.stages()[0].centers());
  const auto& stage2 = s.stages()[1];
  ASSERT_TRUE(stage2.hasInputMap());
  const Eigen::Index n = s.inputDim();
  const auto diagonal = r.json()["stage2"]["input_map"]["diagonal"].get<std::vector<double>>();
  ASSERT_EQ(diagonal.size(), std::size_t(n));
  const kfb::SampleSet samples = kfb::loadSampleSet((data / "obstacle-samples.kfbd").string());
  for (Eigen::Index j = 0; j < stage2.numCenters(); ++j) {
    Eigen::VectorXd x = stage2.centers().row(j).transpose();
    x.tail(n / 2) /= 0.5;
    EXPECT_LT((samples.x.rowwise() - x.transpose()).rowwise().norm().minCoeff(),
              1e-12 * (1 + x.norm()))
        << "centre " << j << " is not an obstacle sample under z = (q, 0.5 q')";
  }
  for (Eigen::Index i = 0; i < n; ++i) {
    EXPECT_EQ(diagonal[std::size_t(i)], i < n / 2 ? 1.0 : 0.5);
    EXPECT_EQ(stage2.inputMap()(i, i), diagonal[std::size_t(i)]);
  }

  // pipeline.vkoga.regularization = λ: stage 2 solves (K + λI)α = Y on its centres, so at each
  // centre c (an obstacle sample) s₂(c) + λα_c equals the sample's residual y − s₁(c) — the
  // definition, checked on the file; the interpolating fit above leaves no such gap. With
  // pipeline.vkoga.noise_reference = y_ref too, a centre whose target is larger than y_ref has
  // the ridge λσ², σ = ‖target‖/y_ref (the selection's norm: the costate's here); y_ref a
  // tenth of the largest target, so that the largest are above it.
  const double lambda = 0.5;
  // What evaluating an expansion at x rounds away, eps·Σ_j |k(x, c_j)|·‖α_j‖: for the linear
  // stage that sum is ~1e8 against outputs ~50 (its centres are nearly dependent), so stage 2's
  // target y − s₁(c) is known only to ~1e-8, whichever summation order made it.
  const auto roundingAt = [](const kfb::KernelExpansion& e, const Eigen::VectorXd& x) {
    const Eigen::RowVectorXd k = e.kernel().matrix(x.transpose(), e.centers()).row(0);
    return std::numeric_limits<double>::epsilon() *
           (k.cwiseAbs() * e.coefficients().rowwise().norm())(0);
  };
  const double largest_target =
      (samples.y - s.stages()[0].evaluateRows(samples.x)).rowwise().norm().maxCoeff();
  for (const double y_ref : {0.0, 0.1 * largest_target}) {
    const std::string y_ref_text =
        nlohmann::json(y_ref).dump();  // all digits: σ uses y_ref exactly
    const fs::path file = dir_ / ("ridge-" + y_ref_text + ".kfbs");
    r = run("train --config '" +
            writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                         "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                         "vkoga": {"gamma_grid": [0.1], "folds": 3, "centers": 40,
                                                   "regularization": 0.5, "noise_reference": )" +
                        y_ref_text + "}}}")
                .string() +
            "' --data '" + data.string() + "' --out '" + file.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const kfb::MultiStageSurrogate ridge = kfb::loadSurrogate(file.string());
    ASSERT_EQ(ridge.numStages(), 2);
    const auto& ridge2 = ridge.stages()[1];
    double largest_gap = 0;
    int scaled = 0;
    for (Eigen::Index j = 0; j < ridge2.numCenters(); ++j) {
      const Eigen::VectorXd c = ridge2.centers().row(j).transpose();
      Eigen::Index i = 0;
      EXPECT_EQ((samples.x.rowwise() - c.transpose()).rowwise().norm().minCoeff(&i), 0.0);
      const Eigen::VectorXd target = samples.y.row(i).transpose() - ridge.stages()[0].evaluate(c);
      const double sigma = y_ref > 0 ? std::max(1.0, target.norm() / y_ref) : 1.0;
      scaled += sigma > 1 ? 1 : 0;
      const Eigen::VectorXd gap = lambda * sigma * sigma * ridge2.coefficients().row(j).transpose();
      const double rounding = roundingAt(ridge.stages()[0], c) + roundingAt(ridge2, c);
      EXPECT_LT((ridge2.evaluate(c) + gap - target).norm(),
                4 * rounding + 1e-12 * (1 + target.norm()))
          << "centre " << j << ", y_ref " << y_ref << ", sigma " << sigma;
      largest_gap = std::max(largest_gap, gap.norm() / (1 + target.norm()));
    }
    EXPECT_GT(largest_gap, 1e-6) << "a ridge of 0.5 that does not smooth";
    // Without a centre above y_ref the check above would not tell λσ² from λ.
    if (y_ref > 0) EXPECT_GT(scaled, 0) << "no centre above the noise reference " << y_ref;
  }
}

// config `reduction`: the offline steps run on the reduced model, every closed loop on the
// full-order plant. With every mode kept (16 for the default mesh) the reduced problem is the
// full one in other coordinates, so the projected LQR law is the full LQR law and the reduced
// open loop has the full-order cost; with 4 modes both stay close. The surrogate file and the
// data know their reduction: mixing them up with another plant is refused.
TEST_F(KfbCli, ReducedPipelineClosesTheLoopOnTheFullOrderPlant) {
  // max_replans caps the perturbed robustness loops' receding replanning (100 solves a loop by
  // default), which dominates this test's time under the sanitizers.
  const std::string pipeline = R"("pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
      "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
      "vkoga": {"gamma_grid": [0.1], "folds": 3, "centers": 40}},
      "coverage": {"starts": 2, "replanning": {"max_replans": 3}},
      "robustness": {"starts": [[10, 4, 0, 0]], "noise": {"sigma": 0, "hold": 0.05},
                     "grid": {"dx": [6, 6, 1], "dy": [3, 3, 1], "vx": [-2, -2, 1], "vy": [1, 1, 1]}})";
  auto configWith = [&](const std::string& name, const std::string& reduction) {
    const fs::path p = dir_ / name;
    std::ofstream(p) << "{" + pipeline + reduction + "}";
    return "--config '" + p.string() + "' ";
  };
  const std::string full = configWith("full.json", "");
  const std::string all =
      configWith("all.json", R"(, "reduction": {"enabled": true, "modes": 16})");
  const std::string few = configWith("few.json", R"(, "reduction": {"enabled": true, "modes": 4})");

  // With `enabled` alone, r is the fewest modes that leave at most reduction.tol (default 0.1) of
  // the effective mass out, as kfb reduce reports it per r.
  const std::string by_tol = configWith("tol.json", R"(, "reduction": {"enabled": true})");
  const CliResult lqr_by_tol = run("lqr " + by_tol + "--x0 8,4,0,0");
  ASSERT_EQ(lqr_by_tol.exit_code, 0) << lqr_by_tol.err;
  const auto picked = lqr_by_tol.json()["reduction"];
  EXPECT_EQ(picked["modes_from"], "reduction.tol");
  const int r_tol = picked["modes"].get<int>();
  ASSERT_GT(r_tol, 0);
  const CliResult reduce = run("reduce " + by_tol + "--modes " + std::to_string(r_tol - 1) + "," +
                               std::to_string(r_tol));
  ASSERT_EQ(reduce.exit_code, 0) << reduce.err;
  const auto rows = reduce.json()["reductions"];
  EXPECT_GT(rows[0]["neglected_effective_mass"].get<double>(), 0.1);
  EXPECT_LE(rows[1]["neglected_effective_mass"].get<double>(), 0.1);
  EXPECT_EQ(picked["neglected_effective_mass"], rows[1]["neglected_effective_mass"]);

  for (const char* flags : {"--x0 9,0,0,0 --no-obstacle", "--x0 8,4,0,-10"}) {
    const CliResult f = run("closed-loop --law lqr " + full + flags);
    const CliResult a = run("closed-loop --law lqr " + all + flags);
    const CliResult r = run("closed-loop --law lqr " + few + flags);
    ASSERT_EQ(f.exit_code, 0) << f.err;
    ASSERT_EQ(a.exit_code, 0) << a.err;
    ASSERT_EQ(r.exit_code, 0) << r.err;
    EXPECT_EQ(a.json()["reduction"]["reduced_N"], 36);
    EXPECT_EQ(r.json()["reduction"]["reduced_N"], 12);
    const double cost = f.json()["cost"].get<double>();
    EXPECT_NEAR(a.json()["cost"].get<double>(), cost, 1e-6 * cost) << flags;
    EXPECT_NEAR(r.json()["cost"].get<double>(), cost, 1e-2 * cost) << flags;
    const CliResult ol_full = run("open-loop " + full + flags);
    const CliResult ol_all = run("open-loop " + all + flags);
    ASSERT_EQ(ol_full.exit_code, 0) << ol_full.err;
    ASSERT_EQ(ol_all.exit_code, 0) << ol_all.err;
    const double ol_cost = ol_full.json()["cost"].get<double>();
    EXPECT_NEAR(ol_all.json()["cost"].get<double>(), ol_cost, 1e-6 * ol_cost) << flags;
  }

  const fs::path results = dir_ / "results", data = results / "data",
                 surrogate = dir_ / "reduced.kfbs";
  CliResult r = run("data " + few + "--out '" + data.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["reduction"]["modes"], 4);
  expectBadInput("train " + full + "--data '" + data.string() + "' --out '" +
                     (dir_ / "mixed.kfbs").string() + "'",
                 "holds samples of the reduction");
  r = run("train " + few + "--data '" + data.string() + "' --out '" + surrogate.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  std::string tag;
  EXPECT_EQ(kfb::loadSurrogate(surrogate.string(), &tag).inputDim(), 12);
  EXPECT_EQ(nlohmann::json::parse(tag)["modes"], 4);
  expectBadInput("closed-loop " + full + "--x0 8,4,0,0 --surrogate '" + surrogate.string() + "'",
                 "was trained on the reduced model");
  expectBadInput("closed-loop " + all + "--x0 8,4,0,0 --surrogate '" + surrogate.string() + "'",
                 "was trained on the reduced model");
  // The coordinates are the same however r was chosen: a tolerance that picks 4 modes takes the
  // surrogate of `modes: 4`.
  const CliResult masses = run("reduce " + few + "--modes 3,4");
  ASSERT_EQ(masses.exit_code, 0) << masses.err;
  const double tol =
      std::sqrt(masses.json()["reductions"][0]["neglected_effective_mass"].get<double>() *
                masses.json()["reductions"][1]["neglected_effective_mass"].get<double>());
  const std::string four_by_tol = configWith(
      "four.json", R"(, "reduction": {"enabled": true, "tol": )" + std::to_string(tol) + "}");
  r = run("closed-loop " + four_by_tol + "--x0 8,4,0,0 --surrogate '" + surrogate.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["reduction"]["modes"], 4);
  EXPECT_EQ(r.json()["reduction"]["modes_from"], "reduction.tol");
  const fs::path loop = dir_ / "loop.csv";
  r = run("closed-loop " + few + "--x0 8,4,0,0 --surrogate '" + surrogate.string() + "' --out '" +
          loop.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string header = slurp(loop).substr(0, slurp(loop).find('\n'));
  EXPECT_NE(header.find(",x35,"), std::string::npos) << "the loop runs on the full state";

  r = run("reproduce " + few + "--out '" + results.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto j = r.json();
  EXPECT_EQ(j["data"]["cache"], "reused");
  EXPECT_EQ(j["reduction"]["modes"], 4);
  EXPECT_EQ(j["coverage"]["reduction"]["modes"], 4);
  EXPECT_TRUE(j["coverage"]["replanning"].contains("online_solves")) << j["coverage"];
  ASSERT_EQ(j["table1"].size(), 6u);
  for (const auto& row : j["table1"]) {
    EXPECT_EQ(row["success"].get<bool>(),
              row["reached"].get<bool>() && row["penetration_ok"].get<bool>())
        << row;
    EXPECT_LT(row["l2_error"].get<double>(), 1.0) << row;
  }
  EXPECT_TRUE(slurp(results / "surrogate.kfbs") == slurp(surrogate));
  EXPECT_NE(slurp(results / "report.md").find("Model order reduction"), std::string::npos);

  // kfb robustness: the mismatched plants' optima on reductions of their own, every loop on the
  // full plant with the nominal projection. With every mode kept, the projected LQR law's rows
  // are the full-order study's.
  auto robustness = [&](const std::string& config, const std::string& name,
                        const std::string& source) {
    const CliResult rob =
        run("robustness " + config + source + " --out '" + (dir_ / name).string() + "'");
    EXPECT_EQ(rob.exit_code, 0) << rob.err;
    return nlohmann::json::parse(slurp(dir_ / name / "robustness.json"));
  };
  const auto rob_full = robustness(full, "rob-full", "--data '" + (dir_ / "d-full").string() + "'");
  const auto rob_all = robustness(all, "rob-all", "--data '" + (dir_ / "d-all").string() + "'");
  const auto rob_few = robustness(few, "rob-few", "--surrogate '" + surrogate.string() + "'");
  EXPECT_EQ(rob_all["reduction"]["modes"], 16);
  EXPECT_EQ(rob_few["reduction"]["modes"], 4);
  // Every study runs the three laws, the replanning one also on the reduced plants: it plans on
  // the reduced model and its loop runs on the full-order plant.
  const auto& full_runs = rob_full["runs"];
  ASSERT_EQ(full_runs.size(), 2u * 7u * 3u);
  ASSERT_EQ(rob_all["runs"].size(), full_runs.size());
  ASSERT_EQ(rob_few["runs"].size(), full_runs.size());
  for (const auto* study : {&rob_all, &rob_few})
    for (const auto& row : (*study)["runs"])
      if (row["law"] == "replanning") EXPECT_TRUE(row.contains("replans")) << row;
  for (std::size_t k = 0; k < full_runs.size(); ++k) {
    const auto &f = full_runs[k], &a = rob_all["runs"][k];
    ASSERT_EQ(a["scenario"], f["scenario"]);
    ASSERT_EQ(a["law"], f["law"]);
    // The optima are solved to pipeline.open_loop_tol = 1e-3 here: their costs agree to ~2e-6.
    const double cost = f["open_loop_cost"].get<double>();
    EXPECT_NEAR(a["open_loop_cost"].get<double>(), cost, 1e-5 * cost) << f["scenario"];
    if (f["law"] != "lqr") continue;
    EXPECT_NEAR(a["cost"].get<double>(), f["cost"].get<double>(), 1e-6 * f["cost"].get<double>())
        << f["scenario"];
    EXPECT_EQ(a["success"], f["success"]) << f["scenario"];
  }
  for (const auto& row : rob_few["runs"]) EXPECT_FALSE(row.contains("message")) << row;
  EXPECT_EQ(rob_few["summary"].size(), 7u);
}

// One aggregation round on a tiny case: the pool's loops run past the ball far from the three
// rest-start trajectories, so states are picked and solved; the counts in the summary agree,
// and a second kfb train reuses the cached round and gives the same surrogate.
TEST_F(KfbCli, AggregationRoundIsRecordedCachedAndReused) {
  // The same config on 0 (all) or 1 threads: neither cache key holds the thread count.
  auto configOnThreads = [&](int threads) {
    return "--config '" +
           writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                   "vkoga": {"gamma_grid": [0.1], "folds": 3, "centers": 40},
                                   "aggregation": {"rounds": 1, "pool": {"starts": 3},
                                                   "max_solves_per_round": 2},
                                   "threads": )" +
                       std::to_string(threads) + "}}")
               .string() +
           "' ";
  };
  const std::string config = configOnThreads(0);
  const fs::path data = dir_ / "data";
  ASSERT_EQ(run("data " + config + "--out '" + data.string() + "'").exit_code, 0);
  CliResult r = run("train " + config + "--data '" + data.string() + "' --out '" +
                    (dir_ / "a.kfbs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto first = r.json()["aggregation"];
  EXPECT_EQ(first["cache"], "computed");
  ASSERT_EQ(first["rounds"].size(), 1u);
  const auto& round = first["rounds"][0];
  EXPECT_EQ(round["loops"], 3);
  EXPECT_GE(round["solves"].get<int>(), 1);
  EXPECT_LE(round["solves"].get<int>(), 2);
  EXPECT_EQ(first["open_loop_solves"], round["solves"]);
  EXPECT_EQ(first["samples_added"], round["samples_added"]);
  EXPECT_EQ(kfb::loadSampleSet((data / "aggregation-samples.kfbd").string()).size(),
            round["samples_added"].get<long>());
  r = run("train " + config + "--data '" + data.string() + "' --out '" +
          (dir_ / "b.kfbs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["aggregation"]["cache"], "reused");
  EXPECT_TRUE(slurp(dir_ / "a.kfbs") == slurp(dir_ / "b.kfbs"));

  // Stopped after the round's first solve (one thread: the second is still running), the
  // aggregation resumes from the round's saved solves and trains the same surrogate.
  fs::remove(data / "aggregation.json");
  fs::remove(data / "aggregation-samples.kfbd");
  const std::string one_thread = configOnThreads(1);
  const std::string train = "train " + one_thread + "--data '" + data.string() + "' --out '" +
                            (dir_ / "c.kfbs").string() + "'";
  const fs::path round_parts = data / "aggregation-parts" / "round-1";
  const CliResult stopped = kfb_test::runKfbSignalled(
      KFB_CLI_PATH, train, dir_, [&] { return fs::exists(round_parts / "start-000000.json"); },
      SIGINT);
  ASSERT_EQ(stopped.exit_code, 130) << stopped.err;
  EXPECT_NE(stopped.err.find("interrupted by SIGINT"), std::string::npos) << stopped.err;
  EXPECT_FALSE(fs::exists(dir_ / "c.kfbs"));
  r = run(train);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_GE(r.json()["aggregation"]["rounds"][0]["resumed_solves"].get<int>(), 1);
  EXPECT_TRUE(slurp(dir_ / "a.kfbs") == slurp(dir_ / "c.kfbs"));
  EXPECT_FALSE(fs::exists(data / "aggregation-parts"));

  // (γ, λ) by the pool's loops: every fit tried both γ with both ridges, kept the pair of fewest
  // failed or missing loops, then least mean log J, and the surrogate's stage 2 has the last
  // fit's; a second run refits that pair from the cache, bit for bit — with the noise reference
  // of the one-entry grid, far below the targets so that it changes every fit.
  const std::string pool_cost =
      "--config '" +
      writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                   "vkoga": {"gamma_grid": [0.03, 0.3], "folds": 3, "centers": 40},
                                   "aggregation": {"rounds": 1, "pool": {"starts": 3},
                                                   "max_solves_per_round": 2,
                                                   "gamma_selection": "pool_cost",
                                                   "regularization_grid": [0, 1],
                                                   "noise_reference_grid": [1e-3]}}})")
          .string() +
      "' ";
  r = run("train " + pool_cost + "--data '" + data.string() + "' --out '" +
          (dir_ / "d.kfbs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto selection = r.json()["aggregation"]["gamma_selection"];
  ASSERT_EQ(selection.size(), 2u) << selection;  // the first fit and the refit
  const auto misses = [](const auto& c) {
    return c["failed_loops"].template get<long>() + c["missed_target"].template get<long>();
  };
  for (const auto& fit : selection) {
    const auto& candidates = fit["candidates"];
    ASSERT_EQ(candidates.size(), 4u);
    std::size_t best = 0;
    for (std::size_t k = 0; k < 4; ++k) {
      EXPECT_EQ(candidates[k]["gamma"], k < 2 ? 0.03 : 0.3);
      EXPECT_EQ(candidates[k]["regularization"], k % 2 == 0 ? 0.0 : 1.0);
      EXPECT_EQ(candidates[k]["noise_reference"], 1e-3);
      const auto& c = candidates[k];
      const auto& b = candidates[best];
      if (misses(c) < misses(b) || (misses(c) == misses(b) && c["mean_log_cost"].get<double>() <
                                                                  b["mean_log_cost"].get<double>()))
        best = k;
    }
    EXPECT_EQ(fit["gamma"], candidates[best]["gamma"]) << fit;
    EXPECT_EQ(fit["regularization"], candidates[best]["regularization"]) << fit;
  }
  EXPECT_EQ(r.json()["aggregation"]["regularization"], selection[1]["regularization"]);
  EXPECT_EQ(r.json()["aggregation"]["noise_reference"], 1e-3);
  EXPECT_FALSE(r.json().contains("cross_validation") && !r.json()["cross_validation"].is_null());
  EXPECT_EQ(kfb::loadSurrogate((dir_ / "d.kfbs").string()).stages()[1].kernel().gamma(),
            selection[1]["gamma"].get<double>());
  r = run("train " + pool_cost + "--data '" + data.string() + "' --out '" +
          (dir_ / "e.kfbs").string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["aggregation"]["cache"], "reused");
  EXPECT_TRUE(slurp(dir_ / "d.kfbs") == slurp(dir_ / "e.kfbs"));

  // Judged on two validation starts, the grid data as the more accurate samples, and the kept
  // fit refitted with the validation optima: their samples are in the fit, and the cache
  // refits the same surrogate bit for bit (with the same levels and the same data: σ⁰ = 0.01
  // makes the grid's samples centres, so that their ridge λσ⁰² matters).
  const std::string refit = "--config '" +
                            writeConfig(R"({"pipeline": {"grid": {"dx": [2, 4, 1], "dy": [5, 5, 1]},
                                   "lqr": {"trajectories": 5}, "open_loop_tol": 1e-3,
                                   "vkoga": {"gamma_grid": [0.03, 0.3], "folds": 3, "centers": 40},
                                   "aggregation": {"rounds": 1, "pool": {"starts": 3},
                                                   "validation": {"starts": 2},
                                                   "max_solves_per_round": 2,
                                                   "gamma_selection": "validation_success",
                                                   "regularization_grid": [1],
                                                   "initial_data_noise": 0.01,
                                                   "refit_with_validation": true}}})")
                                .string() +
                            "' ";
  r = run("train " + refit + "--data '" + data.string() + "' --out '" + (dir_ / "f.kfbs").string() +
          "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto optima = r.json()["aggregation"]["validation_optima"];
  ASSERT_EQ(optima["converged"], 2) << optima;
  EXPECT_GT(optima["samples_in_fit"].get<long>(), 0) << optima;
  r = run("train " + refit + "--data '" + data.string() + "' --out '" + (dir_ / "g.kfbs").string() +
          "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.json()["aggregation"]["cache"], "reused");
  EXPECT_TRUE(slurp(dir_ / "f.kfbs") == slurp(dir_ / "g.kfbs"));
  // A config key's bad value, refused by `train` with its name.
  const auto trainWith = [&](const char* config) {
    return "train --config '" + writeConfig(config).string() + "' --data '" + data.string() +
           "' --out y";
  };
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"gamma_selection": "cv"}}})"),
                 "pipeline.aggregation.gamma_selection");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation":
                                {"gamma_selection": "validation_success"}}})"),
                 "pipeline.aggregation.validation.starts");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"keep_best_fit": true}}})"),
                 "pipeline.aggregation.keep_best_fit");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"regularization_grid": [1]}}})"),
                 "pipeline.aggregation.regularization_grid");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"gamma_selection": "pool_cost",
                                "regularization_grid": [1, -2]}}})"),
                 "pipeline.aggregation.regularization_grid[1]");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"noise_reference_grid": [30]}}})"),
                 "pipeline.aggregation.noise_reference_grid");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"gamma_selection": "pool_cost",
                                "noise_reference_grid": [30, -1]}}})"),
                 "pipeline.aggregation.noise_reference_grid[1]");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"initial_data_noise": 0}}})"),
                 "pipeline.aggregation.initial_data_noise");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"refit_with_validation": true}}})"),
                 "pipeline.aggregation.refit_with_validation");
  expectBadInput(trainWith(R"({"pipeline": {"aggregation": {"relative_power": 1.5}}})"),
                 "pipeline.aggregation.relative_power");
  expectBadInput(trainWith(R"({"pipeline": {"vkoga": {"select_on": "power"}}})"),
                 "pipeline.vkoga.select_on");
  expectBadInput(trainWith(R"({"pipeline": {"vkoga": {"noise_reference": -1}}})"),
                 "pipeline.vkoga.noise_reference");
}
