// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/kernels/vkoga.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/SVD>

#include "kfb/config.hpp"
#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"

namespace {

using kfb::Kernel;
using kfb::Vkoga;
using kfb::VkogaOptions;
using kfb::VkogaStop;

// A smooth vector-valued test function R³ → R².
Eigen::MatrixXd smoothValues(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd y(x.rows(), 2);
  y.col(0) = (x.col(0).array() * 2).sin() + x.col(1).array() * x.col(2).array();
  y.col(1) = (-x.rowwise().squaredNorm().array()).exp();
  return y;
}

// Eigen's Random() draws from std::rand. Each test that uses it starts from the state a fresh
// process has (srand(1)), as under ctest, so that its data do not depend on the tests run before
// it when the whole binary runs in one process.
void reseedEigenRandom() { std::srand(1); }

Eigen::MatrixXd rows(const Eigen::MatrixXd& m, const std::vector<Eigen::Index>& index) {
  return m(index, Eigen::all);
}

TEST(Vkoga, InterpolatesAtTheCentresAndMatchesADirectSolve) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(300, 3), y = smoothValues(x);
  VkogaOptions options;
  options.max_centers = 40;
  const Kernel kernel = Kernel::gaussian(1.5);
  const auto fit = Vkoga(options).fit(kernel, x, y);
  ASSERT_EQ(fit.expansion.numCenters(), 40);
  EXPECT_EQ(fit.stop, VkogaStop::kMaxCenters);
  const Eigen::MatrixXd xc = rows(x, fit.centers), yc = rows(y, fit.centers);
  EXPECT_EIGEN_NEAR(fit.expansion.evaluateRows(xc), yc, 1e-9);
  // The same coefficients from K α = Y on the selected centres (Cholesky, a second method).
  const Eigen::MatrixXd k = kernel.matrix(xc, xc);
  const Eigen::MatrixXd alpha = k.llt().solve(yc);
  EXPECT_EIGEN_NEAR(fit.expansion.coefficients(), alpha, 1e-8 * alpha.cwiseAbs().maxCoeff());
  // The reported final residual is the true one.
  const double max_residual = (y - fit.expansion.evaluateRows(x)).rowwise().norm().maxCoeff();
  EXPECT_NEAR(fit.max_residual, max_residual, 1e-10);
}

// Output weights change only what the greedy step maximises: with W = e₁ᵀ the centres are
// those of the scalar fit to the first output alone (the basis and the power function do not
// depend on the values), the fit still interpolates both outputs on them, and max_residual is
// the unweighted one. W = I gives the unweighted fit exactly.
TEST(Vkoga, OutputWeightsSelectByTheWeightedResidual) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(300, 3), y = smoothValues(x);
  const Kernel kernel = Kernel::gaussian(1.5);
  VkogaOptions plain;
  plain.max_centers = 30;
  VkogaOptions first = plain, identity = plain;
  first.output_weights = Eigen::MatrixXd::Identity(1, 2);
  identity.output_weights = Eigen::MatrixXd::Identity(2, 2);
  const auto weighted = Vkoga(first).fit(kernel, x, y);
  const auto scalar = Vkoga(plain).fit(kernel, x, y.col(0));
  const auto both = Vkoga(plain).fit(kernel, x, y);
  EXPECT_EQ(weighted.centers, scalar.centers);
  EXPECT_NE(weighted.centers, both.centers);
  const Eigen::MatrixXd xc = rows(x, weighted.centers), yc = rows(y, weighted.centers);
  EXPECT_EIGEN_NEAR(weighted.expansion.evaluateRows(xc), yc, 1e-9);
  EXPECT_NEAR(weighted.max_residual,
              (y - weighted.expansion.evaluateRows(x)).rowwise().norm().maxCoeff(), 1e-10);
  EXPECT_EQ(Vkoga(identity).fit(kernel, x, y).centers, both.centers);
  VkogaOptions wrong = plain;
  wrong.output_weights = Eigen::MatrixXd::Identity(2, 3);
  EXPECT_THROW(Vkoga(wrong).fit(kernel, x, y), kfb::InvalidArgument);
  wrong.output_weights = Eigen::MatrixXd::Constant(1, 2, std::nan(""));
  EXPECT_THROW(Vkoga{wrong}, kfb::InvalidArgument);
}

