// SPDX-License-Identifier: BSD-3-Clause
// The memory limit (kfb/memory-limit.hpp): every large allocation of the library is refused
// before it happens when its estimate exceeds the limit, with a MemoryLimitError naming the
// computation, the estimate and the limit; a collocation refinement beyond the limit ends the
// solve like the node cap. The limit is set just below or above each computation's own
// estimate, so the tests check where the refusal comes, not only that it does.
#include <string>

#include <gtest/gtest.h>

#include "kfb/feedback/closed-loop.hpp"
#include "kfb/kfb.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

using kfb::MemoryLimitError;
using kfb_test::throwsWith;

// Sets the limit for one test and restores "the available memory" afterwards.
class MemoryLimit : public ::testing::Test {
 protected:
  void TearDown() override { kfb::setMemoryLimit(0); }
};

TEST_F(MemoryLimit, FormatsBytesInDecimalUnits) {
  EXPECT_EQ(kfb::formatBytes(512), "512 B");
  EXPECT_EQ(kfb::formatBytes(4.1e9), "4.1 GB");
  EXPECT_EQ(kfb::formatBytes(740e6), "740 MB");
  EXPECT_EQ(kfb::formatBytes(1.17e14), "117 TB");
}

TEST_F(MemoryLimit, RequireMemoryRefusesAboveTheLimitOnly) {
  EXPECT_GT(kfb::availableMemoryBytes(), 0.0);  // Linux: /proc/meminfo
  kfb::setMemoryLimit(1e6);
  std::string source;
  EXPECT_EQ(kfb::memoryLimitBytes(&source), 1e6);
  EXPECT_EQ(source, "the memory limit set");
  EXPECT_NO_THROW(kfb::requireMemory("a small step", 1e6));
  try {
    kfb::requireMemory("a big step", 2.5e6);
    ADD_FAILURE() << "did not throw";
  } catch (const MemoryLimitError& e) {
    EXPECT_EQ(std::string(e.what()),
              "a big step needs about 2.5 MB, more than the memory limit set (1 MB)");
    EXPECT_EQ(e.requiredBytes(), 2.5e6);
    EXPECT_EQ(e.limitBytes(), 1e6);
  }
  EXPECT_THROW(kfb::requireMemory("a NaN estimate", std::nan("")), MemoryLimitError);
  EXPECT_TRUE(throwsWith<kfb::InvalidArgument>([] { kfb::setMemoryLimit(-1); },
                                               {"memory limit", "expected a number of bytes"}));
  kfb::setMemoryLimit(0);
  EXPECT_GT(kfb::memoryLimitBytes(&source), 0.0);
  EXPECT_EQ(source, "the available memory");
}

TEST_F(MemoryLimit, ModelAssemblyIsRefusedBeforeAssembling) {
  kfb::GstParameters huge;
  huge.mesh.nx = huge.mesh.ny = 2000;
  EXPECT_EQ(kfb::GstModel::stateDim(huge), 2 * (2 * 2001 * 2000 + 2));
  EXPECT_EQ(kfb::GstModel::stateDim(kfb::GstParameters()), 36);
  kfb::setMemoryLimit(kfb::GstModel::assemblyMemoryEstimate(huge) / 2);
  EXPECT_TRUE(throwsWith<MemoryLimitError>(
      [&] { kfb::GstModel model(huge); },
      {"assembly of the GST model on a 2000 x 2000 mesh", "N = 16008004", "needs about 20 GB"}));
}

TEST_F(MemoryLimit, DenseSolvesAreRefusedAtTheirEstimate) {
  const kfb::GstModel model;
  const double lqr = kfb::Lqr::memoryEstimate(36);
  EXPECT_DOUBLE_EQ(lqr, 38.0 * 8 * 36 * 36);
  kfb::setMemoryLimit(0.99 * lqr);
  EXPECT_TRUE(throwsWith<MemoryLimitError>([&] { kfb::Lqr l(model); },
                                           {"LQR (dense Riccati solve) for N = 36"}));
  kfb::setMemoryLimit(1.01 * lqr);
  EXPECT_NO_THROW(kfb::Lqr l(model));
  const double modal = kfb::ModalSpectrum::memoryEstimate(18);
  kfb::setMemoryLimit(0.99 * modal);
  EXPECT_TRUE(throwsWith<MemoryLimitError>(
      [&] { kfb::ModalSpectrum::compute(model.stiffnessGS(), model.massGS()); },
      {"modal analysis", "size 18"}));
}

TEST_F(MemoryLimit, CollocationRefusesTheInitialMeshAndStopsRefiningAtTheLimit) {
  const kfb::GstModel model;
  kfb::OpenLoopOptions options;
  options.with_obstacle = false;
  kfb::CollocationOptions collocation;
  const double initial = collocation.memoryEstimate(72, options.initial_nodes);
  kfb::setMemoryLimit(0.99 * initial);
  const kfb::OpenLoopSolver solver(model, options);
  const Eigen::VectorXd x0 = model.startState(8, 4, 0, 0);
  EXPECT_TRUE(throwsWith<MemoryLimitError>([&] { solver.solve(x0); },
                                           {"initial mesh of 61 nodes", "ODE dimension 72"}));
  // Room for 120 nodes: the solve (276 nodes at tol 1e-6) stops at the limit, as at max_nodes.
  kfb::setMemoryLimit(collocation.memoryEstimate(72, 120));
  const auto capped = solver.solve(x0);
  EXPECT_EQ(capped.status, kfb::BvpStatus::kMaxNodes);
  EXPECT_NE(capped.message.find("more than the memory limit set"), std::string::npos)
      << capped.message;
  kfb::setMemoryLimit(0);
  EXPECT_TRUE(solver.solve(x0).converged());
}

TEST_F(MemoryLimit, OutputGridsAndTheNewtonBasisAreRefused) {
  kfb::GstParameters long_horizon;
  long_horizon.horizon = 1e9;
  const kfb::GstModel model(long_horizon);
  const kfb::OpenLoopSolver solver(model, kfb::OpenLoopOptions());
  // 1e11 grid points × (4·36 + 2) numbers: beyond any machine, whatever the limit.
  EXPECT_TRUE(throwsWith<MemoryLimitError>(
      [&] { solver.solve(model.startState(8, 4, 0, 0)); },
      {"output grid", "horizon 1000000000", "output_step 0.01", "needs about 117 TB"}));
  EXPECT_TRUE(throwsWith<MemoryLimitError>([&] { kfb::ClosedLoopSimulator simulator(model); },
                                           {"closed-loop simulation", "N = 36"}));

  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(1000, 3), y = Eigen::MatrixXd::Random(1000, 2);
  kfb::VkogaOptions vkoga;
  vkoga.max_centers = 500;
  kfb::setMemoryLimit(0.99 * kfb::Vkoga::memoryEstimate(1000, 500, 2));
  EXPECT_TRUE(
      throwsWith<MemoryLimitError>([&] { kfb::Vkoga(vkoga).fit(kfb::Kernel::gaussian(1.0), x, y); },
                                   {"VKOGA", "1000 points and max_centers = 500"}));
  vkoga.max_centers = 400;  // fits: 400 of the 500 centres' columns
  EXPECT_NO_THROW(kfb::Vkoga(vkoga).fit(kfb::Kernel::gaussian(1.0), x, y));
}

}  // namespace
