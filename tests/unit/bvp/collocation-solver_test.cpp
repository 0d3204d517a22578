// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/bvp/collocation-solver.hpp"

#include <cmath>
#include <functional>
#include <tuple>
#include <type_traits>
#include <vector>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/expect-error.hpp"
#include "kfb_test/full-jacobian-only.hpp"

namespace {

using Vector = Eigen::VectorXd;
using Matrix = Eigen::MatrixXd;
using Sparse = Eigen::SparseMatrix<double, Eigen::ColMajor, int>;
using Conditions = kfb::SeparatedBoundaryConditions;

// A second-order scalar ODE y'' = a(t, y) as z = [y, y'], with mass matrix 𝓜 (G = 𝓜 f so the
// solution does not depend on 𝓜) and an analytic Jacobian.
struct SecondOrder {
  using Scalar = double;
  std::function<double(double, double)> accel, d_accel;
  Sparse mass = identity();
  static Sparse identity() {
    Sparse m(2, 2);
    m.setIdentity();
    return m;
  }
  int dim() const { return 2; }
  const Sparse& massMatrix() const { return mass; }
  void rhs(double t, const Eigen::Ref<const Vector>& z, Eigen::Ref<Vector> g) const {
    const Eigen::Vector2d f(z(1), accel(t, z(0)));
    g = mass * f;
  }
  void jacobian(double t, const Eigen::Ref<const Vector>& z, Sparse& j) const {
    Eigen::Matrix2d df;
    df << 0, 1, d_accel(t, z(0)), 0;
    // A fixed pattern: every entry structurally present.
    Sparse full(2, 2);
    for (int r = 0; r < 2; ++r)
      for (int c = 0; c < 2; ++c) full.insert(r, c) = (Matrix(mass) * df)(r, c);
    j = full;
  }
};

Conditions dirichlet(double left, double right) {
  return Conditions::fixComponents(2, {0}, Vector::Constant(1, left), {0},
                                   Vector::Constant(1, right));
}

Matrix guessOf(const Vector& mesh, const std::function<double(double)>& y) {
  Matrix g(2, mesh.size());
  for (Eigen::Index i = 0; i < mesh.size(); ++i) g.col(i) << y(mesh(i)), 0;
  return g;
}

// Each test below runs with both formulas: (formula, order at the mesh points).
class CollocationFormula
    : public ::testing::TestWithParam<std::tuple<kfb::CollocationFormula, int>> {
 protected:
  kfb::CollocationOptions options() const {
    kfb::CollocationOptions o;
    o.formula = std::get<0>(GetParam());
    return o;
  }
  int order() const { return std::get<1>(GetParam()); }
};

TEST_P(CollocationFormula, LinearProblemMatchesClosedFormSolution) {
  // y'' = y, y(0) = 0, y(1) = sinh 1: y = sinh t, y' = cosh t.
  SecondOrder p{[](double, double y) { return y; }, [](double, double) { return 1.0; }};
  kfb::CollocationOptions o = options();
  o.rel_tol = 1e-9;
  const kfb::CollocationSolver<SecondOrder> solver(p, dirichlet(0, std::sinh(1.0)), o);
  const Vector mesh = Vector::LinSpaced(5, 0, 1);
  const auto sol = solver.solve(mesh, Matrix::Zero(2, 5));
  ASSERT_TRUE(sol.converged()) << sol.message;
  EXPECT_LE(sol.max_error_estimate, 1e-9);
  for (const double t : {0.0, 0.123, 0.5, 0.77, 1.0}) {
    const Vector z = sol.evaluate(t);
    EXPECT_NEAR(z(0), std::sinh(t), 1e-9);
    EXPECT_NEAR(z(1), std::cosh(t), 1e-9);
    EXPECT_NEAR(sol.evaluateDerivative(t)(0), std::cosh(t), 1e-7);
  }
  // Linear: one factorisation suffices on each mesh.
  EXPECT_EQ(sol.factorizations, sol.mesh_iterations);
}

TEST_P(CollocationFormula, ObservedOrderAtTheMeshPointsAndOfTheInterpolant) {
  // Manufactured nonlinear problem y'' = y³ + q(t) with exact y = sin t + t²/4 on [0, 2]
  // (y'' − y³ is monotone, so the solution is unique). At the mesh points the error is
  // O(h^order); between them the interpolant (cubic / quartic) is O(h^4) / O(h^5).
  auto exact = [](double t) { return std::sin(t) + t * t / 4; };
  auto q = [&](double t) { return -std::sin(t) + 0.5 - std::pow(exact(t), 3); };
  SecondOrder p{[&](double t, double y) { return y * y * y + q(t); },
                [](double, double y) { return 3 * y * y; }};
  kfb::CollocationOptions o = options();
  o.adapt_mesh = false;
  o.rel_tol = 1e-12;
  const kfb::CollocationSolver<SecondOrder> solver(p, dirichlet(exact(0), exact(2)), o);
  std::vector<double> node_errors, between_errors;
  const int first = order() == 4 ? 8 : 4;
  for (const int m : {first, 2 * first, 4 * first, 8 * first}) {
    const Vector mesh = Vector::LinSpaced(m + 1, 0, 2);
    const auto sol = solver.solve(mesh, guessOf(mesh, [](double) { return 0.0; }));
    ASSERT_TRUE(sol.converged()) << sol.message;
    double at_nodes = 0, between = 0;
    for (Eigen::Index i = 0; i <= m; ++i)
      at_nodes = std::max(at_nodes, std::abs(sol.y(0, i) - exact(mesh(i))));
    for (Eigen::Index i = 0; i < m; ++i) {
      const double tau = mesh(i) + 0.3 * (mesh(i + 1) - mesh(i));
      between = std::max(between, std::abs(sol.evaluate(tau)(0) - exact(tau)));
    }
    node_errors.push_back(at_nodes);
    between_errors.push_back(between);
  }
  const int interpolant_order = order() == 4 ? 4 : 5;
  for (std::size_t k = 0; k + 1 < node_errors.size(); ++k) {
    const double observed = std::log2(node_errors[k] / node_errors[k + 1]);
    EXPECT_GT(observed, order() - 0.35) << "h = 2/" << (first << k);
    EXPECT_LT(observed, order() + 0.35) << "h = 2/" << (first << k);
    const double observed_between = std::log2(between_errors[k] / between_errors[k + 1]);
    EXPECT_GT(observed_between, interpolant_order - 0.35) << "h = 2/" << (first << k);
  }
}

INSTANTIATE_TEST_SUITE_P(Lobatto,
                         CollocationFormula,
                         ::testing::Values(std::tuple{kfb::CollocationFormula::kOrder4, 4},
                                           std::tuple{kfb::CollocationFormula::kOrder6, 6}),
                         [](const auto& info) {
                           return std::get<1>(info.param) == 4 ? "ThreeStage" : "FourStage";
                         });

TEST(Collocation, MassMatrixFormGivesTheSameSolution) {
  SecondOrder plain{[](double, double y) { return -4 * y; }, [](double, double) { return -4.0; }};
  SecondOrder massed = plain;
  massed.mass.coeffRef(0, 1) = 0.5;  // 𝓜 = [[1, 0.5], [0, 1]]
  massed.mass.coeffRef(1, 1) = 3.0;
  const Vector mesh = Vector::LinSpaced(11, 0, 1);
  const auto a =
      kfb::CollocationSolver<SecondOrder>(plain, dirichlet(1, 0)).solve(mesh, Matrix::Zero(2, 11));
  const auto b =
      kfb::CollocationSolver<SecondOrder>(massed, dirichlet(1, 0)).solve(mesh, Matrix::Zero(2, 11));
  ASSERT_TRUE(a.converged() && b.converged());
  // y = cos 2t − cot 2 sin 2t
  for (const double t : {0.1, 0.5, 0.9}) {
    EXPECT_NEAR(b.evaluate(t)(0), std::cos(2 * t) - std::sin(2 * t) / std::tan(2.0), 1e-6);
    EXPECT_NEAR(a.evaluate(t)(0), b.evaluate(t)(0), 1e-9);
  }
}

TEST(Collocation, NodeCapIsReportedNotCrashed) {
  // Boundary layer ε y'' = y, ε = 1e-4, at a tolerance the cap cannot meet.
  SecondOrder p{[](double, double y) { return 1e4 * y; }, [](double, double) { return 1e4; }};
  kfb::CollocationOptions o;
  o.rel_tol = 1e-10;
  o.max_nodes = 40;
  const kfb::CollocationSolver<SecondOrder> solver(p, dirichlet(1, 0), o);
  const auto sol = solver.solve(Vector::LinSpaced(11, 0, 1), Matrix::Zero(2, 11));
  EXPECT_EQ(sol.status, kfb::BvpStatus::kMaxNodes);
  EXPECT_NE(sol.message.find("max_nodes = 40"), std::string::npos) << sol.message;
  EXPECT_LE(sol.numNodes(), 40);
}

TEST(Collocation, UnderdeterminedProblemIsSingular) {
  // z' = 0 with y(0) = 0 and y(1) = 0: y' is undetermined, so the Newton matrix is singular.
  struct Zero {
    using Scalar = double;
    Sparse mass = SecondOrder::identity();
    int dim() const { return 2; }
    const Sparse& massMatrix() const { return mass; }
    void rhs(double, const Eigen::Ref<const Vector>&, Eigen::Ref<Vector> g) const { g.setZero(); }
    void jacobian(double, const Eigen::Ref<const Vector>&, Sparse& j) const {
      j.resize(2, 2);
      j.setZero();
    }
  } zero;
  const kfb::CollocationSolver<Zero> solver(zero, dirichlet(0, 0));
  const auto sol = solver.solve(Vector::LinSpaced(5, 0, 1), Matrix::Zero(2, 5));
  EXPECT_EQ(sol.status, kfb::BvpStatus::kSingular) << sol.message;
  EXPECT_NE(sol.message.find("singular"), std::string::npos);
}

TEST(Collocation, BadInputIsRejected) {
  SecondOrder p{[](double, double y) { return y; }, [](double, double) { return 1.0; }};
  const kfb::CollocationSolver<SecondOrder> solver(p, dirichlet(0, 1));
  Vector mesh(3);
  mesh << 0, 0.5, 0.5;
  EXPECT_THROW(solver.solve(mesh, Matrix::Zero(2, 3)), kfb::InvalidArgument);
  EXPECT_THROW(solver.solve(Vector::LinSpaced(3, 0, 1), Matrix::Zero(2, 4)), kfb::InvalidArgument);
  EXPECT_THROW(solver.solve(Vector::LinSpaced(3, 0, 1), Matrix::Constant(2, 3, NAN)),
               kfb::InvalidArgument);
  kfb::CollocationOptions o;
  o.rel_tol = 0;
  EXPECT_THROW(kfb::CollocationSolver<SecondOrder>(p, dirichlet(0, 1), o), kfb::InvalidArgument);
  o = kfb::CollocationOptions();
  o.threads = -1;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::CollocationSolver<SecondOrder>(p, dirichlet(0, 1), o); }, {"threads", ">= 0"}));
  EXPECT_THROW(kfb::CollocationSolver<SecondOrder>(
                   p, Conditions::fixComponents(2, {0, 1}, Vector::Zero(2), {0}, Vector::Zero(1))),
               kfb::InvalidArgument);
}

