// SPDX-License-Identifier: BSD-3-Clause
// Teaches: fitting a surrogate of ∇v with VKOGA, saving and loading it.
//
// For the obstacle-free GST problem ∇v(x) = 2Px is linear, so the linear kernel recovers it from
// samples with at most N = 36 centres (the kernel's rank) — the paper's stage 1. The program
// samples random states, fits, saves the surrogate, loads it back and checks the gradient at
// fresh states against 2Px (relative error ≤ 1e-8).
//   ./kfb-example-fit-lqr-surrogate
#include <cstdio>
#include <filesystem>

#include <kfb/fem/gst-model.hpp>
#include <kfb/kernels/surrogate-file.hpp>
#include <kfb/kernels/vkoga.hpp>
#include <kfb/ocp/lqr.hpp>

int main() {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);
  const Eigen::MatrixXd two_p = 2 * lqr.p();

  // 2000 random states (rows) and their value gradients.
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(2000, model.stateDim());
  const Eigen::MatrixXd grad = x * two_p;  // rows (2Px)ᵀ; P is symmetric

  kfb::VkogaOptions options;
  options.max_centers = 100;  // more than the rank: VKOGA stops by itself
  const kfb::VkogaResult fit = kfb::Vkoga(options).fit(kfb::Kernel::linear(), x, grad);
  std::printf("linear stage: %ld centres, stop: %s (%s)\n", long(fit.expansion.numCenters()),
              kfb::toString(fit.stop).c_str(), fit.message.c_str());

  kfb::MultiStageSurrogate surrogate(model.stateDim(), model.stateDim());
  surrogate.addStage(fit.expansion);
  const auto path = std::filesystem::temp_directory_path() / "kfb-example-lqr-surrogate.kfbs";
  kfb::saveSurrogate(surrogate, path.string());
  const kfb::MultiStageSurrogate loaded = kfb::loadSurrogate(path.string());
  std::filesystem::remove(path);

  const Eigen::MatrixXd fresh = Eigen::MatrixXd::Random(200, model.stateDim());
  const double error = (loaded.evaluateRows(fresh) - fresh * two_p).norm() / (fresh * two_p).norm();
  std::printf("relative error of s(x) against 2Px at 200 fresh states: %.2e\n", error);
  return error <= 1e-8 && fit.expansion.numCenters() <= model.stateDim() ? 0 : 1;
}
