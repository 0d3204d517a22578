// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop-driven aggregation on a small case: two training trajectories from rest, a pool of
// moving starts that their data do not cover, one round.
#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "kfb/data/lqr-superposition.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/start-shorthand.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/ocp/reduced-gst-ocp.hpp"
#include "kfb/training/closed-loop-aggregation.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "kfb_test/eigen-matchers.hpp"
#include "kfb_test/expect-error.hpp"

namespace {

struct SmallCase {
  kfb::GstModel model;
  kfb::DescriptorOcp ocp = kfb::makeGstOcp(model);
  kfb::OpenLoopOptions solver = [] {
    kfb::OpenLoopOptions o;
    o.allow_infeasible_start = true;  // the loops' states may lie inside the ball
    return o;
  }();
  kfb::OpenLoopBatch batch{model, solver, 0.5, 1.5, 2};
  kfb::MultiStageSurrogate linear{1, 1};
  kfb::SampleSet rest_data;
  kfb::StageSpecTpl<double> stage;
  std::vector<Eigen::VectorXd> pool;

  SmallCase() {
    const auto lqr = kfb::lqrSuperposedSamples(
        model, kfb::OpenLoopOptions(), {{8, 4, 0, 0}, {9, 0, 0, 0}, {3, 5, 1, -1}}, 0.5, 16.0);
    kfb::MultiStageTrainer trainer(ocp.stateDim(), ocp.stateDim());
    kfb::StageSpecTpl<double> linear_spec;
    linear_spec.vkoga.max_centers = 36;
    trainer.addStage(linear_spec, lqr.x, lqr.y);
    linear = trainer.surrogate();
    rest_data = batch.run({{8, 4, 0, 0}, {9, 0, 0, 0}}).samples;
    stage.name = "stage 2";
    stage.kernel = kfb::KernelType::kLinearGaussian;
    stage.gamma = 0.1;
    stage.vkoga.max_centers = 12;
    // Moving down onto the ball, and a start at rest next to the training data.
    for (const auto& s : {kfb::StartSpec{7.5, 4, 0, -9}, kfb::StartSpec{9.5, 3, -2, -8},
                          kfb::StartSpec{8, 4, 0, 0}})
      pool.push_back(model.startState(s.dx, s.dy, s.vx, s.vy));
  }
};

const SmallCase& smallCase() {
  static const SmallCase c;
  return c;
}

kfb::AggregationOptions oneRound() {
  kfb::AggregationOptions o;
  o.rounds = 1;
  o.states_per_loop = 1;
  o.threads = 2;
  return o;
}

// The rule, checked state by state on loops simulated here: a pick is the loop's earliest
// candidate (every 0.05 up to t = 1.5) outside the ball, at most 0.5 before a state near it
// (β·max C ≥ −5), or anywhere on a loop that misses the target, where the last stage's relative
// power is ≥ 0.3; none is picked from a loop without one.
TEST(ClosedLoopAggregation, PicksTheEarliestUncoveredStateApproachingTheBallOfEachLoop) {
  const SmallCase& c = smallCase();
  const kfb::ClosedLoopAggregation aggregation(c.batch, kfb::ClosedLoopOptions(), oneRound());
  kfb::MultiStageTrainer trainer(c.linear);
  trainer.addStage(c.stage, c.rest_data.x, c.rest_data.y, c.rest_data.trajectory);
  const kfb::MultiStageSurrogate& surrogate = trainer.surrogate();
  kfb::AggregationRound round;
  const auto picks = aggregation.select(surrogate, c.pool, round);

  const kfb::SurrogateFeedbackLaw law(surrogate, c.ocp);
  const kfb::PowerFunction power(surrogate.stages().back());
  const double near = -5.0 / c.ocp.penalty().beta();
  std::vector<long> expected_loops;
  for (std::size_t i = 0; i < c.pool.size(); ++i) {
    const auto loop = kfb::ClosedLoopSimulator(c.ocp).simulate(law, c.pool[i]);
    const bool reached = loop.x.col(loop.x.cols() - 1).norm() <= 1e-2 * c.pool[i].norm();
    auto approaching = [&](Eigen::Index k) {
      for (Eigen::Index j = k; j < loop.t.size() && loop.t(j) <= loop.t(k) + 0.5 + 1e-9; ++j)
        if (c.ocp.maxConstraint(loop.x.col(j)) >= near) return true;
      return false;
    };
    for (Eigen::Index k = 0; k <= 150; k += 5) {
      const Eigen::VectorXd x = loop.x.col(k);
      if ((approaching(k) || !reached) && c.ocp.maxConstraint(x) <= 0 && power.relative(x) >= 0.3) {
        expected_loops.push_back(long(i));
        const auto pick = std::find_if(picks.begin(), picks.end(),
                                       [&](const auto& p) { return p.loop == long(i); });
        ASSERT_NE(pick, picks.end()) << "loop " << i;
        EXPECT_DOUBLE_EQ(pick->time, loop.t(k));
        EXPECT_LE((pick->state - x).norm(), 1e-12 * x.norm());
        EXPECT_NEAR(pick->relative_power, power.relative(x), 1e-12);
        EXPECT_EQ(pick->approaching, approaching(k));
        break;
      }
    }
  }
  ASSERT_EQ(picks.size(), expected_loops.size());
  ASSERT_FALSE(picks.empty()) << "the moving starts must be uncovered by rest data";
  EXPECT_EQ(round.loops, 3);
  EXPECT_EQ(round.uncovered_loops, long(picks.size()));
  for (std::size_t j = 0; j < picks.size(); ++j) EXPECT_EQ(picks[j].loop, expected_loops[j]);
  EXPECT_EQ(std::count_if(picks.begin(), picks.end(), [](const auto& p) { return p.loop == 2; }), 0)
      << "the start at rest lies on the training data";

  // The cap keeps the states of largest relative power.
  kfb::AggregationOptions capped = oneRound();
  capped.max_solves_per_round = 1;
  kfb::AggregationRound capped_round;
  const auto top = kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), capped)
                       .select(surrogate, c.pool, capped_round);
  ASSERT_EQ(top.size(), 1u);
  for (const auto& p : picks) EXPECT_LE(p.relative_power, top[0].relative_power);
  EXPECT_EQ(capped_round.qualifying_states, long(picks.size()));
}

