// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_BVP_COLLOCATION_SOLVER_HXX_
#define KFB_BVP_COLLOCATION_SOLVER_HXX_

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "kfb/bvp/collocation-jacobians.hxx"
#include "kfb/bvp/collocation-state.hxx"
#include "kfb/bvp/lobatto-four-stage.hxx"
#include "kfb/bvp/lobatto-three-stage.hxx"
#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/stopwatch.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void CollocationOptionsTpl<Scalar>::validate() const {
  using std::isfinite;
  if (!isfinite(rel_tol) || !(rel_tol >= Scalar(1e-13)) || !(rel_tol < Scalar(1)))
    internal::throwOutOfRange("tol (relative tolerance)", rel_tol, "a number in [1e-13, 1)");
  requirePositive("abs_floor", abs_floor);
  if (max_nodes < 3) internal::throwOutOfRange("max_nodes", max_nodes, "an integer >= 3");
  if (max_mesh_iterations < 1)
    internal::throwOutOfRange("max_mesh_iterations", max_mesh_iterations, "an integer >= 1");
  if (max_newton_iterations < 1)
    internal::throwOutOfRange("max_newton_iterations", max_newton_iterations, "an integer >= 1");
  requirePositive("newton_tol_factor", newton_tol_factor);
  requirePositive("min_damping", min_damping);
  if (threads < 0) internal::throwOutOfRange("threads", threads, "an integer >= 0 (0: all cores)");
}

template <typename Scalar>
Eigen::Matrix<Scalar, Eigen::Dynamic, 1> gradedMesh(Scalar horizon, int nodes, Scalar grading) {
  requirePositive("horizon", horizon);
  if (nodes < 2) internal::throwOutOfRange("mesh nodes", nodes, "an integer >= 2");
  if (!(grading >= Scalar(0) && grading < Scalar(1)))
    internal::throwOutOfRange("mesh grading", grading, "a number in [0, 1)");
  const Scalar pi = Scalar(3.14159265358979323846264338327950288L);
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> t(nodes);
  for (int k = 0; k < nodes; ++k) {
    const Scalar s = Scalar(k) / Scalar(nodes - 1);
    t(k) = horizon *
           ((Scalar(1) - grading) * s + grading * (Scalar(1) - std::cos(pi * s)) / Scalar(2));
  }
  t(0) = Scalar(0);
  t(nodes - 1) = horizon;
  return t;
}

template <typename Problem>
CollocationSolver<Problem>::CollocationSolver(const Problem& problem,
                                              Conditions conditions,
                                              Options options)
    : problem_(problem), conditions_(std::move(conditions)), options_(std::move(options)) {
  options_.validate();
  conditions_.validate(problem_.dim());
  const auto& mass = problem_.massMatrix();
  if (mass.rows() != problem_.dim() || mass.cols() != problem_.dim())
    throw InvalidArgument("collocation: mass matrix must be n × n with n = " +
                          std::to_string(problem_.dim()));
}

template <typename Problem>
typename CollocationSolver<Problem>::VectorXs CollocationSolver<Problem>::scales(const VectorXs& z,
                                                                                 int n) const {
  const Eigen::Map<const MatrixXs> points(z.data(), n, z.size() / n);
  return points.cwiseAbs().rowwise().maxCoeff().array() + options_.abs_floor;
}

template <typename Problem>
typename CollocationSolver<Problem>::Scalar CollocationSolver<Problem>::scaledNorm(
    const VectorXs& v, const VectorXs& scale) {
  const Eigen::Map<const MatrixXs> points(v.data(), scale.size(), v.size() / scale.size());
  return (points.cwiseAbs().array().colwise() / scale.array()).maxCoeff();
}

template <typename Problem>
template <typename Formula>
bool CollocationSolver<Problem>::factorizeNewtonMatrix(Formula& formula,
                                                       State& w,
                                                       const VectorXs& z,
                                                       Solution& out) const {
  const internal::Stopwatch clock;
  try {
    formula.factorize(w, z);
    out.times.factorizations += clock.seconds();
  } catch (const NumericalError& e) {
    out.times.factorizations += clock.seconds();
    out.status = BvpStatus::kSingular;
    out.message = std::string("Newton matrix singular on a mesh of ") + std::to_string(w.m + 1) +
                  " nodes: " + e.what();
    return false;
  }
  ++out.factorizations;
  return true;
}