TEST(Vkoga, NewtonBasisIsOrthonormalInTheNativeSpace) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(200, 3), y = smoothValues(x);
  VkogaOptions options;
  options.max_centers = 30;
  const Kernel kernel = Kernel::linearGaussian(0.5);
  const auto fit = Vkoga(options).fit(kernel, x, y);
  const Eigen::MatrixXd& l = fit.basis_at_centers;  // V(X_n)
  ASSERT_EQ(l.rows(), 30);
  // vⱼ vanishes at the earlier centres: V(X_n) is lower triangular.
  EXPECT_LT(l.triangularView<Eigen::StrictlyUpper>().toDenseMatrix().cwiseAbs().maxCoeff(), 1e-12);
  // ⟨vᵢ, vⱼ⟩_H = (L⁻¹ K L⁻ᵀ)ᵢⱼ = δᵢⱼ.
  const Eigen::MatrixXd xc = rows(x, fit.centers);
  const Eigen::MatrixXd k = kernel.matrix(xc, xc);
  const Eigen::MatrixXd lower = l.triangularView<Eigen::Lower>();
  const Eigen::MatrixXd gram = lower.triangularView<Eigen::Lower>().solve(
      lower.triangularView<Eigen::Lower>().solve(k).transpose());
  EXPECT_EIGEN_NEAR(gram, Eigen::MatrixXd::Identity(30, 30), 1e-10);
}

TEST(Vkoga, RegularisedFitSolvesTheShiftedSystem) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(150, 2),
                        y = smoothValues(
                            (Eigen::MatrixXd(150, 3) << x, Eigen::VectorXd::Zero(150)).finished());
  VkogaOptions options;
  options.max_centers = 25;
  options.regularization = 1e-2;
  const Kernel kernel = Kernel::gaussian(3.0);
  const auto fit = Vkoga(options).fit(kernel, x, y);
  const Eigen::MatrixXd xc = rows(x, fit.centers), yc = rows(y, fit.centers);
  const Eigen::MatrixXd k = kernel.matrix(xc, xc) + 1e-2 * Eigen::MatrixXd::Identity(25, 25);
  EXPECT_EIGEN_NEAR(fit.expansion.coefficients(), Eigen::MatrixXd(k.llt().solve(yc)), 1e-9);
  // center_error is the residual of that system at the centres, not s(cⱼ) − yⱼ (which is −λαⱼ).
  const Eigen::MatrixXd system_residual = k * fit.expansion.coefficients() - yc;
  EXPECT_NEAR(fit.center_error, system_residual.rowwise().norm().maxCoeff(), 1e-12);
  EXPECT_LT(fit.center_error, 1e-10);
  EXPECT_GT((fit.expansion.evaluateRows(xc) - yc).rowwise().norm().maxCoeff(), 1e-4);
}

// Noisy greedy by brute force for points of noise levels σᵢ (σᵢ² = sigma2(i)): at each step the
// fit on the chosen centres solves (K + λΣ²)α = y directly, and the next centre is the point of
// largest |rᵢ|/σᵢ. Returns the chosen centres and the final α.
struct NoisyGreedy {
  std::vector<Eigen::Index> chosen;
  Eigen::VectorXd alpha;
};
NoisyGreedy noisyGreedyByBruteForce(const Kernel& kernel,
                                    const Eigen::MatrixXd& x,
                                    const Eigen::VectorXd& y,
                                    double lambda,
                                    const Eigen::VectorXd& sigma2,
                                    int steps) {
  NoisyGreedy out;
  auto& chosen = out.chosen;
  auto solveOnChosen = [&] {
    const Eigen::MatrixXd xc = rows(x, chosen);
    Eigen::MatrixXd k = kernel.matrix(xc, xc);
    for (std::size_t j = 0; j < chosen.size(); ++j)
      k(Eigen::Index(j), Eigen::Index(j)) += lambda * sigma2(chosen[j]);
    out.alpha = k.llt().solve(Eigen::VectorXd(rows(y, chosen)));
    return Eigen::VectorXd(y - kernel.matrix(x, xc) * out.alpha);
  };
  for (int step = 0; step < steps; ++step) {
    const Eigen::VectorXd residual = chosen.empty() ? y : solveOnChosen();
    Eigen::VectorXd relative = residual.cwiseAbs().cwiseQuotient(sigma2.cwiseSqrt());
    for (Eigen::Index c : chosen) relative(c) = 0;
    Eigen::Index best;
    relative.maxCoeff(&best);
    chosen.push_back(best);
  }
  solveOnChosen();
  return out;
}