struct AbdSystem {
  int n, na, m;
  Matrix left, right;
  std::vector<Matrix> s, r;
  Matrix dense() const {
    Matrix d = Matrix::Zero(n * (m + 1), n * (m + 1));
    d.topLeftCorner(na, n) = left;
    for (int i = 0; i < m; ++i) {
      d.block(na + i * n, i * n, n, n) = s[i];
      d.block(na + i * n, (i + 1) * n, n, n) = r[i];
    }
    d.bottomRightCorner(n - na, n) = right;
    return d;
  }
};

// Random blocks; with `permuted` the S_i rows are shuffled and their diagonal made tiny, so that
// elimination without row pivoting would divide by (almost) zero.
AbdSystem randomAbd(int n, int na, int m, bool permuted) {
  AbdSystem a{n, na, m, Matrix::Random(na, n), Matrix::Random(n - na, n), {}, {}};
  for (int i = 0; i < m; ++i) {
    Matrix s = Matrix::Random(n, n) - 2 * Matrix::Identity(n, n);
    if (permuted) {
      Eigen::PermutationMatrix<Eigen::Dynamic> shift(n);
      for (int k = 0; k < n; ++k) shift.indices()(k) = (k + 1) % n;
      s = shift * s;
      s.diagonal() *= 1e-9;
    }
    a.s.push_back(s);
    a.r.push_back(Matrix::Random(n, n) + 2 * Matrix::Identity(n, n));
  }
  return a;
}

