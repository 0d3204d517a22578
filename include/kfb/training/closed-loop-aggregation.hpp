// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_TRAINING_CLOSED_LOOP_AGGREGATION_HPP_
#define KFB_TRAINING_CLOSED_LOOP_AGGREGATION_HPP_

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/sample-set.hpp"
#include "kfb/feedback/closed-loop-verdict.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/kernels/multi-stage-surrogate.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/training/full-order-plant.hpp"
#include "kfb/training/fwd.hpp"

namespace kfb {

/// \brief How an aggregation's fits choose the stage's γ among the stage's `gamma_grid`.
enum class GammaSelection {
  /// The trainer's trajectory-fold cross-validation, at the first fit (and at every refit with
  /// AggregationOptions::reselect_gamma).
  kCrossValidation,
  /// At every fit: the stage is fitted on all the data with each γ, each law is simulated from
  /// the pool, and the γ whose law had the fewest loops that failed (CVODE gave up) or missed
  /// the target, then the smallest mean of log J over the pool, is kept. J ≥ v(x0) along any
  /// loop, with equality for the optimal law, so the criterion ranks laws by what they do in
  /// closed loop — which the cross-validated costate error does not see (docs/coverage.md). The
  /// count comes first because a law that stalls short of the target can cost less over the
  /// horizon than one that regulates. The laws are scored on run()'s validation starts, or on
  /// the pool if there are none — then the winner's loops are the next round's candidates (no
  /// loop is simulated twice), but after a round the pool is no longer held out: its loops'
  /// states are in the data, which favours narrow kernels (docs/coverage.md).
  kPoolCost,
  /// At every fit, as kPoolCost, but each law is judged on run()'s validation starts (required)
  /// against their optimal open loops — solved once, by the batch, and never added to the data:
  /// the γ with the most successes by AggregationOptions::verdict (kfb coverage's rule: the
  /// target reached, no deeper into the obstacle than the optimum, J ≤ cost_factor·J*) is kept,
  /// then the one of the smallest mean log(J/J*). Starts whose optimum did not converge are not
  /// judged.
  kValidationSuccess,
};
std::string toString(GammaSelection selection);
/// \throws InvalidArgument for a name other than "cross_validation", "pool_cost" or
/// "validation_success" (the message lists them).
GammaSelection gammaSelectionFromString(const std::string& name);

/// \brief Settings of closed-loop-driven aggregation (docs/coverage.md, "Aggregation").
struct AggregationOptions {
  /// Rounds of simulate → select → solve → refit (≥ 0; 0: the stage is fitted once).
  int rounds = 2;
  /// Candidate states are the loop's states every `candidate_step` (a multiple of the
  /// simulation's output step, > 0) from t = 0 up to `candidate_until` (≥ 0). Fine enough to
  /// catch a fast loop as it reaches the obstacle rather than deep inside it (0.25 at a speed of
  /// 10 would step 2.5 into a ball of radius 2).
  double candidate_step = 0.05;
  double candidate_until = 1.5;
  /// A candidate is selected where the refitted stage's relative power P(x)/√k(x, x) is at least
  /// this (in [0, 1]) — the data do not reach it — and the loop needs the stage there: it is
  /// approaching the obstacle (within `approach_time` ≥ 0 of a state where β·max C ≥
  /// −near_obstacle_level, i.e. the penalty e^{βC} is felt) or lies on a loop that misses the
  /// target (‖x(T)‖ > target_ratio·‖x0‖).
  double relative_power = 0.3;
  double near_obstacle_level = 5;
  double approach_time = 0.5;
  /// Candidates with max C above this are skipped (−∞ < value; 0: states inside the obstacle are
  /// never picked). The optimum from deep inside has a costate of size e^{βC} (β = 10, C = 2:
  /// 5e8) that would swamp every other sample of a greedy fit; the states before the loop
  /// entered are the ones where its law went wrong.
  double max_constraint = 0;
  double target_ratio = 1e-2;
  /// At most this many selected states per loop (the earliest ones: once a loop has gone wrong
  /// its later states are ones the optimal law would not visit), ≥ 1, at least `pick_spacing`
  /// (≥ 0) apart in time — neighbouring states would give nearly the same open loop.
  long states_per_loop = 2;
  double pick_spacing = 0.25;
  /// At most this many open-loop solves per round (≥ 1); when more states qualify, those of
  /// largest relative power are kept.
  long max_solves_per_round = 200;
  /// Rounds after the first keep the γ the first fit chose (false) or cross-validate it again
  /// over the stage's grid (true; slower).
  bool reselect_gamma = false;
  /// How γ is chosen (kPoolCost, kValidationSuccess: at every fit, whatever reselect_gamma says).
  GammaSelection gamma_selection = GammaSelection::kCrossValidation;
  /// The ridges λ (each ≥ 0, VkogaOptions::regularization) a closed-loop selection tries with
  /// each γ: the candidates are the pairs (γ, λ), γ-major; empty: the stage's own λ alone. On
  /// aggregated data a ridge smooths what neighbouring open loops disagree on (docs/coverage.md).
  /// Needs kPoolCost or kValidationSuccess.
  std::vector<double> regularization_grid;
  /// The noise references y_ref (each ≥ 0, VkogaOptions::noise_reference; 0: no noise model) a
  /// closed-loop selection tries with each (γ, λ): the candidates are the triples (γ, λ, y_ref),
  /// γ-major, y_ref fastest; empty: the stage's own y_ref alone. Which samples count as deep
  /// depends on the data a round has added, so y_ref is chosen like γ and λ rather than fixed
  /// (docs/coverage.md). Needs kPoolCost or kValidationSuccess.
  std::vector<double> noise_reference_grid;
  /// The base noise level σ⁰ (> 0, VkogaOptions::noise_levels) of run()'s input data, the
  /// rounds' solves having 1: below 1 the input data — the paper's grid of rest starts — keep
  /// a smaller ridge λσ⁰² and weigh more in the greedy selection than the aggregated samples,
  /// so that these do not take over the fit where the input data reach (docs/coverage.md). 1:
  /// all samples alike.
  double initial_data_noise = 1;
  /// With kValidationSuccess: return the fit (the first, or the refit after some round) whose
  /// kept law succeeded from the most validation starts (ties: the smaller mean log J/J*, then
  /// the earlier), with the data it was fitted on, rather
  /// than the last — the rounds do not improve the law monotonically (docs/coverage.md).
  bool keep_best_fit = false;
  /// With kValidationSuccess: once the rounds are done and the fit is kept, fit its (γ, λ,
  /// y_ref) once more on its data and the validation starts' optima — as a cross-validated
  /// model is refitted on all the data: the optima are solved for the selection anyway and are
  /// open loops from the moving starts the law is meant for. The refit itself is then judged on
  /// no held-out start (docs/coverage.md).
  bool refit_with_validation = false;
  /// kValidationSuccess's verdict on a validation loop (validated when that selection is used).
  ClosedLoopVerdictRuleTpl<double> verdict{1e-2, 0, 1.05};
  /// Threads of the closed-loop simulations (0: all hardware threads); the solves use the
  /// batch's threads.
  int threads = 0;

