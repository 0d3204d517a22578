// SPDX-License-Identifier: BSD-3-Clause
// Teaches: bringing your own descriptor system — in code for the library, on disk for kfb.
//
// A chain of four masses joined by springs and dashpots, pushed by a force on the first one,
// with a wall that no mass may pass (x_i ≤ wall):
//     E ẋ = A x + D u,  x = (q₁…q₄, q̇₁…q̇₄),  E = diag(I, M),  A = [[0, I], [−K, −C]],  D = [0; e₁],
// cost ∫ xᵀQx + uᵀRu dt with the wall as BoundConstraints under the exponential penalty.
// The chain starts at rest to the left of the target and must come to x = 0 without touching
// the wall just right of it; its free end swings past the target, so the wall binds.
//
// The program writes the problem as the directory kfb reads (config
// {"model": {"matrix_market": DIR}}; docs/config.md): E.mtx … R.mtx in Matrix Market coordinate
// format and problem.json with the horizon, the bounds and the start shorthand (dx moves every
// mass, vx gives every mass the same speed; the chain has no y). Then it solves, as a check of
// the problem, the LQR law and the penalised open loop from one start with the library, and
// reports how far each goes past the wall. See README.md for the kfb pipeline on DIR.
//   ./kfb-example-custom-model [DIR]     (default DIR: chain-model)
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <kfb/feedback/closed-loop.hpp>
#include <kfb/feedback/lqr-feedback-law.hpp>
#include <kfb/ocp/bound-constraints.hpp>
#include <kfb/ocp/descriptor-ocp.hpp>
#include <kfb/ocp/lqr.hpp>
#include <kfb/ocp/open-loop-solver.hpp>

namespace {

using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;

constexpr int kMasses = 4;
constexpr double kMass = 1, kStiffness = 4, kDashpot = 0.2;  // per mass, spring, dashpot
constexpr double kWall = 0.25, kBeta = 20, kHorizon = 15;

// Entries (row, col, value) of an n × n matrix.
Sparse fromTriplets(int rows, int cols, const std::vector<Eigen::Triplet<double>>& t) {
  Sparse m(rows, cols);
  m.setFromTriplets(t.begin(), t.end());
  return m;
}

kfb::DescriptorOcp chainProblem() {
  const int n = 2 * kMasses;
  std::vector<Eigen::Triplet<double>> e, a, d, q;
  for (int i = 0; i < kMasses; ++i) {
    e.emplace_back(i, i, 1.0);
    e.emplace_back(kMasses + i, kMasses + i, kMass);
    a.emplace_back(i, kMasses + i, 1.0);  // q̇ = v
    q.emplace_back(i, i, 1.0);
    q.emplace_back(kMasses + i, kMasses + i, 0.1);
  }
  // Spring and dashpot between masses i and i + 1: M v̇ = −K q − C v with K, C the chain graph's
  // Laplacian times k and c.
  for (int i = 0; i + 1 < kMasses; ++i)
    for (const auto& [offset, coefficient] :
         {std::pair{0, kStiffness}, std::pair{kMasses, kDashpot}})
      for (const auto& [r, c, s] : {std::tuple{i, i, -1.0}, std::tuple{i + 1, i + 1, -1.0},
                                    std::tuple{i, i + 1, 1.0}, std::tuple{i + 1, i, 1.0}})
        a.emplace_back(kMasses + r, offset + c, s * coefficient);
  d.emplace_back(kMasses, 0, 1.0);  // the force acts on the first mass
  std::vector<kfb::BoundConstraints::Bound> wall;
  for (int i = 0; i < kMasses; ++i) wall.push_back({i, kWall, true});
  return kfb::DescriptorOcp(fromTriplets(n, n, e), fromTriplets(n, n, a), fromTriplets(n, 1, d),
                            fromTriplets(n, n, q), Eigen::MatrixXd::Constant(1, 1, 0.1), kHorizon,
                            kfb::ExponentialPenalty(kfb::BoundConstraints(n, wall), kBeta));
}

// Matrix Market coordinate real general, 1-based.
void writeMatrixMarket(const std::string& path, const Sparse& m) {
  std::ofstream out(path);
  out.precision(17);
  out << "%%MatrixMarket matrix coordinate real general\n"
      << m.rows() << " " << m.cols() << " " << m.nonZeros() << "\n";
  for (int c = 0; c < m.outerSize(); ++c)
    for (Sparse::InnerIterator it(m, c); it; ++it)
      out << it.row() + 1 << " " << it.col() + 1 << " " << it.value() << "\n";
}

void writeProblem(const std::string& dir, const kfb::DescriptorOcp& ocp) {
  writeMatrixMarket(dir + "/E.mtx", ocp.E());
  writeMatrixMarket(dir + "/A.mtx", ocp.A());
  writeMatrixMarket(dir + "/D.mtx", ocp.D());
  writeMatrixMarket(dir + "/Q.mtx", ocp.Q());
  writeMatrixMarket(dir + "/R.mtx", ocp.R().sparseView());
  std::string upper, dx, vx;
  for (int i = 0; i < kMasses; ++i) {
    const std::string sep = i ? ", " : "";
    upper += sep + "[" + std::to_string(i) + ", " + std::to_string(kWall) + "]";
    dx += sep + std::to_string(i);
    vx += sep + std::to_string(kMasses + i);
  }
  std::ofstream(dir + "/problem.json")
      << "{\n  \"N\": " << ocp.stateDim() << ",\n  \"horizon\": " << kHorizon
      << ",\n  \"bounds\": {\"beta\": " << kBeta << ", \"upper\": [" << upper << "]},\n"
      << "  \"start_shorthand\": {\"dx\": [" << dx << "], \"dy\": [], \"vx\": [" << vx
      << "], \"vy\": []}\n}\n";
}

}  // namespace

int main(int argc, char** argv) {
  const std::string dir = argc > 1 ? argv[1] : "chain-model";
  const kfb::DescriptorOcp ocp = chainProblem();
  std::filesystem::create_directories(dir);
  writeProblem(dir, ocp);
  std::printf("wrote %s/{E,A,D,Q,R}.mtx and problem.json (N = %ld)\n", dir.c_str(),
              static_cast<long>(ocp.stateDim()));

  // The start dx = −2 at rest, as the shorthand of problem.json makes it.
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(ocp.stateDim());
  x0.head(kMasses).setConstant(-2.0);
  const kfb::OpenLoopSolver solver(ocp, kfb::OpenLoopOptions());
  const auto optimum = solver.solve(x0);
  // The LQR law knows no wall; the closed loop measures how far it goes past it.
  const auto lqr = kfb::ClosedLoopSimulator(ocp).simulate(kfb::LqrFeedbackLaw(kfb::Lqr(ocp)), x0);
  std::printf(
      "from dx = -2: open loop %s, cost %.6g, past the wall by %.3g; "
      "LQR law cost %.6g, past the wall by %.3g\n",
      optimum.converged() ? "converged" : "FAILED", optimum.cost, optimum.max_penetration, lqr.cost,
      lqr.max_penetration);
  // The wall must bind (the LQR law passes it) and the optimum must respect it far better.
  const bool ok = optimum.converged() && lqr.max_penetration > 0.05 &&
                  optimum.max_penetration < 0.2 * lqr.max_penetration;
  if (!ok) std::fprintf(stderr, "the chain problem is not what this example teaches\n");
  return ok ? 0 : 1;
}