class AbdElimination : public ::testing::TestWithParam<kfb::AbdElimination> {};

TEST_P(AbdElimination, MatchesADenseSolve) {
  std::srand(11);
  // n above the LU panel width (16) so that the blocked trailing updates run too; every split of
  // the boundary rows between the two sweeps, including all at one end (the other sweep then
  // carries none), and no or one block row.
  for (const auto& [n, na, m, permuted] :
       {std::tuple{5, 2, 6, false}, std::tuple{5, 2, 6, true}, std::tuple{37, 20, 4, false},
        std::tuple{37, 17, 4, true}, std::tuple{4, 0, 5, false}, std::tuple{4, 4, 5, false},
        std::tuple{4, 1, 6, true}, std::tuple{4, 3, 1, false}, std::tuple{4, 2, 0, false},
        std::tuple{20, 7, 9, false}}) {
    const AbdSystem a = randomAbd(n, na, m, permuted);
    const Matrix dense = a.dense();
    const Vector b = Vector::Random(n * (m + 1));
    kfb::AlmostBlockDiagonalSolverTpl<double> abd(GetParam());
    abd.factorize(a.left, a.s, a.r, a.right);
    Vector x = b;
    abd.solveInPlace(x);
    EXPECT_EIGEN_NEAR(x, Vector(dense.fullPivLu().solve(b)), 1e-9)
        << "n " << n << " na " << na << " m " << m;
    EXPECT_LT((dense * x - b).norm(), 1e-11 * b.norm() * dense.norm()) << "n " << n;
  }
}