// noise_reference = y_ref against brute force: point i has σᵢ = max(1, |yᵢ|/y_ref). Values
// spanning e^{±4} make many σᵢ > 1, so a uniform ridge or the plain residual would choose
// other centres (checked below).
TEST(Vkoga, NoiseReferenceRidgesAndSelectsEachPointByItsSize) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(120, 2);
  const Eigen::VectorXd y = ((3 * x.col(0).array()).sin() * (4 * x.col(1).array()).exp()).matrix();
  const double lambda = 0.05, y_ref = 0.5;
  VkogaOptions options;
  options.max_centers = 15;
  options.regularization = lambda;
  options.noise_reference = y_ref;
  const Kernel kernel = Kernel::gaussian(2.0);
  const auto fit = Vkoga(options).fit(kernel, x, y);
  const Eigen::VectorXd sigma2 = (y.array().abs() / y_ref).max(1.0).square().matrix();
  ASSERT_GT((sigma2.array() > 1).count(), 30);
  const NoisyGreedy expected = noisyGreedyByBruteForce(kernel, x, y, lambda, sigma2, 15);
  EXPECT_EQ(fit.centers, expected.chosen);
  EXPECT_EIGEN_NEAR(fit.expansion.coefficients(), Eigen::MatrixXd(expected.alpha), 1e-9);
  // max_residual stays the plain |r| (not |r|/σ) over the non-centres; a centre's own misfit is
  // λσ²α there.
  Eigen::VectorXd misfit = (y - fit.expansion.evaluateRows(x)).cwiseAbs();
  for (std::size_t j = 0; j < expected.chosen.size(); ++j)
    EXPECT_NEAR(misfit(expected.chosen[j]),
                lambda * sigma2(expected.chosen[j]) * std::abs(expected.alpha(Eigen::Index(j))),
                1e-9);
  for (Eigen::Index c : expected.chosen) misfit(c) = 0;
  EXPECT_NEAR(fit.max_residual, misfit.maxCoeff(), 1e-9);
  VkogaOptions uniform = options;
  uniform.noise_reference = 0;
  EXPECT_NE(Vkoga(uniform).fit(kernel, x, y).centers, fit.centers);
  // A reference above every |yᵢ| is no noise model at all: the uniform ridge's fit, bit for bit.
  VkogaOptions above = options;
  above.noise_reference = 2 * y.cwiseAbs().maxCoeff();
  const auto same = Vkoga(above).fit(kernel, x, y), plain = Vkoga(uniform).fit(kernel, x, y);
  EXPECT_EQ(same.centers, plain.centers);
  EXPECT_EQ(same.expansion.coefficients(), plain.expansion.coefficients());
}