// With every mode kept the reduced model is the full one in other coordinates: its loops on the
// full-order plant, projected, are its own loops, so the picks agree — the loop, the time, the
// state and its relative power — to the integrator's tolerance.
TEST(ClosedLoopAggregation, LoopsOnTheFullOrderPlantPickWhatTheEquivalentReducedModelPicks) {
  const kfb::GstModel model;
  const auto cb = kfb::reduceGstModel(model, model.numReducedDofs() - 2).orthonormalized();
  const kfb::DescriptorOcp reduced = kfb::makeReducedGstOcp(model, cb);
  const Eigen::Index k = reduced.stateDim();
  const kfb::OpenLoopBatch batch(reduced, kfb::StartShorthand{}, kfb::OpenLoopOptions(), 0.5, 1.5,
                                 2);
  // A surrogate in reduced coordinates: the LQR gradient, and a Gaussian stage on two rest states.
  const kfb::Lqr lqr(reduced);
  kfb::MultiStageSurrogate surrogate(k, k);
  surrogate.addStage(
      kfb::KernelExpansion(kfb::Kernel::linear(), Eigen::MatrixXd::Identity(k, k), 2 * lqr.p()));
  Eigen::MatrixXd centres(2, k);
  centres.row(0) = cb.projectState(model.startState(8, 4, 0, 0)).transpose();
  centres.row(1) = cb.projectState(model.startState(9, 0, 0, 0)).transpose();
  surrogate.addStage(kfb::KernelExpansion(kfb::Kernel::linearGaussian(0.1), centres,
                                          1e-3 * Eigen::MatrixXd::Random(2, k)));
  std::vector<Eigen::VectorXd> pool;
  for (const auto& s :
       {kfb::StartSpec{7.5, 4, 0, -9}, kfb::StartSpec{9.5, 3, -2, -8}, kfb::StartSpec{6, 5, 3, -6}})
    pool.push_back(cb.projectState(model.startState(s.dx, s.dy, s.vx, s.vy)));
  const auto plant = std::make_shared<const kfb::FullOrderPlant>(
      kfb::FullOrderPlant{kfb::makeGstOcp(model), cb.basis(), cb.projector(), 2});

  kfb::AggregationRound on_reduced, on_full;
  const auto own = kfb::ClosedLoopAggregation(batch, kfb::ClosedLoopOptions(), oneRound())
                       .select(surrogate, pool, on_reduced);
  const auto full = kfb::ClosedLoopAggregation(batch, kfb::ClosedLoopOptions(), oneRound(), plant)
                        .select(surrogate, pool, on_full);
  ASSERT_FALSE(own.empty());
  ASSERT_EQ(full.size(), own.size());
  for (std::size_t j = 0; j < own.size(); ++j) {
    EXPECT_EQ(full[j].loop, own[j].loop);
    EXPECT_DOUBLE_EQ(full[j].time, own[j].time);
    EXPECT_LE((full[j].state - own[j].state).norm(), 1e-5 * own[j].state.norm()) << j;
    EXPECT_NEAR(full[j].relative_power, own[j].relative_power, 1e-5) << j;
  }
  EXPECT_EQ(on_full.missed_target, on_reduced.missed_target);
  EXPECT_EQ(on_full.failed_loops, on_reduced.failed_loops);

  // Maps of q alone (one block) do not fit states [q; q̇].
  const auto one_block = std::make_shared<const kfb::FullOrderPlant>(
      kfb::FullOrderPlant{kfb::makeGstOcp(model), cb.basis(), cb.projector(), 1});
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(batch, kfb::ClosedLoopOptions(), oneRound(), one_block); },
      {"full-order plant's basis", "do not map"}));
}

