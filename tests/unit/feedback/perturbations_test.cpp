// SPDX-License-Identifier: BSD-3-Clause
// Force pulses and held measurement noise: their values, and the closed loop under them against
// the closed form of the linear LQR loop (matrix exponentials).
#include <cmath>
#include <memory>

#include <gtest/gtest.h>
#include <unsupported/Eigen/MatrixFunctions>

#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/force-pulses.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/measurement-noise.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb_test/expect-error.hpp"
#include "lqr-loop-fixture.hpp"

namespace {

using kfb::ClosedLoopOptions;
using kfb::ClosedLoopSimulator;
using kfb_test::throwsWith;

class Perturbations : public LqrLoopFixture {
 protected:
  static ClosedLoopOptions tight(double horizon) {
    ClosedLoopOptions o;
    o.horizon = horizon;
    o.with_obstacle = false;
    o.rel_tol = 1e-10;
    o.abs_tol = 1e-12;
    o.max_steps = 1000000;
    return o;
  }
};

TEST_F(Perturbations, PulsesAddDTimesTheForceInsideTheirWindows) {
  const auto d = kfb::forcePulses(
      model_->D(), {{1.0, 0.5, Eigen::Vector2d(2, -1)}, {1.25, 1.0, Eigen::Vector2d(0, 3)}});
  Eigen::VectorXd out(36);
  auto at = [&](double t) {
    out.setZero();
    d(t, out);
    return out;
  };
  const Eigen::VectorXd first = model_->D() * Eigen::Vector2d(2, -1);
  const Eigen::VectorXd second = model_->D() * Eigen::Vector2d(0, 3);
  EXPECT_EQ(at(0.99).norm(), 0.0);
  EXPECT_TRUE(at(1.0).isApprox(first));
  EXPECT_TRUE(at(1.3).isApprox(first + second));  // overlap
  EXPECT_TRUE(at(1.5).isApprox(second));          // the first window is half-open
  EXPECT_EQ(at(2.25).norm(), 0.0);
  EXPECT_TRUE(throwsWith<kfb::InvalidArgument>(
      [&] {
        kfb::forcePulses(model_->D(), {{0, 0.0, Eigen::Vector2d(1, 1)}});
      },
      {"force pulse 0: duration = 0", "> 0"}));
  EXPECT_TRUE(throwsWith<kfb::InvalidArgument>(
      [&] {
        kfb::forcePulses(model_->D(), {{0, 1, Eigen::Vector3d(1, 1, 1)}});
      },
      {"force pulse 0: force has length 3, expected 2"}));
}

TEST_F(Perturbations, NoiseIsHeldDeterministicAndGaussian) {
  const double sigma = 0.3, hold = 0.01;
  const auto noise = kfb::heldGaussianNoise(36, sigma, hold, 22.0, 7);
  const Eigen::VectorXd x = Eigen::VectorXd::LinSpaced(36, -1, 1);
  Eigen::VectorXd a(36), b(36), c(36);
  noise(0.123, x, a);
  noise(0.1255, x, b);  // same interval [0.12, 0.13)
  noise(0.131, x, c);
  EXPECT_TRUE(a == b);
  EXPECT_FALSE(a == c);
  noise(0.123, x, b);
  EXPECT_TRUE(a == b) << "not a function of t";
  // Statistics over all 2201 intervals: mean 0, standard deviation σ, 68.3 % within ±σ.
  double sum = 0, sum_sq = 0, within = 0, count = 0;
  for (int k = 0; k <= 2200; ++k) {
    noise((k + 0.5) * hold, x, a);
    const Eigen::ArrayXd nu = (a - x).array();
    sum += nu.sum();
    sum_sq += nu.square().sum();
    within += (nu.abs() <= sigma).cast<double>().sum();
    count += 36;
  }
  const double mean = sum / count, sd = std::sqrt(sum_sq / count - mean * mean);
  EXPECT_LT(std::abs(mean), 5 * sigma / std::sqrt(count));
  EXPECT_NEAR(sd / sigma, 1.0, 0.02);
  EXPECT_NEAR(within / count, 0.6827, 0.01);
  // Another seed, other noise; σ = 0 measures exactly.
  kfb::heldGaussianNoise(36, sigma, hold, 22.0, 8)(0.123, x, b);
  noise(0.123, x, a);
  EXPECT_FALSE(a == b);
  kfb::heldGaussianNoise(36, 0.0, hold, 22.0, 7)(0.123, x, b);
  EXPECT_TRUE(b == x);
  EXPECT_TRUE(throwsWith<kfb::InvalidArgument>(
      [&] { kfb::heldGaussianNoise(36, -1.0, hold, 22.0, 7); }, {"noise: sigma = -1"}));
  EXPECT_TRUE(throwsWith<kfb::InvalidArgument>(
      [&] { kfb::heldGaussianNoise(36, 1.0, 0.0, 22.0, 7); }, {"noise: hold = 0"}));
}

// From rest, a pulse b = B̃w on [t0, t1) under the LQR law: x(t1) = Acl⁻¹(e^{Acl τ} − I) b, then
// x(t) = e^{Acl (t − t1)} x(t1).
TEST_F(Perturbations, PulseResponseMatchesTheClosedForm) {
  const Eigen::Vector2d w(3, -2);
  const double t0 = 0.5, tau = 0.25, horizon = 2.0;
  const std::vector<kfb::ForcePulse> pulses = {{t0, tau, w}};
  ClosedLoopOptions options = tight(horizon);
  options.breakpoints = kfb::pulseEdges(pulses);
  const ClosedLoopSimulator sim(*model_, options);
  const kfb::LqrFeedbackLaw law(*lqr_);
  const auto r =
      sim.simulate(law, Eigen::VectorXd::Zero(36), kfb::forcePulses(model_->D(), pulses));
  const Eigen::MatrixXd acl = closedLoopMatrix();
  const Eigen::VectorXd b = lqr_->bTilde() * w;
  const Eigen::MatrixXd identity = Eigen::MatrixXd::Identity(36, 36);
  const Eigen::VectorXd at_end =
      acl.partialPivLu().solve((Eigen::MatrixXd(acl * tau).exp() - identity) * b);
  for (double t : {0.4, 0.75, 1.0, 2.0}) {
    const auto k = static_cast<Eigen::Index>(std::llround(t / 0.01));
    const Eigen::VectorXd expected =
        t < t0 ? Eigen::VectorXd::Zero(36)
               : Eigen::VectorXd(Eigen::MatrixXd(acl * (t - t0 - tau)).exp() * at_end);
    EXPECT_LT((r.x.col(k) - expected).norm(), 1e-7 * (1 + at_end.norm())) << "t = " << t;
  }
  // Without the breakpoints the integrator, at rest, steps right over the pulse.
  const auto blind =
      ClosedLoopSimulator(*model_, tight(horizon))
          .simulate(law, Eigen::VectorXd::Zero(36), kfb::forcePulses(model_->D(), pulses));
  EXPECT_GT((blind.x.col(100) - r.x.col(100)).norm(), 0.1 * r.x.col(100).norm());
}

// With held noise ν_k the LQR loop is x' = Acl x − B̃G ν_k on [kh, (k+1)h): exactly the recursion
// x_{k+1} = Φ x_k + Γ ν_k, Φ = e^{Acl h}, Γ = −Acl⁻¹(Φ − I) B̃G.
TEST_F(Perturbations, NoisyLoopMatchesTheSampledDataRecursion) {
  const double hold = 0.01, horizon = 1.0;
  const auto noise = kfb::heldGaussianNoise(36, 0.05, hold, horizon, 3);
  ClosedLoopOptions options = tight(horizon);
  options.breakpoints = kfb::heldNoiseBreakpoints(hold, horizon);
  const ClosedLoopSimulator sim(*model_, options);
  const kfb::LqrFeedbackLaw law(*lqr_);
  const Eigen::VectorXd x0 = model_->startState(2, 1, 0, 0);
  const auto r = sim.simulate(law, x0, {}, noise);
  const Eigen::MatrixXd acl = closedLoopMatrix();
  const Eigen::MatrixXd phi = Eigen::MatrixXd(acl * hold).exp();
  const Eigen::MatrixXd gamma = -acl.partialPivLu().solve(
      (phi - Eigen::MatrixXd::Identity(36, 36)) * lqr_->bTilde() * lqr_->gain());
  Eigen::VectorXd x = x0, nu(36), measured(36);
  double worst = 0;
  for (int k = 0; k < 100; ++k) {
    noise((k + 0.5) * hold, x, measured);
    nu = measured - x;
    x = phi * x + gamma * nu;
    worst = std::max(worst, (r.x.col(k + 1) - x).norm());
  }
  EXPECT_LT(worst, 1e-6 * x0.norm());
  // The noise matters: the noise-free loop ends elsewhere.
  const auto clean = sim.simulate(law, x0);
  EXPECT_GT((clean.x.col(100) - r.x.col(100)).norm(), 100 * worst);
}

}  // namespace