// noise_levels σ⁰ᵢ multiply the noise model's levels point by point, against brute force with
// σᵢ = σ⁰ᵢ · max(1, |yᵢ|/y_ref); without a reference σᵢ = σ⁰ᵢ; and one level 2 for all is the
// uniform ridge 4λ, bit for bit (the selection is scale-free, and 2² is exact).
TEST(Vkoga, NoiseLevelsScaleEachPointsNoise) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(120, 2);
  const Eigen::VectorXd y = ((3 * x.col(0).array()).sin() * (4 * x.col(1).array()).exp()).matrix();
  const double lambda = 0.05, y_ref = 0.5;
  const Kernel kernel = Kernel::gaussian(2.0);
  Eigen::VectorXd levels(120);
  // Distinct levels in [0.2, 3]: points above y_ref have |yᵢ|/σᵢ = y_ref/σ⁰ᵢ, which must not tie.
  for (Eigen::Index i = 0; i < 120; ++i) levels(i) = 0.2 + 2.8 * double((37 * i) % 120) / 119;
  VkogaOptions options;
  options.max_centers = 15;
  options.regularization = lambda;
  options.noise_levels = levels;
  for (double reference : {y_ref, 0.0}) {
    options.noise_reference = reference;
    const auto fit = Vkoga(options).fit(kernel, x, y);
    Eigen::VectorXd sigma2 = levels.array().square();
    if (reference > 0) sigma2.array() *= (y.array().abs() / reference).max(1.0).square();
    const NoisyGreedy expected = noisyGreedyByBruteForce(kernel, x, y, lambda, sigma2, 15);
    EXPECT_EQ(fit.centers, expected.chosen) << "y_ref " << reference;
    EXPECT_EIGEN_NEAR(fit.expansion.coefficients(), Eigen::MatrixXd(expected.alpha), 1e-9);
    VkogaOptions alike = options;
    alike.noise_levels.resize(0);
    EXPECT_NE(Vkoga(alike).fit(kernel, x, y).centers, fit.centers) << "y_ref " << reference;
  }
  VkogaOptions two = options, ridge = options;
  two.noise_reference = ridge.noise_reference = 0;
  two.noise_levels = Eigen::VectorXd::Constant(120, 2.0);
  ridge.noise_levels.resize(0);
  ridge.regularization = 4 * lambda;
  const auto a = Vkoga(two).fit(kernel, x, y), b = Vkoga(ridge).fit(kernel, x, y);
  EXPECT_EQ(a.centers, b.centers);
  EXPECT_EQ(a.expansion.coefficients(), b.expansion.coefficients());
}

// f-greedy, step by step, against brute force: at each step the interpolant on the chosen
// centres is solved directly and the next centre is the point of largest residual.
TEST(Vkoga, FGreedySequenceMatchesBruteForceInterpolation) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(80, 2);
  const Eigen::MatrixXd y = (3 * x.col(0).array()).sin().matrix();
  VkogaOptions options;
  options.max_centers = 12;
  const Kernel kernel = Kernel::gaussian(2.0);
  const auto fit = Vkoga(options).fit(kernel, x, y);
  std::vector<Eigen::Index> chosen;
  for (int step = 0; step < 12; ++step) {
    Eigen::VectorXd residual = y;
    if (!chosen.empty()) {
      const Eigen::MatrixXd xc = rows(x, chosen);
      const Eigen::VectorXd alpha = kernel.matrix(xc, xc).llt().solve(rows(y, chosen));
      residual -= kernel.matrix(x, xc) * alpha;
    }
    for (Eigen::Index c : chosen) residual(c) = 0;
    Eigen::Index best;
    residual.cwiseAbs().maxCoeff(&best);
    EXPECT_EQ(fit.centers[step], best) << "step " << step;
    EXPECT_NEAR(fit.history[step].max_residual, residual.cwiseAbs().maxCoeff(), 1e-9);
    chosen.push_back(fit.centers[step]);
  }
}