// One round adds exactly the picked states' optimal trajectories (a direct solve from each
// state agrees), under new trajectory ids, and refits the stage on the union.
TEST(ClosedLoopAggregation, OneRoundAddsTheOpenLoopsFromThePickedStates) {
  const SmallCase& c = smallCase();
  const kfb::ClosedLoopAggregation aggregation(c.batch, kfb::ClosedLoopOptions(), oneRound());
  const auto result = aggregation.run(c.linear, c.stage, c.rest_data, c.pool);
  ASSERT_EQ(result.rounds.size(), 1u);
  const kfb::AggregationRound& round = result.rounds[0];
  ASSERT_FALSE(round.picks.empty());
  ASSERT_EQ(round.solves.size(), round.picks.size());
  EXPECT_EQ(result.first_new_id, 2);
  EXPECT_EQ(result.data.size(), c.rest_data.size() + round.samples_added);
  EXPECT_EQ(result.surrogate.numStages(), 2);

  const kfb::OpenLoopSolver solver(c.ocp, c.solver);
  for (std::size_t j = 0; j < round.picks.size(); ++j) {
    ASSERT_TRUE(round.solves[j].converged) << round.solves[j].message;
    const long long id = result.first_new_id + static_cast<long long>(j);
    Eigen::Index first = -1;
    for (Eigen::Index i = 0; i < result.data.size(); ++i)
      if (result.data.trajectory[std::size_t(i)] == id && result.data.time(i) == 0) first = i;
    ASSERT_GE(first, 0) << "trajectory " << id << " missing";
    EXPECT_TRUE(result.data.x.row(first).transpose() == round.picks[j].state);
    const Eigen::VectorXd& x0 = round.picks[j].state;
    const auto direct = solver.solve(x0, {kfb::gstStartShorthand(c.model).atRest(x0)});
    ASSERT_TRUE(direct.converged()) << direct.message;
    EXPECT_NEAR(direct.cost, round.solves[j].cost, 1e-9 * direct.cost);
    EXPECT_LE((result.data.y.row(first).transpose() - direct.p.col(0)).norm(),
              1e-6 * direct.p.col(0).norm());
  }
  // The refit saw the new trajectories: its data are the union, and it differs from the first fit.
  std::set<long long> ids(result.data.trajectory.begin(), result.data.trajectory.end());
  EXPECT_EQ(ids.size(), 2 + round.picks.size());
  kfb::MultiStageTrainer first(c.linear);
  first.addStage(c.stage, c.rest_data.x, c.rest_data.y, c.rest_data.trajectory);
  const Eigen::VectorXd& x = round.picks[0].state;
  EXPECT_GT((result.surrogate.evaluate(x) - first.surrogate().evaluate(x)).norm(), 0);
}