template <typename Problem>
template <typename Formula>
typename CollocationSolver<Problem>::DampedStep CollocationSolver<Problem>::dampedStep(
    Formula& formula, State& w, const VectorXs& z, Scalar norm_delta, Iterate& it) const {
  // The natural monotonicity test ‖J⁻¹R(z + λΔ)‖ ≤ (1 − λ/4)‖Δ‖ (Deuflhard), halving λ.
  const Scalar tol = newtonTolerance();
  it.theta = 0;
  while (it.lambda >= options_.min_damping) {
    it.z_trial = z + it.lambda * it.delta;
    formula.residual(w, it.z_trial, it.r_trial);
    if (it.r_trial.allFinite()) {
      it.delta_bar = -it.r_trial;
      formula.solveNewtonSystem(w, it.delta_bar);
      it.theta = scaledNorm(it.delta_bar, w.scale) / norm_delta;
      if (std::isfinite(it.theta) && it.theta <= Scalar(1) - it.lambda / Scalar(4))
        return DampedStep::kAccepted;
    }
    // Roundoff floor: a full step that no longer contracts although the correction is already
    // within 10× the Newton tolerance cannot be improved by damping — accept it.
    if (it.lambda == Scalar(1) && norm_delta <= Scalar(10) * tol)
      return DampedStep::kFullStepAtFloor;
    it.lambda *= Scalar(0.5);
  }
  return DampedStep::kFailed;
}

template <typename Problem>
template <typename Formula>
bool CollocationSolver<Problem>::newton(Formula& formula,
                                        State& w,
                                        VectorXs& z,
                                        Solution& out) const {
  w.scale = scales(z, w.n);
  const Scalar tol = newtonTolerance();
  Iterate it;
  formula.residual(w, z, it.r);
  if (!it.r.allFinite()) {
    out.status = BvpStatus::kNotConverged;
    out.message = "the initial guess gives a non-finite residual";
    return false;
  }
  bool need_jacobian = true;
  for (int iter = 0; iter < options_.max_newton_iterations; ++iter) {
    ++out.newton_iterations;
    if (need_jacobian) {
      if (!factorizeNewtonMatrix(formula, w, z, out)) return false;
      it.delta = -it.r;
      formula.solveNewtonSystem(w, it.delta);
    }  // else: delta holds the simplified correction of the previous step (chord step)
    const Scalar norm_delta = scaledNorm(it.delta, w.scale);
    if (!std::isfinite(norm_delta)) break;
    const DampedStep step = norm_delta <= tol ? DampedStep::kFullStepAtFloor
                                              : dampedStep(formula, w, z, norm_delta, it);
    if (step == DampedStep::kFullStepAtFloor) {
      z += it.delta;
      return true;
    }
    if (step == DampedStep::kFailed) {
      out.status = BvpStatus::kNotConverged;
      out.message = "Newton damping fell below " + internal::formatValue(options_.min_damping) +
                    " on a mesh of " + std::to_string(w.m + 1) + " nodes (scaled correction " +
                    internal::formatValue(norm_delta) + ")";
      return false;
    }
    z.swap(it.z_trial);
    it.r.swap(it.r_trial);  // the formula's state now belongs to z (its last residual was z_trial)
    // The scales follow the iterate: a guess with λ = 0 must not make λ's corrections look huge.
    w.scale = scales(z, w.n);
    const bool full_step = it.lambda == Scalar(1);
    if (full_step && scaledNorm(it.delta_bar, w.scale) <= tol) {
      z += it.delta_bar;
      return true;
    }
    // Fast contraction after a full step: keep the factorisation (chord step with Δ̄).
    need_jacobian = !(full_step && it.theta <= Scalar(0.25));
    if (!need_jacobian) it.delta.swap(it.delta_bar);
    it.lambda = full_step ? Scalar(1) : std::min(Scalar(1), Scalar(2) * it.lambda);
  }
  out.status = BvpStatus::kNotConverged;
  out.message = "Newton did not converge in " + std::to_string(options_.max_newton_iterations) +
                " iterations on a mesh of " + std::to_string(w.m + 1) + " nodes";
  return false;
}