// P-greedy on seven points of a line, against the power function computed directly:
// P²(x) = k(x, x) − k(x, X_n) K⁻¹ k(X_n, x).
TEST(Vkoga, PGreedySequenceMatchesTheDirectPowerFunction) {
  Eigen::MatrixXd x(7, 1);
  x << 0.0, 0.3, 1.1, 1.7, 2.6, 3.0, 4.2;
  const Eigen::MatrixXd y = Eigen::MatrixXd::Ones(7, 1);
  VkogaOptions options;
  options.rule = kfb::SelectionRule::kP;
  options.max_centers = 5;
  const Kernel kernel = Kernel::gaussian(0.5);
  const auto fit = Vkoga(options).fit(kernel, x, y);
  // Step 1: P₀² ≡ 1, a tie, so the first point; step 2: the farthest point 4.2.
  ASSERT_EQ(fit.centers.size(), 5u);
  EXPECT_EQ(fit.centers[0], 0);
  EXPECT_EQ(fit.centers[1], 6);
  std::vector<Eigen::Index> chosen;
  for (int step = 0; step < 5; ++step) {
    Eigen::VectorXd p2 = Eigen::VectorXd::Ones(7);
    if (!chosen.empty()) {
      const Eigen::MatrixXd xc = rows(x, chosen), kxc = kernel.matrix(x, xc);
      const Eigen::MatrixXd sol = kernel.matrix(xc, xc).llt().solve(kxc.transpose());
      p2 -= (kxc.array() * sol.transpose().array()).rowwise().sum().matrix();
    }
    for (Eigen::Index c : chosen) p2(c) = -1;
    Eigen::Index best;
    p2.maxCoeff(&best);
    EXPECT_EQ(fit.centers[step], best) << "step " << step;
    EXPECT_NEAR(fit.history[step].selected_power, std::sqrt(p2(best)), 1e-10);
    chosen.push_back(best);
  }
}

// The analytic 1-D case of KerMor's VKOGA demo, with the values an independent implementation
// (the Python VKOGA package, f-greedy, tol_f = tol_p = 1e-10 on squared maxima) produced.
struct KermorCase {
  double g;
  std::size_t centers;
  VkogaStop stop;
  std::vector<Eigen::Index> first_ten;
  double r5, r10, r20, last;
};

TEST(Vkoga, ReproducesTheReferenceImplementationOnKermorsDemo) {
  Eigen::MatrixXd x(101, 1), y(101, 4);
  for (int i = 0; i < 101; ++i) {
    const double t = i * 0.1 + -5.0;  // numpy.linspace(-5, 5, 101)
    x(i, 0) = t;
    y.row(i) << std::sin(t) + 0.2 * t, std::cos(t) - 0.1 * t, std::exp(-t * t) * std::sin(t),
        std::cos(2 * t) * std::sin(t);
  }
  const std::vector<KermorCase> cases = {{0.5,
                                          50,
                                          VkogaStop::kMaxCenters,
                                          {67, 34, 78, 86, 24, 44, 1, 96, 56, 16},
                                          1.192e0,
                                          7.058e-1,
                                          1.707e-1,
                                          1.431e-4},
                                         {1.25,
                                          32,
                                          VkogaStop::kResidualTol,
                                          {67, 34, 78, 1, 45, 55, 24, 14, 86, 96},
                                          1.281e0,
                                          5.941e-1,
                                          4.025e-3,
                                          1.838e-6},
                                         {2.0,
                                          21,
                                          VkogaStop::kPowerTol,
                                          {67, 35, 78, 23, 0, 14, 45, 55, 89, 100},
                                          1.265e0,
                                          1.632e0,
                                          6.905e-3,
                                          8.476e-3}};
  for (const auto& c : cases) {
    SCOPED_TRACE("G = " + std::to_string(c.g));
    VkogaOptions options;
    options.max_centers = 50;
    options.residual_tol = 1e-5;  // max ‖r‖² ≤ 1e-10
    options.power_tol = 1e-10;    // max P² ≤ 1e-10 (k(x, x) = 1)
    options.pivot_tol = 0;
    const auto fit = Vkoga(options).fit(Kernel::gaussian(1 / (c.g * c.g)), x, y);
    ASSERT_EQ(fit.centers.size(), c.centers);
    EXPECT_EQ(fit.stop, c.stop) << fit.message;
    EXPECT_EQ(std::vector<Eigen::Index>(fit.centers.begin(), fit.centers.begin() + 10),
              c.first_ten);
    // Four printed digits: relative 1e-3.
    EXPECT_NEAR(fit.history[5].max_residual / c.r5, 1, 1e-3);
    EXPECT_NEAR(fit.history[10].max_residual / c.r10, 1, 1e-3);
    EXPECT_NEAR(fit.history[20].max_residual / c.r20, 1, 1e-3);
    const double last =
        c.stop == VkogaStop::kMaxCenters ? fit.history[49].max_residual : fit.max_residual;
    EXPECT_NEAR(last / c.last, 1, 1e-3);
  }
}