// Pool-cost selection against its definition, recomputed here: every γ of the grid fitted on
// all the data, its law simulated from each scored start (the validation starts, or else the
// pool's), the γ of the fewest loops that miss the target, then of the smallest mean log J,
// kept; the round's picks are those of the kept law's pool loops, and the refit chooses again on
// the union. With ridges and noise references, the candidates are the triples (γ, λ, y_ref),
// γ-major, y_ref fastest.
void expectPoolCostSelection(const std::vector<Eigen::VectorXd>& validation,
                             const std::vector<double>& ridges = {},
                             const std::vector<double>& noise_references = {}) {
  const SmallCase& c = smallCase();
  kfb::AggregationOptions options = oneRound();
  options.gamma_selection = kfb::GammaSelection::kPoolCost;
  options.regularization_grid = ridges;
  options.noise_reference_grid = noise_references;
  kfb::StageSpecTpl<double> stage = c.stage;
  stage.gamma_grid = {0.03, 0.3};
  struct Candidate {
    double gamma, lambda, y_ref;
  };
  std::vector<Candidate> grid;
  for (double gamma : stage.gamma_grid)
    for (double lambda : ridges.empty() ? std::vector<double>{0.0} : ridges)
      for (double y_ref : noise_references.empty() ? std::vector<double>{0.0} : noise_references)
        grid.push_back({gamma, lambda, y_ref});
  const kfb::ClosedLoopAggregation aggregation(c.batch, kfb::ClosedLoopOptions(), options);
  const auto result = aggregation.run(c.linear, stage, c.rest_data, c.pool, {}, {}, validation);
  const std::vector<Eigen::VectorXd>& scored = validation.empty() ? c.pool : validation;
  ASSERT_EQ(result.rounds.size(), 1u);
  ASSERT_EQ(result.gamma_candidates.size(), 2u);  // the first fit and the refit
  ASSERT_EQ(result.selected_gammas.size(), 2u);
  EXPECT_EQ(result.surrogate.stages().back().kernel().gamma(), result.selected_gammas[1]);

  // Fit and simulate by hand: the trainer at a fixed γ and one simulator per loop.
  struct ByHand {
    kfb::MultiStageSurrogate surrogate;
    long missed = 0;
    double mean_log_cost = 0;
  };
  const auto byHand = [&](const kfb::SampleSet& data, const Candidate& candidate) {
    kfb::StageSpecTpl<double> spec = c.stage;
    spec.gamma = candidate.gamma;
    spec.vkoga.regularization = candidate.lambda;
    spec.vkoga.noise_reference = candidate.y_ref;
    kfb::MultiStageTrainer trainer(c.linear);
    trainer.addStage(spec, data.x, data.y, data.trajectory);
    ByHand out{trainer.surrogate()};
    const kfb::SurrogateFeedbackLaw law(out.surrogate, c.ocp);
    for (const auto& x0 : scored) {
      const auto loop = kfb::ClosedLoopSimulator(c.ocp, kfb::ClosedLoopOptions())
                            .simulate(law, Eigen::MatrixXd(x0));
      out.missed += loop.x.col(loop.x.cols() - 1).norm() > options.target_ratio * x0.norm();
      out.mean_log_cost += std::log(loop.cost) / double(scored.size());
    }
    return out;
  };
  const std::vector<const kfb::SampleSet*> fit_data = {&c.rest_data, &result.data};
  for (std::size_t fit = 0; fit < 2; ++fit) {
    const auto& candidates = result.gamma_candidates[fit];
    ASSERT_EQ(candidates.size(), grid.size());
    std::vector<ByHand> by_hand;
    std::size_t best = 0;
    for (std::size_t k = 0; k < grid.size(); ++k) {
      by_hand.push_back(byHand(*fit_data[fit], grid[k]));
      EXPECT_EQ(candidates[k].gamma, grid[k].gamma);
      EXPECT_EQ(candidates[k].regularization, grid[k].lambda);
      EXPECT_EQ(candidates[k].noise_reference, grid[k].y_ref);
      EXPECT_EQ(candidates[k].failed_loops, 0);
      EXPECT_EQ(candidates[k].missed_target, by_hand[k].missed);
      EXPECT_NEAR(candidates[k].mean_log_cost, by_hand[k].mean_log_cost,
                  1e-9 * std::abs(by_hand[k].mean_log_cost))
          << "fit " << fit << ", candidate " << k;
      if (k > 0) EXPECT_NE(by_hand[k].mean_log_cost, by_hand[k - 1].mean_log_cost);  // a choice
      if (by_hand[k].missed < by_hand[best].missed ||
          (by_hand[k].missed == by_hand[best].missed &&
           by_hand[k].mean_log_cost < by_hand[best].mean_log_cost))
        best = k;
    }
    EXPECT_EQ(result.selected_gammas[fit], grid[best].gamma) << "fit " << fit;
    EXPECT_EQ(result.selected_regularizations[fit], grid[best].lambda) << "fit " << fit;
    EXPECT_EQ(result.selected_noise_references[fit], grid[best].y_ref) << "fit " << fit;
  }
  const auto selected = [&](std::size_t fit) {
    return Candidate{result.selected_gammas[fit], result.selected_regularizations[fit],
                     result.selected_noise_references[fit]};
  };
  // The round picked from the first kept law's loops, exactly what select() picks from it.
  kfb::AggregationRound round;
  const auto picks = aggregation.select(byHand(c.rest_data, selected(0)).surrogate, c.pool, round);
  ASSERT_EQ(picks.size(), result.rounds[0].picks.size());
  for (std::size_t j = 0; j < picks.size(); ++j) {
    EXPECT_EQ(picks[j].loop, result.rounds[0].picks[j].loop);
    EXPECT_EQ(picks[j].time, result.rounds[0].picks[j].time);
  }
  // And the final surrogate is the fit at the kept γ on the union of the data.
  const auto last = byHand(result.data, selected(1)).surrogate;
  for (const auto& x0 : c.pool)
    EXPECT_LE((result.surrogate.evaluate(x0) - last.evaluate(x0)).norm(),
              1e-12 * last.evaluate(x0).norm());
}

