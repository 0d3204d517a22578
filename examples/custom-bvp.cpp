// SPDX-License-Identifier: BSD-3-Clause
// Teaches: solving your own two-point BVP with the collocation solver, with the optional split
// Jacobian and both Lobatto IIIA formulas.
//
// The pendulum y'' = −sin y, y(0) = 1, y(2) = 0 as z = [y, y'] with 𝓜 = I. Only ∂(y'')/∂y varies,
// so the problem also offers the split Jacobian (docs/math/bvp-collocation.md §2). Checks that
// both formulas converge, agree, and conserve the energy ½y'² − cos y along the interpolant.
//   ./kfb-example-custom-bvp
#include <cmath>
#include <cstdio>
#include <vector>

#include <kfb/bvp/collocation-solver.hpp>

struct Pendulum {
  using Scalar = double;
  using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
  Sparse mass, g0;  // 𝓜 = I; G₀ = ∂G/∂z without the varying entry (1, 0)
  std::vector<int> rows{1}, cols{0};
  Pendulum() : mass(2, 2), g0(2, 2) {
    mass.setIdentity();
    g0.insert(0, 1) = 1;
    g0.insert(1, 0) = 0;  // present in the pattern, filled by varyingJacobian
  }
  int dim() const { return 2; }
  const Sparse& massMatrix() const { return mass; }
  void rhs(double,
           const Eigen::Ref<const Eigen::VectorXd>& z,
           Eigen::Ref<Eigen::VectorXd> g) const {
    g << z(1), -std::sin(z(0));
  }
  void jacobian(double, const Eigen::Ref<const Eigen::VectorXd>& z, Sparse& j) const {
    j = g0;
    j.coeffRef(1, 0) = -std::cos(z(0));
  }
  // Optional split Jacobian: ∂G/∂z = G₀ + H e_1 e_0ᵀ.
  const Sparse& constantJacobian() const { return g0; }
  const std::vector<int>& varyingJacobianRows() const { return rows; }
  const std::vector<int>& varyingJacobianCols() const { return cols; }
  void varyingJacobian(double,
                       const Eigen::Ref<const Eigen::VectorXd>& z,
                       Eigen::Ref<Eigen::MatrixXd> h) const {
    h(0, 0) = -std::cos(z(0));
  }
};

int main() {
  const Pendulum problem;
  const auto bc = kfb::SeparatedBoundaryConditions::fixComponents(
      2, {0}, Eigen::VectorXd::Constant(1, 1.0), {0}, Eigen::VectorXd::Zero(1));
  const Eigen::VectorXd mesh = kfb::gradedMesh(2.0, 11);
  bool ok = true;
  Eigen::VectorXd at_one[2];
  for (const auto formula : {kfb::CollocationFormula::kOrder4, kfb::CollocationFormula::kOrder6}) {
    kfb::CollocationOptions options;
    options.rel_tol = 1e-8;
    options.formula = formula;
    const kfb::CollocationSolver<Pendulum> solver(problem, bc, options);
    const auto sol = solver.solve(mesh, Eigen::MatrixXd::Zero(2, mesh.size()));
    const int order = formula == kfb::CollocationFormula::kOrder4 ? 4 : 6;
    if (!sol.converged()) {
      std::printf("order %d: %s (%s)\n", order, kfb::toString(sol.status), sol.message.c_str());
      return 1;
    }
    auto energy = [&](double t) {
      const Eigen::VectorXd z = sol.evaluate(t);
      return 0.5 * z(1) * z(1) - std::cos(z(0));
    };
    double drift = 0;
    for (int k = 0; k <= 200; ++k) drift = std::max(drift, std::abs(energy(0.01 * k) - energy(0)));
    at_one[order == 4 ? 0 : 1] = sol.evaluate(1.0);
    std::printf(
        "order %d: %d nodes, %d Newton iterations, y(1) = %.10f, y'(1) = %.10f, "
        "energy drift %.1e\n",
        order, sol.numNodes(), sol.newton_iterations, sol.evaluate(1.0)(0), sol.evaluate(1.0)(1),
        drift);
    ok = ok && drift < 1e-6;
  }
  const double difference = (at_one[0] - at_one[1]).cwiseAbs().maxCoeff();
  std::printf("|z_4(1) − z_6(1)| = %.1e\n", difference);
  return ok && difference < 1e-7 ? 0 : 1;
}