// Data on a 3-dimensional subspace of R⁸: the linear kernel's power function vanishes once
// three centres span it, so VKOGA stops there and the linear map is recovered exactly.
TEST(Vkoga, LinearKernelRecoversALinearMapWithRankManyCentresAndStops) {
  reseedEigenRandom();
  const Eigen::MatrixXd basis = Eigen::MatrixXd::Random(8, 3), w = Eigen::MatrixXd::Random(5, 8);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(400, 3) * basis.transpose();
  const Eigen::MatrixXd y = x * w.transpose();
  VkogaOptions options;
  options.max_centers = 20;
  const auto fit = Vkoga(options).fit(Kernel::linear(), x, y);
  EXPECT_LE(fit.expansion.numCenters(), 3);
  EXPECT_TRUE(fit.stop == VkogaStop::kPowerTol || fit.stop == VkogaStop::kResidualTol)
      << fit.message;
  EXPECT_TRUE(fit.expansion.coefficients().allFinite());
  const Eigen::MatrixXd fresh = Eigen::MatrixXd::Random(50, 3) * basis.transpose();
  EXPECT_EIGEN_NEAR(fit.expansion.evaluateRows(fresh), fresh * w.transpose(), 1e-10);
}

// Full-rank data in R⁶ and the linear kernel: at most 6 centres exist; asking for more stops
// at the rank without NaN (the unguarded reference implementation returns NaN here).
TEST(Vkoga, LinearKernelStopsAtTheRankWithoutNaN) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(500, 6);
  const Eigen::MatrixXd y = smoothValues(x.leftCols(3));
  VkogaOptions options;
  options.max_centers = 30;
  options.power_tol = 0;  // only the pivot guard protects the sqrt
  const auto fit = Vkoga(options).fit(Kernel::linear(), x, y);
  EXPECT_EQ(fit.expansion.numCenters(), 6);
  EXPECT_EQ(fit.stop, VkogaStop::kNoCandidates) << fit.message;
  EXPECT_TRUE(fit.expansion.coefficients().allFinite());
  // Six independent centres in R⁶: the interpolant is exact at them, up to the rounding of
  // Σⱼ αⱼ⟨xᵢ, cⱼ⟩. Near the rank the coefficients grow (10⁶ for some draws of the data, whose
  // Gram matrices have condition numbers up to 10⁷), so the bound is relative to Σⱼ |αⱼ⟨xᵢ, cⱼ⟩|.
  const Eigen::MatrixXd xc = rows(x, fit.centers);
  const Eigen::MatrixXd error = fit.expansion.evaluateRows(xc) - rows(y, fit.centers);
  const Eigen::MatrixXd magnitude =
      Kernel::linear().matrix(xc, xc).cwiseAbs() * fit.expansion.coefficients().cwiseAbs();
  const double eps = std::numeric_limits<double>::epsilon();
  for (Eigen::Index i = 0; i < error.rows(); ++i)
    for (Eigen::Index o = 0; o < error.cols(); ++o)
      EXPECT_LE(std::abs(error(i, o)), 1e-12 + 1000 * eps * magnitude(i, o))
          << "centre " << i << " output " << o << ", sum of |terms| " << magnitude(i, o);
}