TEST(ClosedLoopAggregation, PoolCostKeepsTheGammaWhosePoolLoopsCostLeast) {
  expectPoolCostSelection({});
}

TEST(ClosedLoopAggregation, PoolCostWithValidationStartsScoresTheLawsOnThem) {
  const SmallCase& c = smallCase();
  // Two held-out starts: moving down onto the ball from the other side, and at rest.
  expectPoolCostSelection({c.model.startState(6.5, 4.5, 1, -8), c.model.startState(10, 2, 0, 0)});
}

TEST(ClosedLoopAggregation, PoolCostOverAGridOfRidgesKeepsTheBestPair) {
  expectPoolCostSelection({}, {0.0, 1.0});
  // A ridge grid needs a closed-loop selection, and ridges ≥ 0.
  const SmallCase& c = smallCase();
  kfb::AggregationOptions bad = oneRound();
  bad.regularization_grid = {1.0};
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), bad); },
      {"regularization_grid", "cross_validation"}));
  bad.gamma_selection = kfb::GammaSelection::kPoolCost;
  bad.regularization_grid = {1.0, -0.5};
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), bad); },
      {"regularization_grid", "-0.5"}));
}

TEST(ClosedLoopAggregation, PoolCostOverAGridOfNoiseReferencesKeepsTheBestTriple) {
  // References below the stage's larger targets ‖y − s₁(x)‖ (the rest data's median and a tenth
  // of it), so that each gives some samples more noise than the others and the fits differ.
  const SmallCase& c = smallCase();
  std::vector<double> sizes;
  for (Eigen::Index i = 0; i < c.rest_data.size(); ++i)
    sizes.push_back(
        (c.rest_data.y.row(i).transpose() - c.linear.evaluate(c.rest_data.x.row(i).transpose()))
            .norm());
  std::nth_element(sizes.begin(), sizes.begin() + sizes.size() / 2, sizes.end());
  const double median = sizes[sizes.size() / 2];
  expectPoolCostSelection({}, {1e-3}, {0.0, 0.1 * median, median});
  kfb::AggregationOptions bad = oneRound();
  bad.noise_reference_grid = {1.0};
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), bad); },
      {"noise_reference_grid", "cross_validation"}));
  bad.gamma_selection = kfb::GammaSelection::kPoolCost;
  bad.noise_reference_grid = {30.0, std::nan("")};
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), bad); },
      {"noise_reference_grid", "nan"}));
}

// Validation success against its definition: the validation starts' optima are direct solves,
// each γ's law is judged on them by kfb coverage's verdict, and the γ of the most successes
// (ties: the smaller mean log J/J*) is kept at both fits.
TEST(ClosedLoopAggregation, ValidationSuccessKeepsTheGammaOfTheMostSuccesses) {
  const SmallCase& c = smallCase();
  kfb::AggregationOptions options = oneRound();
  options.gamma_selection = kfb::GammaSelection::kValidationSuccess;
  options.verdict = {1e-2, 4e-3, 1.05};
  kfb::StageSpecTpl<double> stage = c.stage;
  stage.gamma_grid = {0.03, 0.3};
  const std::vector<Eigen::VectorXd> validation = {c.model.startState(6.5, 4.5, 1, -8),
                                                   c.model.startState(10, 2, 0, 0),
                                                   c.model.startState(4, 5, 3, -3)};
  const kfb::ClosedLoopAggregation aggregation(c.batch, kfb::ClosedLoopOptions(), options);
  const auto result = aggregation.run(c.linear, stage, c.rest_data, c.pool, {}, {}, validation);
  ASSERT_EQ(result.validation_optima.size(), validation.size());
  const kfb::OpenLoopSolver solver(c.ocp, c.solver);
  std::vector<kfb::OpenLoopResult> optima;
  for (std::size_t i = 0; i < validation.size(); ++i) {
    optima.push_back(
        solver.solve(validation[i], {kfb::gstStartShorthand(c.model).atRest(validation[i])}));
    ASSERT_TRUE(optima.back().converged()) << optima.back().message;
    ASSERT_TRUE(result.validation_optima[i].converged);
    EXPECT_NEAR(result.validation_optima[i].cost, optima[i].cost, 1e-9 * optima[i].cost);
  }
  // The validation solves are held out: the data are the rest data and the round's solves.
  EXPECT_EQ(result.data.size(), c.rest_data.size() + result.rounds[0].samples_added);

  const std::vector<const kfb::SampleSet*> fit_data = {&c.rest_data, &result.data};
  ASSERT_EQ(result.gamma_candidates.size(), 2u);
  for (std::size_t fit = 0; fit < 2; ++fit) {
    std::vector<long> successes;
    std::vector<double> log_ratio;
    for (std::size_t k = 0; k < 2; ++k) {
      kfb::StageSpecTpl<double> spec = c.stage;
      spec.gamma = stage.gamma_grid[k];
      kfb::MultiStageTrainer trainer(c.linear);
      trainer.addStage(spec, fit_data[fit]->x, fit_data[fit]->y, fit_data[fit]->trajectory);
      const kfb::SurrogateFeedbackLaw law(trainer.surrogate(), c.ocp);
      successes.push_back(0);
      log_ratio.push_back(0);
      for (std::size_t i = 0; i < validation.size(); ++i) {
        const auto loop = kfb::ClosedLoopSimulator(c.ocp, kfb::ClosedLoopOptions())
                              .simulate(law, Eigen::MatrixXd(validation[i]));
        const auto verdict = kfb::judgeClosedLoop(validation[i], loop.x.col(loop.x.cols() - 1),
                                                  loop.max_penetration, optima[i].max_penetration,
                                                  loop.cost, optima[i].cost, options.verdict);
        successes.back() += verdict.success() ? 1 : 0;
        log_ratio.back() += std::log(verdict.cost_ratio) / double(validation.size());
      }
      const kfb::GammaCandidate& candidate = result.gamma_candidates[fit][k];
      EXPECT_EQ(candidate.judged, 3);
      EXPECT_EQ(candidate.successes, successes[k]) << "fit " << fit << " gamma " << spec.gamma;
      EXPECT_NEAR(candidate.mean_log_cost_ratio, log_ratio[k],
                  1e-12 + 1e-9 * std::abs(log_ratio[k]));
    }
    const bool second =
        successes[1] != successes[0] ? successes[1] > successes[0] : log_ratio[1] < log_ratio[0];
    EXPECT_EQ(result.selected_gammas[fit], stage.gamma_grid[second ? 1 : 0]) << "fit " << fit;
  }
  // Without validation starts it refuses to run, naming what is missing.
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { aggregation.run(c.linear, stage, c.rest_data, c.pool); },
      {"validation_success", "validation starts"}));
}