  /// \throws InvalidArgument naming the option out of range.
  void validate() const;
};

/// \brief VkogaOptions::noise_levels of a fit on `samples` rows under AggregationOptions::
/// initial_data_noise σ⁰: σ⁰ for the first `input_samples` (run()'s input data, which the
/// rounds' solves are appended to), 1 for the others; empty (all alike) for σ⁰ = 1.
Eigen::VectorXd aggregationNoiseLevels(Eigen::Index samples,
                                       Eigen::Index input_samples,
                                       double initial_data_noise);

/// \brief A state chosen to be solved: the pool start whose loop visited it, the time, and why.
struct AggregationPick {
  long loop = 0;    ///< index of the pool start
  double time = 0;  ///< time along that loop
  double relative_power = 0;
  bool approaching = false;  ///< approaching the obstacle (false: its loop missed the target)
  Eigen::VectorXd state;
};

/// \brief One γ a pool-cost or validation selection tried: its fit's closed loops from the
/// scored starts (the validation starts, or else the pool).
struct GammaCandidate {
  double gamma = 0;
  double regularization = 0;  ///< the fit's ridge λ (AggregationOptions::regularization_grid)
  /// The fit's noise reference y_ref (AggregationOptions::noise_reference_grid).
  double noise_reference = 0;
  long failed_loops = 0;   ///< loops CVODE gave up on
  long missed_target = 0;  ///< loops with ‖x(T)‖ > target_ratio·‖x0‖
  /// Mean of log J over the loops that finished (J: the loop's cost with the penalty).
  double mean_log_cost = 0;
  /// kValidationSuccess: the loops judged (their optimum converged), the successes among them,
  /// and the mean of log(J/J*) over the judged loops that finished.
  long judged = 0, successes = 0;
  double mean_log_cost_ratio = 0;
  double fit_seconds = 0, simulate_seconds = 0;
};

/// \brief What one round did.
struct AggregationRound {
  long loops = 0;                      ///< pool loops simulated
  long failed_loops = 0;               ///< loops CVODE gave up on (their starts are picked)
  long missed_target = 0;              ///< loops with ‖x(T)‖ > target_ratio·‖x0‖
  long uncovered_loops = 0;            ///< loops with at least one qualifying state
  long qualifying_states = 0;          ///< before the per-round cap
  std::vector<AggregationPick> picks;  ///< the states solved, in trajectory-id order
  std::vector<OpenLoopRecord> solves;  ///< one per pick
  long resumed_solves = 0;             ///< of them, loaded from the round's checkpoint
  long samples_added = 0;
  Eigen::Index centers = 0;  ///< of the stage refitted after this round
  /// With a closed-loop selection (kPoolCost, kValidationSuccess), fit_seconds holds every
  /// candidate's fit and loops; where the candidates are scored on the pool, the winner's loops
  /// are the next round's, whose simulate_seconds is then about 0.
  double simulate_seconds = 0, solve_seconds = 0, fit_seconds = 0;
};

/// \brief The result: the surrogate after the last round, the stage's data (the input data and
/// every round's solves), the rounds, and the reports of the first fit (with its γ
/// cross-validation, if the spec asked for one) and of the last.
struct AggregationResult {
  AggregationResult(MultiStageSurrogateTpl<double> surrogate_, StageReportTpl<double> first_fit_)
      : surrogate(std::move(surrogate_)), first_fit(first_fit_), last_fit(std::move(first_fit_)) {}
  MultiStageSurrogateTpl<double> surrogate;
  SampleSetTpl<double> data;
  std::vector<AggregationRound> rounds;  ///< rounds that ran (fewer if the pool was covered)
  StageReportTpl<double> first_fit, last_fit;
  /// With a closed-loop selection (kPoolCost, kValidationSuccess): the candidates of every fit
  /// (the first, then the refit after each round) in grid order, and the γ, λ and y_ref kept of
  /// each; empty with kCrossValidation.
  std::vector<std::vector<GammaCandidate>> gamma_candidates;
  std::vector<double> selected_gammas, selected_regularizations, selected_noise_references;
  /// The fit the surrogate is (0: the first, r: the refit after round r): the last, unless
  /// AggregationOptions::keep_best_fit kept an earlier one — then `data` and `last_fit` are
  /// that fit's too, and the later rounds are still reported.
  int kept_fit = 0;
  /// With GammaSelection::kValidationSuccess: the validation starts' optimal open loops.
  std::vector<OpenLoopRecord> validation_optima;
  /// With AggregationOptions::refit_with_validation: the samples of those optima appended to
  /// `data` (its last rows, trajectory ids after the rounds') and in the surrogate's fit.
  Eigen::Index validation_samples_added = 0;
  /// The trajectory ids of the solves start at the largest input id + 1, in round order.
  long long first_new_id = 0;
};

/// \brief Closed-loop-driven aggregation (DAgger, IVP-enhanced sampling; docs/coverage.md): the
/// surrogate's last stage is fitted, its feedback law is simulated from a pool of starts, the
/// states where the loop needs the stage but its data do not reach (large power function, near
/// the obstacle or on a loop that misses the target) are solved as open-loop starts — inside the
/// obstacle too, if the batch's solver allows it — their samples are added, the stage is
/// refitted, and so on for a number of rounds or until no pool loop has such a state.
///
/// Deterministic: the pool, the selection and the batch are; the simulations and solves run on
/// threads but are assembled in order.
///
/// \code
/// ClosedLoopAggregation aggregation(batch, ClosedLoopOptions(), options);
/// AggregationResult r = aggregation.run(stage1_surrogate, stage2_spec, obstacle_samples, pool);
/// \endcode
class ClosedLoopAggregation {
 public:
  /// Called with what is being done ("round 1: closed loops"), steps done and total.
  using Progress =
      std::function<void(const std::string& activity, Eigen::Index done, Eigen::Index total)>;
  /// The checkpoint of round `round`'s solves from `states` (its picks; round 0: the validation
  /// starts' optima of GammaSelection::kValidationSuccess), or null for none: how
  /// an interrupted aggregation resumes — the rounds before are refitted from their saved solves
  /// (every step is deterministic, so the picks come out the same) and nothing is solved twice.
  using RoundCheckpoint = std::function<std::unique_ptr<OpenLoopCheckpoint>(
      int round, const std::vector<Eigen::VectorXd>& states)>;

