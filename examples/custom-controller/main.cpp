// SPDX-License-Identifier: BSD-3-Clause
// A custom control loop on top of KernelFeedback: load a saved surrogate of ∇v, build the
// paper's feedback law u = −½ R⁻¹ Dᵀ E⁻ᵀ s(x) from it, and call the law in your own fixed-step
// loop (classical RK4 on ẋ = Ã x + B̃ u, Ã = E⁻¹A, B̃ = E⁻¹D) from x0,1 = [8 4 0 0].
//
//   custom-controller [surrogate.kfbs]
//
// Without an argument it first makes a surrogate to load: VKOGA's fit of ∇v = 2Px (the
// obstacle-free LQR gradient) with the linear kernel, saved to a temporary file. The law is
// evaluated with one workspace, allocation-free, as a real-time loop needs.
//
// Expected: the state decays (the closed loop is Hurwitz), so after t = 10 the norm has shrunk by
// more than 10³; the program exits 1 otherwise.
#include <cstdio>
#include <filesystem>
#include <string>

#include <kfb/feedback/surrogate-feedback-law.hpp>
#include <kfb/fem/gst-model.hpp>
#include <kfb/kernels/surrogate-file.hpp>
#include <kfb/kernels/vkoga.hpp>
#include <kfb/ocp/lqr.hpp>

namespace {

std::string makeSurrogateFile(const kfb::GstModel& model, const kfb::Lqr& lqr) {
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(1000, model.stateDim());
  kfb::VkogaOptions options;
  options.max_centers = 100;
  const auto fit = kfb::Vkoga(options).fit(kfb::Kernel::linear(), x, x * (2 * lqr.p()));
  kfb::MultiStageSurrogate surrogate(model.stateDim(), model.stateDim());
  surrogate.addStage(fit.expansion);
  const auto path = std::filesystem::temp_directory_path() / "kfb-custom-controller.kfbs";
  kfb::saveSurrogate(surrogate, path.string());
  return path.string();
}

}  // namespace

int main(int argc, char** argv) {
  const kfb::GstModel model;
  const kfb::Lqr lqr(model);  // for the plant matrices Ã, B̃ (and the stand-in surrogate)
  const std::string file = argc > 1 ? argv[1] : makeSurrogateFile(model, lqr);
  const kfb::SurrogateFeedbackLaw law(kfb::loadSurrogate(file), model);
  std::printf("surrogate '%s': %ld centres\n", file.c_str(),
              long(law.foldedSurrogate().numCenters()));

  auto workspace = law.makeWorkspace();  // once per control thread
  Eigen::VectorXd u(2);
  const Eigen::MatrixXd& a = lqr.aTilde();
  const Eigen::MatrixXd& b = lqr.bTilde();
  auto rhs = [&](const Eigen::VectorXd& x) -> Eigen::VectorXd {
    law.evaluate(x, u, workspace);
    return a * x + b * u;
  };

  Eigen::VectorXd x = model.startState(8, 4, 0, 0);
  const double x0_norm = x.norm();
  const double dt = 1e-3;
  for (int step = 0; step < 10000; ++step) {
    const Eigen::VectorXd k1 = rhs(x);
    const Eigen::VectorXd k2 = rhs(x + 0.5 * dt * k1);
    const Eigen::VectorXd k3 = rhs(x + 0.5 * dt * k2);
    const Eigen::VectorXd k4 = rhs(x + dt * k3);
    x += dt / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  std::printf("N = %d, |x(10)|/|x(0)| = %.3e\n", model.stateDim(), x.norm() / x0_norm);
  if (argc <= 1) std::filesystem::remove(file);
  return x.norm() < 1e-3 * x0_norm ? 0 : 1;
}