// keep_best_fit returns the fit whose kept law succeeded from the most validation starts (ties:
// the smaller mean log J/J*, then the earlier), fitted on the data it had: the same fit again
// from that data prefix.
TEST(ClosedLoopAggregation, KeepBestFitReturnsTheBestValidatedFitWithItsData) {
  const SmallCase& c = smallCase();
  kfb::AggregationOptions options = oneRound();
  options.rounds = 2;
  options.gamma_selection = kfb::GammaSelection::kValidationSuccess;
  options.keep_best_fit = true;
  options.verdict = {1e-2, 4e-3, 1.05};
  kfb::StageSpecTpl<double> stage = c.stage;
  stage.gamma_grid = {0.03, 0.3};
  // The training starts themselves: a case where the refit after round 1 validates best (2 of 2
  // against 1 of 2 for the others), so the data must be cut back to that fit's.
  const std::vector<Eigen::VectorXd> validation = {c.model.startState(8, 4, 0, 0),
                                                   c.model.startState(9, 0, 0, 0)};
  const kfb::ClosedLoopAggregation aggregation(c.batch, kfb::ClosedLoopOptions(), options);
  const auto result = aggregation.run(c.linear, stage, c.rest_data, c.pool, {}, {}, validation);
  const std::size_t fits = result.gamma_candidates.size();
  ASSERT_GE(fits, 2u);
  int best = -1;
  long best_successes = -1;
  double best_log_ratio = HUGE_VAL;
  for (std::size_t f = 0; f < fits; ++f)
    for (const auto& candidate : result.gamma_candidates[f])
      if (candidate.gamma == result.selected_gammas[f] &&
          (candidate.successes > best_successes ||
           (candidate.successes == best_successes &&
            candidate.mean_log_cost_ratio < best_log_ratio))) {
        best = static_cast<int>(f);
        best_successes = candidate.successes;
        best_log_ratio = candidate.mean_log_cost_ratio;
      }
  EXPECT_EQ(result.kept_fit, best);
  EXPECT_LT(result.kept_fit, static_cast<int>(fits) - 1);  // an earlier fit, as the case is meant
  Eigen::Index samples = c.rest_data.size();
  for (int r = 0; r < best; ++r) samples += result.rounds[std::size_t(r)].samples_added;
  ASSERT_EQ(result.data.size(), samples);
  kfb::StageSpecTpl<double> spec = c.stage;
  spec.gamma = result.selected_gammas[std::size_t(best)];
  kfb::MultiStageTrainer trainer(c.linear);
  trainer.addStage(spec, result.data.x, result.data.y, result.data.trajectory);
  for (const auto& x0 : validation)
    EXPECT_LE((result.surrogate.evaluate(x0) - trainer.surrogate().evaluate(x0)).norm(),
              1e-12 * trainer.surrogate().evaluate(x0).norm());
  // Only with a validation selection.
  kfb::AggregationOptions bad = options;
  bad.gamma_selection = kfb::GammaSelection::kPoolCost;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), bad); },
      {"keep_best_fit", "validation_success"}));
}