  /// \param[in] batch the open-loop solves (its problem is the plant the loops run on)
  /// \param[in] simulation the closed loops' settings (their horizon, tolerances, output grid)
  /// \param[in] options the rounds and the selection rule
  /// \param[in] plant if the batch's problem is a reduced model: the full-order plant its loops
  /// run on (null: they run on the batch's problem). Picks and pool starts stay reduced states.
  /// \throws InvalidArgument for bad options, a candidate step that is not a multiple of the
  /// output step, or a plant whose maps do not fit the problem
  ClosedLoopAggregation(OpenLoopBatch batch,
                        ClosedLoopOptions simulation,
                        AggregationOptions options = AggregationOptions(),
                        std::shared_ptr<const FullOrderPlant> plant = nullptr);

  /// \param[in] base the stages kept as they are (e.g. the linear stage)
  /// \param[in] stage how the last stage is fitted on top of `base` (its γ grid is used by the
  /// first fit only, unless options.reselect_gamma or a closed-loop selection (kPoolCost,
  /// kValidationSuccess) is asked for; these with an empty grid use `stage.gamma`)
  /// \param[in] data the last stage's initial samples (non-empty)
  /// \param[in] pool the starts the loops run from (full states)
  /// \param[in] progress optional
  /// \param[in] checkpoint optional, the checkpoint of each round's solves
  /// \param[in] validation the held-out starts a closed-loop selection scores the laws on (full
  /// states); kPoolCost without them scores on the pool, kValidationSuccess needs them
  /// \throws InvalidArgument for kValidationSuccess without validation starts
  /// \throws Interrupted if a round's checkpoint asked to stop
  AggregationResult run(const MultiStageSurrogateTpl<double>& base,
                        const StageSpecTpl<double>& stage,
                        SampleSetTpl<double> data,
                        const std::vector<Eigen::VectorXd>& pool,
                        const Progress& progress = {},
                        const RoundCheckpoint& checkpoint = {},
                        const std::vector<Eigen::VectorXd>& validation = {}) const;

