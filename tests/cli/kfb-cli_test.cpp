// SPDX-License-Identifier: BSD-3-Clause
// Runs the real kfb binary and checks what a user sees: exit code, stdout JSON, stderr message.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <unsupported/Eigen/SparseExtra>

#include "kfb/fem/gst-model.hpp"

namespace {

namespace fs = std::filesystem;

struct CliResult {
  int exit_code;
  std::string out, err;
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

std::string slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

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

  CliResult run(const std::string& args) {
    const fs::path out = dir_ / "stdout", err = dir_ / "stderr";
    const std::string cmd = std::string("'") + KFB_CLI_PATH + "' " + args + " >'" + out.string() +
                            "' 2>'" + err.string() + "' </dev/null";
    const int status = std::system(cmd.c_str());
    return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
  }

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
  // shared/spec/reference-values.md
  EXPECT_NEAR(j["omega_min"].get<double>(), 6.089118, 1e-6);
  EXPECT_NEAR(j["omega_max"].get<double>(), 40.587265, 1e-6);
  EXPECT_EQ(j["rigid_modes"], 2);

  const CliResult fine =
      run("model --config '" + writeConfig(R"({"mesh": {"nx": 6, "ny": 4}})").string() + "'");
  ASSERT_EQ(fine.exit_code, 0) << fine.err;
  EXPECT_EQ(fine.json()["N"], 116);
}

TEST_F(KfbCli, ModelExportWritesMatrixMarketFiles) {
  const fs::path out = dir_ / "matrices";
  const CliResult r = run("model --export '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // Each file, read back, is the matrix the library builds for the default configuration.
  const kfb::GstModel model;
  const std::map<std::string, Eigen::SparseMatrix<double>> expected = {
      {"E", model.E()},
      {"A", model.A()},
      {"D", model.D()},
      {"Q", model.Q()},
      {"R", model.R().sparseView()}};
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
  for (const char* key : {"max_penetration", "mesh_nodes", "newton_iterations", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  std::istringstream text(slurp(csv));
  std::string header, line;
  std::getline(text, header);
  EXPECT_EQ(header.rfind("t,x0,x1,", 0), 0u);
  EXPECT_NE(header.find(",p35,u0,u1"), std::string::npos);
  int rows = 0;
  while (std::getline(text, line)) ++rows;
  EXPECT_EQ(rows, 2201);  // 0, 0.01, …, 22
  expectBadInput("open-loop --x0 8,4,0,0 --tol 0", "--tol");
  expectBadInput("open-loop --x0 8,4", "--x0 has 2 entries");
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
  expectBadInput("lqr", "--x0 is required");
  expectBadInput("model --config no-such-file.json", "no-such-file.json");
  expectBadInput("frobnicate", "frobnicate");
}

}  // namespace