// initial_data_noise σ⁰: every fit gives the input data the noise level σ⁰ and the rounds'
// solves 1 — refitted here by hand with those levels on the result's data, the same surrogate;
// and another surrogate than with σ⁰ = 1 (the levels matter).
TEST(ClosedLoopAggregation, InitialDataNoiseGivesTheInputDataTheirOwnLevel) {
  const SmallCase& c = smallCase();
  kfb::AggregationOptions options = oneRound();
  kfb::StageSpecTpl<double> stage = c.stage;
  stage.vkoga.regularization = 1;
  const auto run = [&](double initial_data_noise) {
    options.initial_data_noise = initial_data_noise;
    return kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), options)
        .run(c.linear, stage, c.rest_data, c.pool);
  };
  const auto result = run(0.1), alike = run(1);
  ASSERT_EQ(result.rounds.size(), 1u);
  ASSERT_GT(result.rounds[0].samples_added, 0);
  kfb::StageSpecTpl<double> spec = stage;
  spec.vkoga.noise_levels = Eigen::VectorXd::Ones(result.data.size());
  spec.vkoga.noise_levels.head(c.rest_data.size()).setConstant(0.1);
  kfb::MultiStageTrainer trainer(c.linear);
  trainer.addStage(spec, result.data.x, result.data.y, result.data.trajectory);
  const Eigen::MatrixXd& expected = trainer.surrogate().stages().back().coefficients();
  EXPECT_EIGEN_NEAR(result.surrogate.stages().back().coefficients(), expected,
                    1e-9 * expected.cwiseAbs().maxCoeff());
  const auto& other = alike.surrogate.stages().back().coefficients();
  EXPECT_TRUE(other.rows() != expected.rows() ||
              (other - expected).cwiseAbs().maxCoeff() > 0.1 * expected.cwiseAbs().maxCoeff());
}

// refit_with_validation: the kept fit's (γ, λ, y_ref) fitted once more with the validation
// optima's samples appended — the same samples as the batch gives from those starts, and the
// same surrogate as the trainer gives on the result's data.
TEST(ClosedLoopAggregation, RefitWithValidationAddsTheValidationOptimaToTheKeptFit) {
  const SmallCase& c = smallCase();
  kfb::AggregationOptions options = oneRound();
  options.gamma_selection = kfb::GammaSelection::kValidationSuccess;
  options.refit_with_validation = true;
  options.regularization_grid = {0.1, 1};
  kfb::StageSpecTpl<double> stage = c.stage;
  stage.gamma_grid = {0.03, 0.3};
  const std::vector<Eigen::VectorXd> validation = {c.model.startState(8.5, 3, -1, -6),
                                                   c.model.startState(9, 1, 1, 2)};
  const auto result = kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), options)
                          .run(c.linear, stage, c.rest_data, c.pool, {}, {}, validation);
  const kfb::SampleSet expected = c.batch.runStates(validation).samples;
  ASSERT_GT(expected.size(), 0);
  ASSERT_EQ(result.validation_samples_added, expected.size());
  const Eigen::Index first = result.data.size() - expected.size();
  EXPECT_TRUE(result.data.x.bottomRows(expected.size()) == expected.x);
  EXPECT_TRUE(result.data.y.bottomRows(expected.size()) == expected.y);
  const long long last_round_id =
      *std::max_element(result.data.trajectory.begin(), result.data.trajectory.begin() + first);
  EXPECT_GT(result.data.trajectory[std::size_t(first)], last_round_id);
  kfb::StageSpecTpl<double> spec = c.stage;
  const std::size_t kept = std::size_t(result.kept_fit);
  spec.gamma = result.selected_gammas[kept];
  spec.vkoga.regularization = result.selected_regularizations[kept];
  kfb::MultiStageTrainer trainer(c.linear);
  trainer.addStage(spec, result.data.x, result.data.y, result.data.trajectory);
  const Eigen::MatrixXd& coefficients = trainer.surrogate().stages().back().coefficients();
  EXPECT_EIGEN_NEAR(result.surrogate.stages().back().coefficients(), coefficients,
                    1e-9 * coefficients.cwiseAbs().maxCoeff());
  EXPECT_EQ(result.surrogate.stages().back().numCenters(),
            trainer.surrogate().stages().back().numCenters());
  options.gamma_selection = kfb::GammaSelection::kPoolCost;
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), options); },
      {"refit_with_validation", "validation_success"}));
}