TEST_P(AbdElimination, StreamingIsTheBatchFactorisationAndMisuseIsRejected) {
  std::srand(5);
  const AbdSystem a = randomAbd(6, 3, 5, true);
  kfb::AlmostBlockDiagonalSolverTpl<double> batch(GetParam()), streamed(GetParam());
  const Vector b = Vector::Random(6 * 6);
  Vector x = b;
  EXPECT_THROW(streamed.solveInPlace(x), kfb::InvalidArgument);  // nothing factorised yet
  batch.factorize(a.left, a.s, a.r, a.right);
  streamed.begin(a.left, a.right, a.m);
  ASSERT_EQ(streamed.middle(), 3);
  // The two halves interleaved: 0, 4, 1, 3, 2.
  for (int i : {0, 4, 1, 3, 2}) streamed.addBlockRow(i, a.s[i], a.r[i]);
  EXPECT_THROW(streamed.addBlockRow(3, a.s[3], a.r[3]), kfb::InvalidArgument);  // half complete
  streamed.finish();
  Vector y = b;
  batch.solveInPlace(x);
  streamed.solveInPlace(y);
  EXPECT_EQ(x, y);
  streamed.begin(a.left, a.right, a.m);
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { streamed.addBlockRow(3, a.s[3], a.r[3]); }, {"out of order", "expected block row 4"}));
  EXPECT_THROW(streamed.addBlockRow(5, a.s[0], a.r[0]), kfb::InvalidArgument);  // beyond M
  streamed.addBlockRow(0, a.s[0], a.r[0]);
  EXPECT_THROW(streamed.finish(), kfb::InvalidArgument);         // block rows missing
  EXPECT_THROW(streamed.solveInPlace(y), kfb::InvalidArgument);  // incomplete factorisation
  EXPECT_THROW(streamed.addBlockRow(1, Matrix::Zero(5, 6), a.r[1]), kfb::InvalidArgument);
  EXPECT_THROW(streamed.begin(a.left, Matrix::Random(2, 6), a.m), kfb::InvalidArgument);
}

TEST_P(AbdElimination, SingularBlockIsReported) {
  std::srand(3);
  AbdSystem a = randomAbd(6, 3, 5, false);
  a.s[2].setZero();  // y_2 then appears only in the 3 carried rows: rank 3 < 6
  kfb::AlmostBlockDiagonalSolverTpl<double> abd(GetParam());
  EXPECT_TRUE(kfb_test::throwsWith<kfb::NumericalError>(
      [&] { abd.factorize(a.left, a.s, a.r, a.right); }, {"ABD: singular at block 2"}));
}