template <typename Problem>
template <typename Formula>
void CollocationSolver<Problem>::fillSolution(Formula& formula,
                                              State& w,
                                              const VectorXs& z,
                                              Solution& out) const {
  const int n = w.n;
  VectorXs r;
  formula.residual(w, z, r);  // refreshes w.f for z
  out.t = w.t;
  out.y = Eigen::Map<const MatrixXs>(z.data(), n, w.m + 1);
  out.dy = w.f;
  if (Formula::kKeepsMidValues)
    out.y_mid = w.mid;
  else
    out.y_mid.resize(n, 0);
}

template <typename Problem>
template <typename Formula>
void CollocationSolver<Problem>::estimateError(Formula& formula,
                                               State& w,
                                               internal::CollocationJacobians<Problem>& jacobians,
                                               const VectorXs& z,
                                               Solution& out) const {
  fillSolution(formula, w, z, out);
  const int n = w.n;
  // Residual r = S' − 𝓜⁻¹G(S) between the collocation points, where r vanishes.
  const std::vector<Scalar> samples = Formula::errorSamples();
  const int per = static_cast<int>(samples.size());
  MatrixXs s(n, per * w.m), ds(n, per * w.m), g(n, per * w.m);
  for (int i = 0; i < w.m; ++i)
    for (int k = 0; k < per; ++k) {
      const Scalar tau = w.t(i) + samples[static_cast<std::size_t>(k)] * w.step(i);
      s.col(per * i + k) = out.evaluate(tau);
      ds.col(per * i + k) = out.evaluateDerivative(tau);
      problem_.rhs(tau, s.col(per * i + k), g.col(per * i + k));
    }
  const MatrixXs residual = ds - jacobians.solveMass(g);
  w.scale = scales(z, n);
  out.error_estimate.resize(w.m);
  for (int i = 0; i < w.m; ++i) {
    const Scalar h = w.step(i);
    const Scalar worst =
        (residual.middleCols(per * i, per).cwiseAbs().array().colwise() / w.scale.array())
            .maxCoeff();
    out.error_estimate(i) =
        std::isfinite(worst) ? h * worst : std::numeric_limits<Scalar>::infinity();
  }
  out.max_error_estimate = out.error_estimate.maxCoeff();
}

template <typename Problem>
std::string CollocationSolver<Problem>::meshCapExceeded(int n, Eigen::Index nodes) const {
  if (nodes > options_.max_nodes)
    return "more than max_nodes = " + std::to_string(options_.max_nodes);
  std::string source;
  const double limit = memoryLimitBytes(&source), need = options_.memoryEstimate(n, nodes);
  if (limit > 0 && !(need <= limit))
    return "whose factorisation needs about " + formatBytes(need) + ", more than " + source + " (" +
           formatBytes(limit) + ")";
  return {};
}

template <typename Problem>
typename CollocationSolver<Problem>::VectorXs CollocationSolver<Problem>::adaptMesh(
    const Solution& current, bool allow_removal, Scalar order) const {
  const Scalar tol = options_.rel_tol;
  // est ∝ h^p with p = `order`, that of the formula's interpolant.
  const Scalar merge_below = tol / (Scalar(4) * std::pow(Scalar(2), order));
  const auto& t = current.t;
  const auto& est = current.error_estimate;
  const Eigen::Index m = est.size();
  std::vector<Scalar> mesh{t(0)};
  for (Eigen::Index i = 0; i < m;) {
    const Scalar e = est(i);
    if (e > tol) {
      // k pieces reduce the estimate by k^p; aim at half the tolerance, 2 to 4 pieces.
      const Scalar wanted = std::ceil(std::pow(e / (Scalar(0.5) * tol), Scalar(1) / order));
      const int pieces = std::isfinite(wanted) ? std::clamp(static_cast<int>(wanted), 2, 4) : 4;
      for (int k = 1; k < pieces; ++k)
        mesh.push_back(t(i) + (t(i + 1) - t(i)) * Scalar(k) / Scalar(pieces));
      mesh.push_back(t(i + 1));
      ++i;
    } else if (allow_removal && i + 1 < m && std::max(e, est(i + 1)) < merge_below &&
               (t(i + 2) - t(i)) < Scalar(3) * std::min(t(i + 1) - t(i), t(i + 2) - t(i + 1))) {
      mesh.push_back(t(i + 2));  // merging doubles h: predicted estimate ≤ 2^p·max < tol/4
      i += 2;
    } else {
      mesh.push_back(t(i + 1));
      ++i;
    }
  }
  return Eigen::Map<const VectorXs>(mesh.data(), static_cast<Eigen::Index>(mesh.size()));
}