// Past the rank of the linear kernel every P² is zero, but with nearly dependent centres (the
// f and f/P rules pick such) the computed one can be 10⁻¹⁰ k(x, x) and more, which a relative
// pivot_tol passes: a (d+1)-th centre in R^d made the interpolation matrix singular (coefficients
// of 10¹⁶ and more) in 119 of the 240 f and f/P draws below before the guard knew the rounding
// level (P-greedy never did). The coefficients are checked against a second method, the
// full-pivoting LU of the centres' Gram matrix, to its accuracy eps · cond.
TEST(Vkoga, LinearKernelNeverSelectsPastItsRank) {
  const double eps = std::numeric_limits<double>::epsilon();
  for (const Eigen::Index dim : {6, 36})
    for (const auto rule :
         {kfb::SelectionRule::kF, kfb::SelectionRule::kP, kfb::SelectionRule::kFP})
      for (unsigned seed = 0; seed < 60; ++seed) {
        SCOPED_TRACE("dimension " + std::to_string(dim) + ", rule " + kfb::toString(rule) +
                     ", seed " + std::to_string(seed));
        std::mt19937 generator(seed);
        std::uniform_real_distribution<double> uniform(-1, 1);
        Eigen::MatrixXd x(400, dim);
        for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = uniform(generator);
        const Eigen::MatrixXd y = smoothValues(x.leftCols(3));
        VkogaOptions options;
        options.max_centers = 3 * dim;
        options.power_tol = 0;  // only the pivot guard (or P² ≤ 0 everywhere) stops it
        options.rule = rule;
        const auto fit = Vkoga(options).fit(Kernel::linear(), x, y);
        EXPECT_EQ(fit.expansion.numCenters(), dim) << fit.message;
        if (fit.expansion.numCenters() != dim) continue;
        EXPECT_TRUE(fit.stop == VkogaStop::kNoCandidates || fit.stop == VkogaStop::kPowerTol)
            << fit.message;
        const Eigen::MatrixXd xc = rows(x, fit.centers);
        const Eigen::MatrixXd gram = Kernel::linear().matrix(xc, xc);
        const Eigen::VectorXd sigma = gram.jacobiSvd().singularValues();
        const Eigen::MatrixXd alpha = gram.fullPivLu().solve(rows(y, fit.centers));
        const double condition = sigma(0) / sigma(sigma.size() - 1);
        EXPECT_LE((fit.expansion.coefficients() - alpha).norm(),
                  100 * dim * eps * condition * alpha.norm())
            << "condition " << condition;
        // P-greedy picks well-separated centres: the fit interpolates them to rounding.
        if (rule == kfb::SelectionRule::kP) EXPECT_LT(fit.center_error, 1e-12);
      }
}

TEST(Vkoga, DuplicatePointsWithConflictingValuesNeverBlowUp) {
  reseedEigenRandom();
  Eigen::MatrixXd x = Eigen::MatrixXd::Random(60, 3);
  Eigen::MatrixXd y = smoothValues(x);
  for (double offset : {0.0, 1e-7}) {
    SCOPED_TRACE("offset " + std::to_string(offset));
    Eigen::MatrixXd xd(62, 3), yd(62, 2);
    xd << x, x.row(7).array() + offset, x.row(30);
    yd << y, y.row(7).array() + 0.5, y.row(30).array() - 0.5;
    VkogaOptions options;
    options.max_centers = 62;
    const auto fit = Vkoga(options).fit(Kernel::gaussian(1.0), xd, yd);
    EXPECT_TRUE(fit.expansion.coefficients().allFinite());
    EXPECT_LT(fit.expansion.coefficients().cwiseAbs().maxCoeff(), 1e8);
    const std::set<Eigen::Index> centers(fit.centers.begin(), fit.centers.end());
    EXPECT_FALSE(centers.count(7) && centers.count(60)) << "both copies of point 7 chosen";
    EXPECT_FALSE(centers.count(30) && centers.count(61)) << "both copies of point 30 chosen";
    EXPECT_TRUE(fit.expansion.evaluateRows(xd).allFinite());
  }
}