INSTANTIATE_TEST_SUITE_P(Both,
                         AbdElimination,
                         ::testing::Values(kfb::AbdElimination::kPivotedLu,
                                           kfb::AbdElimination::kHouseholderQr),
                         [](const auto& info) {
                           return info.param == kfb::AbdElimination::kPivotedLu ? "PivotedLu"
                                                                                : "HouseholderQr";
                         });

// z = [y₁, y₂, v₁, v₂] with 𝓜 z' = G(z): two coupled oscillators, the second with a stiffening
// spring sinh(y₂), under a non-diagonal mass matrix. ∂G/∂z is constant but for the entry
// (row 3, column 1) = −c·cosh(y₂): a split Jacobian with one varying row and column.
struct SplitOscillators {
  using Scalar = double;
  static constexpr double c = 4;
  Sparse mass, g0;
  std::vector<int> rows{3}, cols{1};
  SplitOscillators() : mass(4, 4), g0(4, 4) {
    std::vector<Eigen::Triplet<double>> m{{0, 0, 2}, {1, 1, 2}, {0, 1, 0.5}, {1, 0, 0.5},
                                          {2, 2, 1}, {3, 3, 1}, {2, 3, 0.3}, {3, 2, 0.3}};
    mass.setFromTriplets(m.begin(), m.end());
    std::vector<Eigen::Triplet<double>> g{{0, 2, 1},   {1, 3, 1},   {2, 0, -1.5},
                                          {2, 1, 0.5}, {3, 0, 0.5}, {3, 1, 0}};
    g0.setFromTriplets(g.begin(), g.end());
  }
  int dim() const { return 4; }
  const Sparse& massMatrix() const { return mass; }
  void rhs(double, const Eigen::Ref<const Vector>& z, Eigen::Ref<Vector> g) const {
    g = g0 * z;
    g(3) -= c * std::sinh(z(1));
  }
  void jacobian(double t, const Eigen::Ref<const Vector>& z, Sparse& j) const {
    j = g0;
    Matrix h(1, 1);
    varyingJacobian(t, z, h);
    j.coeffRef(3, 1) += h(0, 0);
  }
  const Sparse& constantJacobian() const { return g0; }
  const std::vector<int>& varyingJacobianRows() const { return rows; }
  const std::vector<int>& varyingJacobianCols() const { return cols; }
  void varyingJacobian(double, const Eigen::Ref<const Vector>& z, Eigen::Ref<Matrix> h) const {
    h(0, 0) = -c * std::cosh(z(1));
  }
};

static_assert(kfb::internal::HasSplitJacobian<SplitOscillators>::value);
static_assert(
    !kfb::internal::HasSplitJacobian<kfb_test::FullJacobianOnly<SplitOscillators>>::value);

// The oscillators both ways (split and full Jacobian), their boundary conditions and a zero guess
// on an equidistant mesh over [0, 2].
struct OscillatorsCase {
  SplitOscillators split;
  kfb_test::FullJacobianOnly<SplitOscillators> full{split};
  Conditions bc =
      Conditions::fixComponents(4, {0, 1}, Eigen::Vector2d(1, 1.5), {0, 1}, Eigen::Vector2d(0, 0));
  Vector mesh;
  Matrix guess;
  explicit OscillatorsCase(int nodes)
      : mesh(Vector::LinSpaced(nodes, 0, 2)), guess(Matrix::Zero(4, nodes)) {}
};

TEST_P(CollocationFormula, SplitJacobianPathMatchesTheGenericPath) {
  const OscillatorsCase c(11);
  const auto& [split, full, bc, mesh, guess] = c;
  kfb::CollocationOptions o = options();
  o.rel_tol = 1e-8;
  const auto a = kfb::CollocationSolver<SplitOscillators>(split, bc, o).solve(mesh, guess);
  o.elimination = kfb::AbdElimination::kHouseholderQr;
  const auto b = kfb::CollocationSolver<kfb_test::FullJacobianOnly<SplitOscillators>>(full, bc, o)
                     .solve(mesh, guess);
  ASSERT_TRUE(a.converged()) << a.message;
  ASSERT_TRUE(b.converged()) << b.message;
  // Same Newton matrices up to roundoff, so the same iterates, meshes and solution.
  EXPECT_EQ(a.newton_iterations, b.newton_iterations);
  EXPECT_EQ(a.factorizations, b.factorizations);
  ASSERT_EQ(a.t.size(), b.t.size());
  EXPECT_EIGEN_NEAR(a.y, b.y, 1e-10 * b.y.cwiseAbs().maxCoeff());
  EXPECT_GT(a.factorizations, 1);  // nonlinear: Newton really iterated
}

