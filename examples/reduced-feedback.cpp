// SPDX-License-Identifier: BSD-3-Clause
// Teaches: a feedback law learned on a reduced model, closing the loop around the full plant.
//
// Reduces the GST model to 6 fixed-interface modes with the gripper kept (Craig–Bampton), solves
// the open-loop problems with the obstacle on the reduced model from a grid of starts at rest,
// fits the paper's two stages to ∇v in reduced coordinates (exact LQR samples, then the open-loop
// samples), and puts the law on the full-order plant: u = K_r(W x) with W = diag(P, P), simulated
// by CVODE. From x0,1 and x0,2 — x0,2 runs into the ball — the full-order closed loop is compared
// with the full-order optimal open loop: the spec's L2-error and the costs.
//   ./kfb-example-reduced-feedback [nx ny modes]   (default 3 2 6: the default mesh, N = 36)
#include <cstdio>
#include <exception>
#include <stdexcept>
#include <string>
#include <tuple>
#include <vector>

#include <kfb/errors.hpp>
#include <kfb/feedback/closed-loop.hpp>
#include <kfb/feedback/projected-feedback-law.hpp>
#include <kfb/feedback/surrogate-feedback-law.hpp>
#include <kfb/feedback/trajectory-error.hpp>
#include <kfb/fem/gst-model.hpp>
#include <kfb/kernels/multi-stage-trainer.hpp>
#include <kfb/ocp/lqr.hpp>
#include <kfb/ocp/open-loop-solver.hpp>
#include <kfb/ocp/reduced-gst-ocp.hpp>

namespace {

struct Samples {
  Eigen::MatrixXd z, p;  // one sample per row
};

// Stage 2's data: (z, p) every 0.1 along the reduced open loops from a grid of starts at rest.
Samples openLoopSamples(const kfb::GstModel& model,
                        const kfb::CraigBamptonReduction& reduction,
                        const kfb::DescriptorOcp& reduced) {
  const kfb::OpenLoopSolver solver(reduced);
  std::vector<Eigen::MatrixXd> z, p;  // per start, one sample per column
  Eigen::Index count = 0;
  for (double dx : {7.0, 8.0, 9.0, 10.0})
    for (double dy : {0.0, 2.0, 4.0, 6.0}) {
      const auto result = solver.solve(reduction.projectState(model.startState(dx, dy, 0, 0)));
      if (!result.converged())
        throw kfb::NumericalError("the open loop from (" + std::to_string(dx) + ", " +
                                  std::to_string(dy) + ") failed: " + result.message);
      const auto every = Eigen::seq(0, Eigen::last, 10);
      z.push_back(result.x(Eigen::all, every));
      p.push_back(result.p(Eigen::all, every));
      count += z.back().cols();
    }
  Samples out{Eigen::MatrixXd(count, reduced.stateDim()),
              Eigen::MatrixXd(count, reduced.stateDim())};
  for (std::size_t i = 0, row = 0; i < z.size(); row += std::size_t(z[i].cols()), ++i) {
    out.z.middleRows(Eigen::Index(row), z[i].cols()) = z[i].transpose();
    out.p.middleRows(Eigen::Index(row), p[i].cols()) = p[i].transpose();
  }
  return out;
}

int run(const kfb::GstParameters& parameters, int modes) {
  const kfb::GstModel model(parameters);
  const kfb::CraigBamptonReduction reduction = kfb::reduceGstModel(model, modes);
  const kfb::DescriptorOcp reduced = kfb::makeReducedGstOcp(model, reduction);
  const Eigen::Index n = reduced.stateDim();

  // The paper's two stages in reduced coordinates: a linear kernel on the reduced LQR value's
  // gradient 2 P_r z (exact, at random states), then linear×Gaussian on the open-loop samples.
  const kfb::Lqr lqr(reduced);
  const Eigen::MatrixXd z_lqr = Eigen::MatrixXd::Random(400, n);
  const Samples samples = openLoopSamples(model, reduction, reduced);
  kfb::StageSpec linear;
  linear.vkoga.max_centers = 2 * int(n);
  kfb::StageSpec residual;
  residual.kernel = kfb::KernelType::kLinearGaussian;
  residual.gamma = 0.1;
  residual.vkoga.max_centers = 300;
  kfb::MultiStageTrainer trainer(n, n);
  trainer.addStage(linear, z_lqr, z_lqr * (2 * lqr.p()));
  trainer.addStage(residual, samples.z, samples.p);
  const kfb::SurrogateFeedbackLaw reduced_law(trainer.surrogate(), reduced);
  const kfb::ProjectedFeedbackLaw law(reduced_law, reduction.projector(), 2);

  // The full-order plant and its optimal open loops, the reference.
  const kfb::ClosedLoopSimulator plant(model);
  const kfb::OpenLoopSolver full_solver(model);
  bool ok = true;
  for (const auto& [name, dx, dy] : {std::tuple{"x0,1", 8.0, 4.0}, std::tuple{"x0,2", 9.0, 0.0}}) {
    const Eigen::VectorXd x0 = model.startState(dx, dy, 0, 0);
    const auto optimum = full_solver.solve(x0);
    const auto loop = plant.simulate(law, x0);
    const double error = kfb::l2Error(optimum.x, loop.x);
    std::printf("%s: L2-error %.3e, cost %.4f (optimum %.4f), max C_i %.4f (optimum %.4f)\n", name,
                error, loop.cost, optimum.cost, loop.max_penetration, optimum.max_penetration);
    ok = ok && optimum.converged() && error <= 1e-2;
  }
  std::printf("reduced N = %ld (full %d); surrogate %ld centres on %ld open-loop samples\n",
              long(n), model.stateDim(), long(trainer.surrogate().numCenters()),
              long(samples.z.rows()));
  return ok ? 0 : 1;
}

int integer(const std::string& text, const std::string& name) {
  std::size_t end = 0;
  try {
    const int value = std::stoi(text, &end);
    if (end == text.size()) return value;
  } catch (const std::logic_error&) {  // not a number, or out of int's range
  }
  throw std::invalid_argument(name + " = '" + text + "': expected an integer");
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 1 && argc != 4) {
    std::fprintf(stderr, "usage: %s [nx ny modes]\n", argv[0]);
    return 2;
  }
  kfb::GstParameters parameters;
  int modes = 6;
  try {
    if (argc == 4) {
      parameters.mesh.nx = integer(argv[1], "nx");
      parameters.mesh.ny = integer(argv[2], "ny");
      modes = integer(argv[3], "modes");
    }
    return run(parameters, modes);
  } catch (const kfb::NumericalError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  } catch (const std::exception& e) {  // bad arguments name what is wrong
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
}