TEST(GammaSelection, NamesRoundTripAndUnknownOnesAreRefused) {
  for (auto s : {kfb::GammaSelection::kCrossValidation, kfb::GammaSelection::kPoolCost,
                 kfb::GammaSelection::kValidationSuccess})
    EXPECT_EQ(kfb::gammaSelectionFromString(kfb::toString(s)), s);
  EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
      [] { kfb::gammaSelectionFromString("cv"); }, {"gamma_selection", "cv", "pool_cost"}));
}

TEST(ClosedLoopAggregation, RefusesBadOptionsNamingThem) {
  const SmallCase& c = smallCase();
  auto with = [](auto change) {
    kfb::AggregationOptions o;
    change(o);
    return o;
  };
  const std::vector<std::pair<kfb::AggregationOptions, const char*>> bad = {
      {with([](auto& o) { o.rounds = -1; }), "rounds"},
      {with([](auto& o) { o.relative_power = 1.5; }), "relative_power"},
      {with([](auto& o) { o.states_per_loop = 0; }), "states_per_loop"},
      {with([](auto& o) { o.max_solves_per_round = 0; }), "max_solves_per_round"},
      {with([](auto& o) { o.candidate_step = 0.015; }), "candidate_step"},
      {with([](auto& o) { o.target_ratio = std::nan(""); }), "target_ratio"},
      {with([](auto& o) { o.pick_spacing = -1; }), "pick_spacing"},
      {with([](auto& o) { o.approach_time = -1; }), "approach_time"},
      {with([](auto& o) { o.max_constraint = HUGE_VAL; }), "max_constraint"},
      {with([](auto& o) { o.initial_data_noise = 0; }), "initial_data_noise"}};
  for (const auto& option : bad)  // C++17 lambdas cannot capture structured bindings
    EXPECT_TRUE(kfb_test::throwsWith<kfb::InvalidArgument>(
        [&] { kfb::ClosedLoopAggregation(c.batch, kfb::ClosedLoopOptions(), option.first); },
        {option.second}))
        << option.second;
  const kfb::ClosedLoopAggregation aggregation(c.batch, kfb::ClosedLoopOptions(), oneRound());
  EXPECT_THROW(aggregation.run(c.linear, c.stage, kfb::SampleSet::empty(36, 36), c.pool),
               kfb::InvalidArgument);
  EXPECT_THROW(aggregation.run(kfb::MultiStageSurrogate(3, 3), c.stage, c.rest_data, c.pool),
               kfb::InvalidArgument);
  EXPECT_THROW(aggregation.run(c.linear, c.stage, c.rest_data, {Eigen::VectorXd::Zero(3)}),
               kfb::InvalidArgument);
}

// The largest relative power near the ball: 0 on loops through centres, P/√k of the one state
// near the ball otherwise, NaN for a loop that never comes near.
TEST(RelativePowerAlongLoop, IsTheLargestOverTheStatesNearTheBall) {
  const SmallCase& c = smallCase();
  const double near = -5.0 / c.ocp.penalty().beta();
  const Eigen::VectorXd far = c.model.startState(3, 5, 0, 0);
  ASSERT_LT(c.ocp.maxConstraint(far), near);
  // The body's lower-left node 1.86 from the ball's centre (radius 2).
  const Eigen::VectorXd at_ball = c.model.startState(6.1, 0.0, -4, -1);
  ASSERT_GE(c.ocp.maxConstraint(at_ball), near);
  const kfb::PowerFunction power(kfb::KernelTpl<double>::linearGaussian(0.1),
                                 Eigen::MatrixXd(at_ball.transpose()));
  Eigen::MatrixXd loop(36, 2);
  loop << far, at_ball;
  EXPECT_NEAR(kfb::maxRelativePowerNearObstacle(power, c.ocp, loop), 0, 1e-6);
  const Eigen::VectorXd moved = c.model.startState(6.1, 0.0, -6, -1);
  ASSERT_GE(c.ocp.maxConstraint(moved), near);
  loop << far, moved;
  EXPECT_DOUBLE_EQ(kfb::maxRelativePowerNearObstacle(power, c.ocp, loop), power.relative(moved));
  EXPECT_GT(power.relative(moved), 0.1);
  EXPECT_TRUE(std::isnan(kfb::maxRelativePowerNearObstacle(power, c.ocp, far)));
  EXPECT_THROW(kfb::maxRelativePowerNearObstacle(power, c.ocp, Eigen::MatrixXd::Zero(3, 2)),
               kfb::InvalidArgument);
}

}  // namespace
