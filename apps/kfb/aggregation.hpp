// SPDX-License-Identifier: BSD-3-Clause
// The pipeline's closed-loop-driven aggregation of the obstacle stage (pipeline.aggregation):
// its pool, the library's ClosedLoopAggregation, and its cache beside the training data.
#ifndef KFB_CLI_AGGREGATION_HPP_
#define KFB_CLI_AGGREGATION_HPP_

#include <filesystem>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "config.hpp"
#include "kfb/data/sample-set.hpp"
#include "kfb/kernels/multi-stage-trainer.hpp"
#include "kfb/training/closed-loop-aggregation.hpp"
#include "plant.hpp"
#include "progress-line.hpp"

namespace kfb::cli {

/// The pool the loops run from: the first pipeline.aggregation.pool.starts Halton points of its
/// box (after its skip) outside the obstacle, as full states.
std::vector<Eigen::VectorXd> aggregationPool(const Config& config, const Plant& plant);

/// Stage 2 fitted with aggregation on top of `base` (stage 1).
struct AggregatedStage {
  MultiStageSurrogateTpl<double> surrogate;  ///< stage 1 and the last fit of stage 2
  StageReportTpl<double> report;             ///< the last fit of stage 2
  nlohmann::json summary;     ///< cache state, rounds, solves, γ, the first fit's cross-validation
  SampleSetTpl<double> data;  ///< the obstacle samples and every round's
};

/// Empty, or why the aggregation's result is not to be trusted: a round's pool loops — those of
/// the law fitted before it — missed the target from more than half the pool. That round's
/// picks lie on failing loops and its data teach the next fit costates from inside the failure
/// (docs/coverage.md: γ chosen by cross-validation with a velocity metric collapsed this way).
std::string aggregationWarning(const std::vector<AggregationRound>& rounds);

/// Runs pipeline.aggregation.rounds rounds of fitting `stage` from the obstacle samples (the
/// config must ask for at least one), or — if `dir` holds the added samples of the same config —
/// refits it on them with the γ the run chose. The added samples and the summary are saved in
/// `dir`.
AggregatedStage aggregatedResidualStage(const Config& config,
                                        const MultiStageSurrogateTpl<double>& base,
                                        StageSpecTpl<double> stage,
                                        const SampleSetTpl<double>& obstacle,
                                        const std::filesystem::path& dir,
                                        ProgressLine& progress);

}  // namespace kfb::cli

#endif  // KFB_CLI_AGGREGATION_HPP_