TEST(Vkoga, ResultIsBitIdenticalForAnyThreadCount) {
  reseedEigenRandom();
#if !KFB_WITH_OPENMP
  GTEST_SKIP() << "libkfb is built without OpenMP (KFB_WITH_OPENMP=OFF): both runs would use one "
                  "thread and the comparison would compare a run with itself";
#endif
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(5000, 4);
  const Eigen::MatrixXd y = smoothValues(x.leftCols(3));
  VkogaOptions one, two;
  one.max_centers = two.max_centers = 60;
  one.threads = 1;
  two.threads = 2;
  const auto a = Vkoga(one).fit(Kernel::linearGaussian(0.5), x, y);
  const auto b = Vkoga(two).fit(Kernel::linearGaussian(0.5), x, y);
  EXPECT_EQ(a.centers, b.centers);
  EXPECT_TRUE(a.expansion.coefficients() == b.expansion.coefficients());
}

TEST(Vkoga, HistoryReportsResidualAndPowerPerStep) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(400, 2),
                        y = smoothValues((Eigen::MatrixXd(400, 3) << x, x.col(0)).finished());
  VkogaOptions options;
  options.max_centers = 30;
  options.rule = kfb::SelectionRule::kFP;
  const auto fit = Vkoga(options).fit(Kernel::gaussian(4.0), x, y);
  ASSERT_EQ(fit.history.size(), 30u);
  EXPECT_DOUBLE_EQ(fit.history[0].max_power, 1.0);  // P₀ ≡ 1 (Gaussian)
  EXPECT_NEAR(fit.history[0].max_residual, y.rowwise().norm().maxCoeff(), 1e-14);
  for (std::size_t k = 1; k < fit.history.size(); ++k)  // the power function only decreases
    EXPECT_LE(fit.history[k].max_power, fit.history[k - 1].max_power + 1e-14);
  EXPECT_GT(fit.memory_bytes, std::size_t(8 * 400 * 30));
}

TEST(Vkoga, BadInputIsRejectedWithTheParameterNamed) {
  reseedEigenRandom();
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(10, 2), y = Eigen::MatrixXd::Random(10, 1);
  auto message = [](auto&& call) {
    try {
      call();
    } catch (const kfb::InvalidArgument& e) {
      return std::string(e.what());
    }
    return std::string("no exception");
  };
  VkogaOptions bad;
  bad.max_centers = 0;
  EXPECT_NE(message([&] { Vkoga{bad}; }).find("max_centers"), std::string::npos);
  bad = VkogaOptions();
  bad.pivot_tol = 1.5;
  EXPECT_NE(message([&] { Vkoga{bad}; }).find("pivot_tol"), std::string::npos);
  bad = VkogaOptions();
  bad.regularization = -1;
  EXPECT_NE(message([&] { Vkoga{bad}; }).find("regularization"), std::string::npos);
  bad = VkogaOptions();
  bad.noise_reference = -1;
  EXPECT_NE(message([&] { Vkoga{bad}; }).find("noise_reference"), std::string::npos);
  bad = VkogaOptions();
  bad.noise_levels = Eigen::VectorXd::Ones(10);
  bad.noise_levels(3) = 0;
  EXPECT_NE(message([&] { Vkoga{bad}; }).find("noise_levels[3]"), std::string::npos);
  bad.noise_levels(3) = 1;
  EXPECT_NE(message([&] {
              Vkoga(bad).fit(Kernel::linear(), x.topRows(9), y.topRows(9));
            }).find("noise_levels has 10 entries, expected one per point (9)"),
            std::string::npos);
  const Vkoga vkoga;
  EXPECT_NE(message([&] { vkoga.fit(Kernel::linear(), x.topRows(0), y.topRows(0)); }).find("empty"),
            std::string::npos);
  EXPECT_NE(message([&] { vkoga.fit(Kernel::linear(), x, y.topRows(9)); }).find("values"),
            std::string::npos);
  Eigen::MatrixXd nan = x;
  nan(3, 1) = std::nan("");
  EXPECT_NE(message([&] { vkoga.fit(Kernel::linear(), nan, y); }).find("NaN"), std::string::npos);
  EXPECT_THROW(kfb::selectionRuleFromString("q"), kfb::InvalidArgument);
}

}  // namespace