template <typename Problem>
template <typename Formula>
typename CollocationSolver<Problem>::VectorXs CollocationSolver<Problem>::unknownsOn(
    const VectorXs& mesh, const Solution& interpolant) const {
  const int n = problem_.dim();
  const Eigen::Index m = mesh.size() - 1;
  VectorXs z(n * (mesh.size() + Formula::kInteriorStages * m));
  for (Eigen::Index i = 0; i <= m; ++i) z.segment(i * n, n) = interpolant.evaluate(mesh(i));
  if constexpr (Formula::kInteriorStages > 0) Formula::stagesFrom(mesh, interpolant, z);
  return z;
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solve(
    const VectorXs& mesh, const MatrixXs& guess) const {
  Workspace workspace;
  return solve(mesh, guess, workspace);
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solve(
    const Solution& previous) const {
  Workspace workspace;
  return solve(previous, workspace);
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solve(
    const VectorXs& mesh, const MatrixXs& guess, Workspace& workspace) const {
  return solveFrom(mesh, guess, nullptr, workspace);
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solve(
    const Solution& previous, Workspace& workspace) const {
  const bool usable = previous.t.size() >= 2 && previous.dy.rows() == previous.y.rows() &&
                      previous.dy.cols() == previous.y.cols();
  return solveFrom(previous.t, previous.y, usable ? &previous : nullptr, workspace);
}

template <typename Problem>
void CollocationSolver<Problem>::requireValidStart(const VectorXs& mesh,
                                                   const MatrixXs& guess) const {
  const int n = problem_.dim();
  const Eigen::Index nodes = mesh.size();
  if (nodes < 2) throw InvalidArgument("collocation: the initial mesh needs at least 2 nodes");
  if (nodes > options_.max_nodes)
    throw InvalidArgument("collocation: the initial mesh has " + std::to_string(nodes) +
                          " nodes, more than max_nodes = " + std::to_string(options_.max_nodes));
  requireAllFinite("collocation: mesh", mesh);
  for (Eigen::Index i = 0; i + 1 < nodes; ++i)
    if (!(mesh(i + 1) > mesh(i)))
      throw InvalidArgument("collocation: mesh must be strictly increasing (t[" +
                            std::to_string(i + 1) + "] <= t[" + std::to_string(i) + "])");
  if (guess.rows() != n || guess.cols() != nodes)
    throw InvalidArgument("collocation: guess is " + std::to_string(guess.rows()) + " × " +
                          std::to_string(guess.cols()) + ", expected n × nodes = " +
                          std::to_string(n) + " × " + std::to_string(nodes));
  requireAllFinite("collocation: guess", guess);
  requireMemory("collocation on the initial mesh of " + std::to_string(nodes) +
                    " nodes (ODE dimension " + std::to_string(n) + ")",
                options_.memoryEstimate(n, nodes));
}

template <typename Problem>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solveFrom(
    const VectorXs& mesh,
    const MatrixXs& guess,
    const Solution* shape,
    Workspace& workspace) const {
  requireValidStart(mesh, guess);
  if (fourStage())
    return solveWith<internal::LobattoFourStage<Problem>>(mesh, guess, shape, workspace);
  return solveWith<internal::LobattoThreeStage<Problem>>(mesh, guess, shape, workspace);
}

template <typename Problem>
template <typename Formula>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::solveWith(
    const VectorXs& mesh,
    const MatrixXs& guess,
    const Solution* shape,
    Workspace& workspace) const {
  State w;
  w.n = problem_.dim();
  w.na = static_cast<int>(conditions_.left.rows());
  // The workspace's factor storage for this solve, handed back however the solve ends.
  w.abd = std::move(workspace.elimination_);
  w.abd.setMethod(options_.elimination);
  struct HandBack {
    Workspace& to;
    State& from;
    ~HandBack() { to.elimination_ = std::move(from.abd); }
  } hand_back{workspace, w};
  internal::CollocationJacobians<Problem> jacobians(problem_);
  Formula formula(problem_, conditions_, jacobians, options_.threads);
  VectorXs z = Eigen::Map<const VectorXs>(guess.data(), guess.size());
  if constexpr (Formula::kInteriorStages > 0) {
    if (shape) {
      z = unknownsOn<Formula>(mesh,
                              *shape);  // the previous solution's interpolant gives the stages
    } else {
      z.conservativeResize(w.n * (mesh.size() + Formula::kInteriorStages * (mesh.size() - 1)));
      Formula::stagesFromNodes(guess, z);  // only node values given
    }
  }
  const internal::Stopwatch clock;
  Solution out = adaptMeshAndSolve(formula, w, jacobians, mesh, std::move(z));
  out.times.total = clock.seconds();
  return out;
}

template <typename Problem>
template <typename Formula>
typename CollocationSolver<Problem>::Solution CollocationSolver<Problem>::adaptMeshAndSolve(
    Formula& formula,
    State& w,
    internal::CollocationJacobians<Problem>& jacobians,
    const VectorXs& mesh,
    VectorXs z) const {
  Solution out;
  VectorXs current_mesh = mesh;
  std::vector<Eigen::Index> sizes_seen;
  bool allow_removal = options_.remove_nodes;
  for (int iteration = 0; iteration < options_.max_mesh_iterations; ++iteration) {
    w.t = current_mesh;
    w.m = static_cast<int>(current_mesh.size()) - 1;
    ++out.mesh_iterations;
    if (!newton(formula, w, z, out)) {
      fillSolution(formula, w, z, out);
      return out;
    }
    const internal::Stopwatch mesh_clock;
    estimateError(formula, w, jacobians, z, out);
    out.times.mesh += mesh_clock.seconds();
    if (options_.progress) options_.progress(w.m + 1, out.max_error_estimate);
    if (!options_.adapt_mesh || out.max_error_estimate <= options_.rel_tol) {
      out.status = BvpStatus::kConverged;
      out.message.clear();
      return out;
    }
    const internal::Stopwatch adapt_clock;
    const VectorXs next = adaptMesh(out, allow_removal, Scalar(Formula::kInterpolantOrder));
    const std::string over_cap = meshCapExceeded(w.n, next.size());
    if (!over_cap.empty()) {
      out.status = BvpStatus::kMaxNodes;
      out.message = "meeting rel_tol = " + internal::formatValue(options_.rel_tol) + " needs " +
                    std::to_string(next.size()) + " nodes, " + over_cap + " (max error estimate " +
                    internal::formatValue(out.max_error_estimate) + ")";
      return out;
    }
    // A mesh size seen before means insertion and removal are cycling: stop removing.
    if (std::find(sizes_seen.begin(), sizes_seen.end(), next.size()) != sizes_seen.end())
      allow_removal = false;
    sizes_seen.push_back(next.size());
    VectorXs next_z = unknownsOn<Formula>(next, out);
    out.times.mesh += adapt_clock.seconds();
    z.swap(next_z);
    current_mesh = next;
  }
  out.status = BvpStatus::kNotConverged;
  out.message = "mesh adaptation did not meet the tolerance in " +
                std::to_string(options_.max_mesh_iterations) + " iterations (max error estimate " +
                internal::formatValue(out.max_error_estimate) + ")";
  return out;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_BVP_COLLOCATION_SOLVER_HXX_