  /// \brief One round's selection (no solve): simulates the law of `surrogate` from every pool
  /// start and returns the qualifying states, capped and in trajectory-id order; `round` gets the
  /// loop counts. The relative power is that of the surrogate's last stage.
  std::vector<AggregationPick> select(const MultiStageSurrogateTpl<double>& surrogate,
                                      const std::vector<Eigen::VectorXd>& pool,
                                      AggregationRound& round,
                                      const Progress& progress = {}) const;

  const AggregationOptions& options() const { return options_; }

 private:
  struct PoolLoops;
  struct SelectedFit;
  PoolLoops simulate(const MultiStageSurrogateTpl<double>& surrogate,
                     const std::vector<Eigen::VectorXd>& pool,
                     const Progress& progress) const;
  std::vector<AggregationPick> picksOf(PoolLoops loops, AggregationRound& round) const;
  SelectedFit fitByClosedLoops(const MultiStageSurrogateTpl<double>& base,
                               const StageSpecTpl<double>& stage,
                               const SampleSetTpl<double>& data,
                               const std::vector<Eigen::VectorXd>& pool,
                               const std::vector<Eigen::VectorXd>& validation,
                               const std::vector<OpenLoopRecord>& optima,
                               const Progress& progress) const;
  OpenLoopBatchResult solveValidation(const std::vector<Eigen::VectorXd>& validation,
                                      const Progress& progress,
                                      const RoundCheckpoint& checkpoint) const;
  // The candidate `spec` (its γ and λ) scored by its law's loops from `starts`.
  GammaCandidate score(const StageSpecTpl<double>& spec,
                       const PoolLoops& loops,
                       const std::vector<Eigen::VectorXd>& starts,
                       const std::vector<OpenLoopRecord>& optima) const;

  OpenLoopBatch batch_;
  ClosedLoopOptions simulation_;
  AggregationOptions options_;
  std::shared_ptr<const FullOrderPlant> plant_;
  Eigen::Index candidate_stride_ = 1;
};

}  // namespace kfb

#endif  // KFB_TRAINING_CLOSED_LOOP_AGGREGATION_HPP_
