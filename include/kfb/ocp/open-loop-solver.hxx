// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_OCP_OPEN_LOOP_SOLVER_HXX_
#define KFB_OCP_OPEN_LOOP_SOLVER_HXX_

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include "kfb/memory-limit.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/validation.hpp"

/// \cond INTERNAL
namespace kfb {

template <typename Scalar>
void OpenLoopOptionsTpl<Scalar>::validate() const {
  CollocationOptionsTpl<Scalar> c;
  c.rel_tol = rel_tol;
  c.max_nodes = max_nodes;
  c.threads = threads;
  c.validate();
  c.rel_tol = continuation_tol;
  c.validate();
  if (initial_nodes < 2 || initial_nodes > max_nodes)
    internal::throwOutOfRange("initial_nodes", initial_nodes, "an integer in [2, max_nodes]");
  requirePositive("beta_start", beta_start);
  if (!(beta_growth > Scalar(1)) || !std::isfinite(beta_growth))
    internal::throwOutOfRange("beta_growth", beta_growth, "a finite number > 1");
  if (max_continuation_steps < 1)
    internal::throwOutOfRange("max_continuation_steps", max_continuation_steps, "an integer >= 1");
  if (continuation_max_newton < 1)
    internal::throwOutOfRange("continuation_max_newton", continuation_max_newton,
                              "an integer >= 1");
  requirePositive("output_step", output_step);
  if (!(homotopy_first_step > Scalar(0) && homotopy_first_step <= Scalar(1)))
    internal::throwOutOfRange("homotopy_first_step", homotopy_first_step, "a number in (0, 1]");
  if (max_homotopy_steps < 1)
    internal::throwOutOfRange("max_homotopy_steps", max_homotopy_steps, "an integer >= 1");
  if (max_factorizations < 1)
    internal::throwOutOfRange("max_factorizations", max_factorizations, "an integer >= 1");
}

template <typename Scalar>
OpenLoopSolverTpl<Scalar>::OpenLoopSolverTpl(DescriptorOcpTpl<Scalar> ocp, Options options)
    : ocp_(std::move(ocp)), options_(std::move(options)), free_problem_(ocp_, false) {
  options_.validate();
  options_.with_obstacle = options_.with_obstacle && ocp_.hasConstraints();
}

template <typename Scalar>
OpenLoopSolverTpl<Scalar>::OpenLoopSolverTpl(const GstModelTpl<Scalar>& model, Options options)
    : OpenLoopSolverTpl(makeGstOcp(model), std::move(options)) {}

template <typename Scalar>
BvpSolutionTpl<Scalar> OpenLoopSolverTpl<Scalar>::collocate(const Problem& problem,
                                                            const VectorXs& x0,
                                                            Scalar tol,
                                                            const BvpSolutionTpl<Scalar>& start,
                                                            Workspace& workspace,
                                                            int max_newton) const {
  CollocationOptionsTpl<Scalar> c;
  c.rel_tol = tol;
  c.elimination = options_.elimination;
  c.formula = options_.formula;
  c.threads = options_.threads;
  if (max_newton > 0) c.max_newton_iterations = max_newton;
  c.max_nodes = options_.max_nodes;
  const CollocationSolver<Problem> solver(problem, problem.boundaryConditions(x0), c);
  return solver.solve(start, workspace);
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::finish(
    const Problem& problem, BvpSolutionTpl<Scalar> bvp, Result result) const {
  const int n = problem.stateDim();
  result.status = bvp.status;
  result.message = bvp.message;
  const Scalar horizon = bvp.t(bvp.t.size() - 1);
  const auto steps = static_cast<Eigen::Index>(std::llround(horizon / options_.output_step));
  result.t = VectorXs::LinSpaced(steps + 1, Scalar(0), horizon);
  const MatrixXs w = bvp.evaluate(result.t);
  result.x = w.topRows(n);
  result.p.resize(n, w.cols());
  result.u.resize(problem.controlDim(), w.cols());
  for (Eigen::Index k = 0; k < w.cols(); ++k) {
    result.p.col(k) = problem.costate(w.col(k));
    result.u.col(k) = problem.control(w.col(k));
  }
  // Cost on each collocation interval by a rule of the formula's order: Simpson (order 4) for the
  // 3-stage formula, 4-point Lobatto (order 6) for the 4-stage one.
  auto r_pen = [&](const VectorXs& wk) {
    return problem.runningCost(wk.head(n), problem.control(wk));
  };
  Scalar cost = 0;
  Scalar penetration = -std::numeric_limits<Scalar>::infinity();
  for (Eigen::Index i = 0; i + 1 < bvp.t.size(); ++i) {
    const Scalar h = bvp.t(i + 1) - bvp.t(i);
    const VectorXs mid = bvp.evaluate(bvp.t(i) + h / Scalar(2));
    if (bvp.y_mid.cols() > 0) {
      const Scalar offset = Scalar(0.5) / std::sqrt(Scalar(5));  // c = ½ ∓ 1/(2√5)
      const VectorXs left = bvp.evaluate(bvp.t(i) + (Scalar(0.5) - offset) * h);
      const VectorXs right = bvp.evaluate(bvp.t(i) + (Scalar(0.5) + offset) * h);
      cost += h / Scalar(12) *
              (r_pen(bvp.y.col(i)) + Scalar(5) * (r_pen(left) + r_pen(right)) +
               r_pen(bvp.y.col(i + 1)));
    } else {
      cost +=
          h / Scalar(6) * (r_pen(bvp.y.col(i)) + Scalar(4) * r_pen(mid) + r_pen(bvp.y.col(i + 1)));
    }
    penetration = std::max(penetration, ocp_.maxConstraint(bvp.y.col(i).head(n)));
    penetration = std::max(penetration, ocp_.maxConstraint(mid.head(n)));
  }
  for (Eigen::Index k = 0; k < result.x.cols(); ++k)
    penetration = std::max(penetration, ocp_.maxConstraint(result.x.col(k)));
  if (ocp_.hasTerminalCost()) {
    const VectorXs x_end = bvp.y.col(bvp.y.cols() - 1).head(n);
    cost += x_end.dot(ocp_.terminalCost() * x_end);
  }
  result.cost = cost;
  result.max_penetration = penetration;
  result.bvp = std::move(bvp);
  return result;
}

template <typename Scalar>
BvpSolutionTpl<Scalar> OpenLoopSolverTpl<Scalar>::predict(const BvpSolutionTpl<Scalar>& current,
                                                          const BvpSolutionTpl<Scalar>& previous,
                                                          Scalar step,
                                                          Scalar last_step) {
  // Secant predictor in log β: z + (step/last_step)(z − z_prev) on z's mesh, applied to the
  // values, slopes and midpoints alike so that the guess keeps an interpolant of the same kind.
  BvpSolutionTpl<Scalar> guess = current;
  if (!(last_step > Scalar(0)) || previous.t.size() < 2) return guess;
  const Scalar ratio = step / last_step;
  for (Eigen::Index i = 0; i < current.t.size(); ++i) {
    guess.y.col(i) += ratio * (current.y.col(i) - previous.evaluate(current.t(i)));
    guess.dy.col(i) += ratio * (current.dy.col(i) - previous.evaluateDerivative(current.t(i)));
  }
  for (Eigen::Index i = 0; i < current.y_mid.cols(); ++i)
    guess.y_mid.col(i) +=
        ratio *
        (current.y_mid.col(i) - previous.evaluate((current.t(i) + current.t(i + 1)) / Scalar(2)));
  return guess;
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::continuation(
    Problem& penalised,
    const VectorXs& x0,
    BvpSolutionTpl<Scalar> accepted,
    Scalar beta_start,
    Result result,
    int max_rejections,
    Scalar final_tol,
    Workspace& workspace) const {
  const Scalar target = ocp_.penalty().beta();
  Scalar beta_ok = 0, beta_prev = 0;
  BvpSolutionTpl<Scalar> previous;  // the accepted solution before `accepted`, for the predictor
  Scalar beta_try = std::min(beta_start, target);
  Scalar growth = options_.beta_growth;
  for (int step = 0; step < options_.max_continuation_steps; ++step) {
    const bool final_step = beta_try >= target;
    penalised.setPenaltyBeta(beta_try);
    BvpSolutionTpl<Scalar> trial =
        collocate(penalised, x0, final_step ? final_tol : options_.continuation_tol,
                  predict(accepted, previous, std::log(beta_try / beta_ok),
                          beta_prev > 0 ? std::log(beta_ok / beta_prev) : Scalar(0)),
                  workspace, final_step ? 0 : options_.continuation_max_newton);
    result.newton_iterations += trial.newton_iterations;
    result.factorizations += trial.factorizations;
    result.times += trial.times;
    if (trial.status == BvpStatus::kMaxNodes) {
      return finish(penalised, std::move(trial), std::move(result));
    }
    if (trial.converged()) {
      result.betas.push_back(beta_try);
      if (final_step) {
        return finish(penalised, std::move(trial), std::move(result));
      }
      // Few Newton iterations: the step was easy, take a bigger one next.
      if (trial.newton_iterations <= 4) growth = std::min(growth * growth, Scalar(1e4));
      beta_prev = beta_ok;
      beta_ok = beta_try;
      previous = std::move(accepted);
      accepted = std::move(trial);
      beta_try = std::min(target, beta_ok * growth);
    } else {
      ++result.rejected_steps;
      growth = std::sqrt(growth);
      if (growth < Scalar(1.01) || result.rejected_steps > max_rejections) {
        result.message = "continuation stalled at beta = " + internal::formatValue(beta_ok) + ": " +
                         trial.message;
        Result failed = finish(penalised, std::move(trial), std::move(result));
        failed.status = BvpStatus::kNotConverged;
        return failed;
      }
      beta_try = beta_ok > 0 ? beta_ok * growth : beta_try / growth;
    }
  }
  result.message =
      "continuation needed more than " + std::to_string(options_.max_continuation_steps) + " steps";
  Result failed = finish(penalised, std::move(accepted), std::move(result));
  failed.status = BvpStatus::kNotConverged;
  return failed;
}

template <typename Scalar>
void OpenLoopSolverTpl<Scalar>::requireStart(const VectorXs& x0) const {
  requireSize("x0", x0, ocp_.stateDim());
  requireAllFinite("x0", x0);
  if (options_.with_obstacle && !options_.allow_infeasible_start) ocp_.requireFeasible("x0", x0);
  const Scalar horizon = ocp_.horizon();
  requireMemory("the open-loop result on the output grid (horizon " +
                    internal::formatValue(horizon) + " / output_step " +
                    internal::formatValue(options_.output_step) + " = " +
                    internal::formatValue(std::floor(horizon / options_.output_step)) +
                    " steps, N = " + std::to_string(ocp_.stateDim()) + ")",
                options_.outputMemoryEstimate(ocp_.stateDim(), horizon));
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solve(
    const VectorXs& x0) const {
  Workspace workspace;
  return solveByBeta(x0, std::numeric_limits<int>::max(), options_.rel_tol, workspace);
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solveByBeta(
    const VectorXs& x0, int max_rejections, Scalar final_tol, Workspace& workspace) const {
  const auto start = std::chrono::steady_clock::now();
  requireStart(x0);
  const VectorXs mesh = gradedMesh(ocp_.horizon(), options_.initial_nodes);
  // β = 0: the LQ problem is linear, so one Newton step from any guess solves it on a mesh.
  MatrixXs guess = MatrixXs::Zero(2 * ocp_.stateDim(), mesh.size());
  guess.topRows(ocp_.stateDim()).colwise() = x0;
  Result result;
  BvpSolutionTpl<Scalar> initial;
  initial.t = mesh;
  initial.y = guess;  // values only: the 4-stage formula interpolates its stages linearly
  BvpSolutionTpl<Scalar> lq =
      collocate(free_problem_, x0, options_.with_obstacle ? options_.continuation_tol : final_tol,
                initial, workspace);
  result.newton_iterations += lq.newton_iterations;
  result.factorizations += lq.factorizations;
  result.times += lq.times;
  if (!options_.with_obstacle || !lq.converged()) {
    result = finish(free_problem_, std::move(lq), std::move(result));
  } else {
    Problem penalised(ocp_, true);
    result = continuation(penalised, x0, std::move(lq), options_.beta_start, std::move(result),
                          max_rejections, final_tol, workspace);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

template <typename Scalar>
bool OpenLoopSolverTpl<Scalar>::usableNeighbour(const Result& neighbour) const {
  if (!neighbour.converged() || neighbour.bvp.y.rows() != 2 * ocp_.stateDim()) return false;
  // The mesh's end is the horizon the collocation solves on: another horizon would be solved
  // silently (a plan's remainder must be shifted to start at 0 first: BvpSolution::tailFrom).
  const Scalar end = neighbour.bvp.t(neighbour.bvp.t.size() - 1), horizon = ocp_.horizon();
  if (std::abs(end - horizon) > Scalar(1e-9) * horizon)
    throw InvalidArgument("open-loop warm start: the neighbour's horizon is " +
                          internal::formatValue(end) + ", expected the problem's " +
                          internal::formatValue(horizon));
  return true;
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::warmStart(
    const VectorXs& x0, const Result& neighbour, int max_rejections, Workspace& workspace) const {
  const auto start = std::chrono::steady_clock::now();
  Result result;
  if (!options_.with_obstacle) {
    BvpSolutionTpl<Scalar> bvp =
        collocate(free_problem_, x0, options_.rel_tol, neighbour.bvp, workspace);
    result.newton_iterations += bvp.newton_iterations;
    result.factorizations += bvp.factorizations;
    result.times += bvp.times;
    result = finish(free_problem_, std::move(bvp), std::move(result));
  } else {
    const Scalar beta = neighbour.betas.empty() ? options_.beta_start : neighbour.betas.back();
    Problem penalised(ocp_, true);
    result = continuation(penalised, x0, neighbour.bvp, beta, std::move(result), max_rejections,
                          options_.rel_tol, workspace);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solve(
    const VectorXs& x0, const Result& neighbour) const {
  const auto start = std::chrono::steady_clock::now();
  requireStart(x0);
  if (!usableNeighbour(neighbour)) return solve(x0);
  Workspace workspace;
  constexpr int kUnbounded = std::numeric_limits<int>::max();
  Result result = warmStart(x0, neighbour, kUnbounded, workspace);
  if (!result.converged()) {
    Result cold = solveByBeta(x0, kUnbounded, options_.rel_tol, workspace);
    cold.rejected_steps += result.rejected_steps;
    result = std::move(cold);
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::startHomotopy(
    const VectorXs& x0, const VectorXs& anchor, int budget, Workspace& workspace) const {
  // The anchor to the continuation's tolerance only: the homotopy steps need no more, and its
  // mesh stays as coarse as theirs.
  Result result =
      solveByBeta(anchor, std::numeric_limits<int>::max(), options_.continuation_tol, workspace);
  if (!result.converged()) {
    result.message = "the anchor's own solve failed: " + result.message;
    return result;
  }
  Problem penalised(ocp_, true);
  BvpSolutionTpl<Scalar> accepted = std::move(result.bvp);
  Scalar s_ok = 0, ds = options_.homotopy_first_step;
  for (int step = 0; step < options_.max_homotopy_steps; ++step) {
    const Scalar s_try = std::min(Scalar(1), s_ok + ds);
    const bool final_step = s_try >= Scalar(1);
    const VectorXs x_s = final_step ? x0 : VectorXs(anchor + s_try * (x0 - anchor));
    if (ocp_.maxConstraint(x_s) >= 0 && !options_.allow_infeasible_start) {
      result.status = BvpStatus::kNotConverged;
      result.message = "the straight path from the anchor to x0 enters the obstacle at s = " +
                       internal::formatValue(s_try);
      return result;
    }
    BvpSolutionTpl<Scalar> trial =
        collocate(penalised, x_s, final_step ? options_.rel_tol : options_.continuation_tol,
                  accepted, workspace, final_step ? 0 : options_.continuation_max_newton);
    result.newton_iterations += trial.newton_iterations;
    result.factorizations += trial.factorizations;
    result.times += trial.times;
    if (trial.status == BvpStatus::kMaxNodes || (final_step && trial.converged()))
      return finish(penalised, std::move(trial), std::move(result));
    if (trial.converged()) {
      s_ok = s_try;
      accepted = std::move(trial);
      if (accepted.newton_iterations <= 4) ds *= Scalar(2);  // an easy step: a bigger one next
    } else {
      ds *= Scalar(0.5);
      ++result.rejected_steps;
    }
    const char* stop = ds < Scalar(1e-3)                ? "stalled"
                       : result.factorizations > budget ? "reached the effort bound"
                                                        : nullptr;
    if (stop) {
      Result failed = finish(penalised, std::move(accepted), std::move(result));
      failed.status = BvpStatus::kNotConverged;
      failed.message = std::string("start homotopy ") + stop +
                       " at s = " + internal::formatValue(s_ok) + " (" + trial.message + ")";
      return failed;
    }
  }
  Result failed = finish(penalised, std::move(accepted), std::move(result));
  failed.status = BvpStatus::kNotConverged;
  failed.message = "start homotopy needed more than " +
                   std::to_string(options_.max_homotopy_steps) +
                   " steps (at s = " + internal::formatValue(s_ok) + ")";
  return failed;
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solve(
    const VectorXs& x0, const std::vector<VectorXs>& anchors) const {
  Workspace workspace;
  return solveByStrategies(x0, nullptr, anchors, workspace);
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solve(
    const VectorXs& x0, const Result& neighbour, const std::vector<VectorXs>& anchors) const {
  Workspace workspace;
  return solveByStrategies(x0, &neighbour, anchors, workspace);
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solve(
    const VectorXs& x0, const std::vector<VectorXs>& anchors, Workspace& workspace) const {
  return solveByStrategies(x0, nullptr, anchors, workspace);
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solve(
    const VectorXs& x0,
    const Result& neighbour,
    const std::vector<VectorXs>& anchors,
    Workspace& workspace) const {
  return solveByStrategies(x0, &neighbour, anchors, workspace);
}

template <typename Scalar>
typename OpenLoopSolverTpl<Scalar>::Result OpenLoopSolverTpl<Scalar>::solveByStrategies(
    const VectorXs& x0,
    const Result* neighbour,
    const std::vector<VectorXs>& anchors,
    Workspace& workspace) const {
  const auto start = std::chrono::steady_clock::now();
  requireStart(x0);
  for (const VectorXs& anchor : anchors) {
    requireSize("anchor", anchor, ocp_.stateDim());
    requireAllFinite("anchor", anchor);
  }
  std::optional<Result> best;
  std::vector<OpenLoopAttemptTpl<Scalar>> attempts;
  int spent = 0;
  CollocationTimes times;  // of every strategy tried, not only the one that is returned
  auto attempt = [&](const std::string& strategy, Result r) {
    spent += r.factorizations;
    times += r.times;
    OpenLoopAttemptTpl<Scalar>& a = attempts.emplace_back();
    a.strategy = strategy;
    a.status = r.status;
    a.message = r.message;
    a.cost = r.cost;
    a.max_penetration = r.max_penetration;
    a.factorizations = r.factorizations;
    a.seconds = r.seconds;
    if (r.converged()) {
      a.x = r.x;
      a.p = r.p;
      a.u = r.u;
    }
    // The cheapest converged result wins; the first failure stands until a strategy converges.
    if (!best || (r.converged() && (!best->converged() || r.cost < best->cost))) {
      r.strategy = strategy;
      best = std::move(r);
    }
  };
  // An anchor equal to x0 is the β continuation again; the homotopy needs the obstacle.
  auto usable = [&](const VectorXs& a) {
    return options_.with_obstacle && (a - x0).cwiseAbs().maxCoeff() > 0;
  };
  // With another strategy to come, a stalling β continuation is given up early.
  const bool alternatives = std::any_of(anchors.begin(), anchors.end(), usable);
  if (neighbour && usableNeighbour(*neighbour))
    attempt(kWarmStartStrategy,
            warmStart(x0, *neighbour, kRejectionsBeforeAnotherStrategy, workspace));
  if (!best || !best->converged() || options_.try_all_strategies)
    attempt("beta continuation", solveByBeta(x0,
                                             alternatives ? kRejectionsBeforeAnotherStrategy
                                                          : std::numeric_limits<int>::max(),
                                             options_.rel_tol, workspace));
  for (std::size_t k = 0; k < anchors.size(); ++k) {
    if (best->converged() && !options_.try_all_strategies) break;
    if (spent >= options_.max_factorizations) break;
    if (!usable(anchors[k])) continue;
    const std::string name = "start homotopy from anchor " + std::to_string(k + 1);
    if (ocp_.maxConstraint(anchors[k]) >= 0 && !options_.allow_infeasible_start) {
      OpenLoopAttemptTpl<Scalar>& refused = attempts.emplace_back();
      refused.strategy = name;
      refused.message = "the anchor violates a constraint";
      continue;
    }
    const auto t0 = std::chrono::steady_clock::now();
    Result homotopy = startHomotopy(x0, anchors[k], options_.max_factorizations - spent, workspace);
    homotopy.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    attempt(name, std::move(homotopy));
  }
  Result result = std::move(*best);
  if (!result.converged()) {
    std::string why;
    for (const auto& a : attempts) why += (why.empty() ? "" : "; ") + a.strategy + ": " + a.message;
    result.message = why;
  }
  result.attempts = std::move(attempts);
  result.times = times;
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return result;
}

}  // namespace kfb
/// \endcond

#endif  // KFB_OCP_OPEN_LOOP_SOLVER_HXX_