TEST_P(CollocationFormula, TheSweepsOnTwoThreadsGiveTheSameSolveBitForBit) {
  // Both paths of the Newton blocks (split and full Jacobian), each on one and on two threads, on
  // a fixed mesh long enough that the two halves overlap in time (a scratch shared between them
  // would then show).
  const OscillatorsCase c(4001);
  kfb::CollocationOptions one = options(), two = options();
  one.rel_tol = two.rel_tol = 1e-8;
  one.adapt_mesh = two.adapt_mesh = false;
  two.threads = 2;
  const auto solve = [&](const auto& problem, const kfb::CollocationOptions& o) {
    using Problem = std::decay_t<decltype(problem)>;
    auto sol = kfb::CollocationSolver<Problem>(problem, c.bc, o).solve(c.mesh, c.guess);
    EXPECT_TRUE(sol.converged()) << sol.message;
    return sol;
  };
  const auto a1 = solve(c.split, one), a2 = solve(c.split, two);
  const auto b1 = solve(c.full, one), b2 = solve(c.full, two);
  EXPECT_GT(a1.factorizations, 1);
  EXPECT_EQ(a1.factorizations, a2.factorizations);
  EXPECT_EQ(a1.t, a2.t);
  EXPECT_EQ(a1.y, a2.y);
  EXPECT_EQ(b1.t, b2.t);
  EXPECT_EQ(b1.y, b2.y);
}

TEST_P(CollocationFormula, AWorkspaceSharedBySolvesOfOtherSizesAndMethodsChangesNoResult) {
  // One workspace through solves of another dimension, mesh, elimination and thread count, in an
  // order where each later solve finds storage larger than it needs and written by another:
  // every result must be the one a fresh workspace gives, bit for bit.
  const OscillatorsCase big(801), small(41);
  kfb::CollocationOptions lu = options(), qr = options(), two = options();
  for (auto* o : {&lu, &qr, &two}) {
    o->rel_tol = 1e-8;
    o->adapt_mesh = false;  // each solve on its mesh: its storage need is known
  }
  qr.elimination = kfb::AbdElimination::kHouseholderQr;
  two.threads = 2;
  const SecondOrder pendulum{[](double, double y) { return -std::sin(y); },
                             [](double, double y) { return -std::cos(y); }};
  const Vector line = Vector::LinSpaced(101, 0, 1);
  const Matrix line_guess = guessOf(line, [](double t) { return 0.5 * t; });
  kfb::CollocationWorkspace shared;
  const auto check = [&](const auto& problem, const Conditions& bc,
                         const kfb::CollocationOptions& o, const Vector& mesh,
                         const Matrix& guess) {
    using Problem = std::decay_t<decltype(problem)>;
    const kfb::CollocationSolver<Problem> solver(problem, bc, o);
    const auto fresh = solver.solve(mesh, guess);
    const auto reused = solver.solve(mesh, guess, shared);
    ASSERT_TRUE(fresh.converged()) << fresh.message;
    EXPECT_EQ(reused.factorizations, fresh.factorizations);
    EXPECT_EQ(reused.y, fresh.y);
    EXPECT_EQ(reused.dy, fresh.dy);
  };
  check(big.split, big.bc, lu, big.mesh, big.guess);
  // The storage of the largest solve: at least its M coupling blocks of n² numbers, at most the
  // solver's peak estimate.
  const std::size_t after_big = shared.bytes();
  EXPECT_GE(after_big, sizeof(double) * 800 * 16);
  EXPECT_LE(double(after_big), lu.memoryEstimate(4, 801));
  check(pendulum, dirichlet(0, 1), qr, line, line_guess);
  check(small.full, small.bc, two, small.mesh, small.guess);
  check(big.full, big.bc, qr, big.mesh, big.guess);
  EXPECT_EQ(shared.bytes(), after_big) << "the storage only grows, and 801 nodes had the most";
}

}  // namespace
