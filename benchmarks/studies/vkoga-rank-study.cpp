// SPDX-License-Identifier: BSD-3-Clause
// The pivot guard's study (docs/math/vkoga.md, "Stopping and guards"): the linear kernel on
// full-rank random data, asked for more centres than its rank d, for d = 3, 6, 12, 36 and the
// three selection rules. Past the rank every P² is zero, so a fit with more than d centres has a
// singular interpolation matrix. Prints, per case, how many of the draws selected more than d
// centres or fewer, and the largest coefficient and interpolation error at the centres met.
// Not a test: a measurement program (the unit test Vkoga.LinearKernelNeverSelectsPastItsRank
// checks a subset).
//
//   kfb-study-vkoga-rank [draws=500]
#include <cstdio>
#include <cstdlib>
#include <random>
#include <string>

#include "kfb/kernels/kernel.hpp"
#include "kfb/kernels/vkoga.hpp"

namespace {

struct Tally {
  int above_rank = 0, below_rank = 0;
  double max_coefficient = 0, max_error = 0;
};

Tally countDraws(Eigen::Index dim, kfb::SelectionRule rule, int draws) {
  Tally tally;
  for (int draw = 0; draw < draws; ++draw) {
    std::mt19937 generator(static_cast<unsigned>(draw * 7 + dim));
    std::uniform_real_distribution<double> uniform(-1, 1);
    Eigen::MatrixXd x(400, dim);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] = uniform(generator);
    Eigen::MatrixXd y(400, 2);
    y.col(0) = (x.col(0).array() * 2).sin() * x.col(1).array().cos();
    y.col(1) = (x.col(2).array().square() + x.col(0).array()).exp();
    kfb::VkogaOptions options;
    options.max_centers = 3 * dim;
    options.power_tol = 0;
    options.rule = rule;
    const auto fit = kfb::Vkoga(options).fit(kfb::Kernel::linear(), x, y);
    const Eigen::Index n = fit.expansion.numCenters();
    tally.above_rank += n > dim;
    tally.below_rank += n < dim;
    const Eigen::MatrixXd error =
        fit.expansion.evaluateRows(x(fit.centers, Eigen::all)) - y(fit.centers, Eigen::all);
    tally.max_error = std::max(tally.max_error, error.cwiseAbs().maxCoeff());
    tally.max_coefficient =
        std::max(tally.max_coefficient, fit.expansion.coefficients().cwiseAbs().maxCoeff());
  }
  return tally;
}

}  // namespace

int main(int argc, char** argv) {
  int draws = 500;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg.rfind("draws=", 0) != 0 || (draws = std::atoi(arg.c_str() + 6)) < 1) {
      std::fprintf(stderr, "usage: kfb-study-vkoga-rank [draws=N, N >= 1]\n");
      return 2;
    }
  }
  std::printf(
      "| d | rule | draws with more than d centres | fewer | max abs coefficient | "
      "max error at the centres |\n|---|---|---|---|---|---|\n");
  for (const Eigen::Index dim : {3, 6, 12, 36})
    for (const auto rule :
         {kfb::SelectionRule::kF, kfb::SelectionRule::kP, kfb::SelectionRule::kFP}) {
      const Tally t = countDraws(dim, rule, draws);
      std::printf("| %ld | %s | %d/%d | %d | %.2g | %.2g |\n", static_cast<long>(dim),
                  kfb::toString(rule).c_str(), t.above_rank, draws, t.below_rank, t.max_coefficient,
                  t.max_error);
    }
  return 0;
}
