// SPDX-License-Identifier: BSD-3-Clause
#include "robustness.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <memory>
#include <mutex>
#include <sstream>

#include "commands.hpp"
#include "config.hpp"
#include "gnuplot.hpp"
#include "judged-closed-loop.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/closed-loop.hpp"
#include "kfb/feedback/force-pulses.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/measurement-noise.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/ocp/lqr.hpp"
#include "kfb/parallel-for.hpp"
#include "pipeline.hpp"
#include "plant.hpp"
#include "progress-line.hpp"
#include "replanning.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

// A plant the closed loop runs on; the laws always know only the nominal one. Under a reduction
// its `ocp` is its own reduced model (for its open-loop optimum) and the loops run on its full
// model (closedLoopOcp()), with the nominal reduction's projection in the law.
struct PlantVariant {
  std::string name;
  Plant plant;
};

struct Scenario {
  std::string name, description;
  std::size_t plant;  // index into the plants
  bool pulses, noise;
};

// The nominal plant, and for the GST model the mismatched ones (Young's modulus, both masses),
// reduced as the nominal one is.
std::vector<PlantVariant> makePlants(const Config& config) {
  std::vector<PlantVariant> plants;
  plants.push_back({"nominal", loadPlant(config)});
  if (!plants.front().plant.isGst()) return plants;
  const double m = config.robustness.mismatch;
  auto add = [&](std::string name, const GstParametersTpl<double>& p) {
    Config mismatched = config;
    mismatched.gst = p;
    plants.push_back({std::move(name), loadPlant(mismatched)});
  };
  for (double factor : {1 - m, 1 + m}) {
    GstParametersTpl<double> young = config.gst;
    young.material.young *= factor;
    add("young x" + json(factor).dump(), young);
  }
  for (double factor : {1 - m, 1 + m}) {
    GstParametersTpl<double> mass = config.gst;
    mass.material.density *= factor;
    mass.gripper.mass *= factor;
    add("masses x" + json(factor).dump(), mass);
  }
  return plants;
}

std::vector<Scenario> makeScenarios(const std::vector<PlantVariant>& plants, bool pulses) {
  std::vector<Scenario> s = {
      {"nominal", "the plant the surrogate was trained on", 0, false, false}};
  if (pulses) s.push_back({"pulses", "force pulses on the gripper", 0, true, false});
  for (std::size_t k = 1; k < plants.size(); ++k)
    s.push_back({plants[k].name, "plant with " + plants[k].name, k, false, false});
  s.push_back({"noise", "state-measurement noise", 0, false, true});
  return s;
}

// What the config asks for that the plant cannot have, e.g. force pulses of two components on a
// plant with one input, or material mismatch of an imported system.
json scenariosNotRun(const Plant& nominal, bool pulses) {
  json not_run = json::object();
  if (!pulses)
    not_run["pulses"] = "the pulses' forces have 2 components, the plant " +
                        std::to_string(nominal.ocp.controlDim()) + " inputs";
  if (!nominal.isGst())
    not_run["mismatch"] = "the mismatched plants vary the GST model's material and masses";
  return not_run;
}

std::vector<StartSpec> testStarts(const RobustnessConfig& r, const Plant& nominal, json& skipped) {
  const StartShorthand& shorthand = nominal.requireShorthand("kfb robustness (its test starts)");
  std::vector<StartSpec> candidates;
  for (const auto& s : r.starts) candidates.push_back({s[0], s[1], s[2], s[3]});
  for (double dx : r.dx.values("robustness.grid.dx"))
    for (double dy : r.dy.values("robustness.grid.dy"))
      for (double vx : r.vx.values("robustness.grid.vx"))
        for (double vy : r.vy.values("robustness.grid.vy")) candidates.push_back({dx, dy, vx, vy});
  std::vector<StartSpec> starts;
  skipped = json::array();
  for (const auto& s : candidates) {
    if (nominal.ocp.maxConstraint(shorthand.apply(s, nominal.ocp.stateDim())) > 0)
      skipped.push_back(s.array());
    else
      starts.push_back(s);
  }
  if (starts.empty())
    throw InvalidArgument("robustness: every test start lies inside the obstacle");
  return starts;
}

// The laws of the study: the surrogate's, the LQR law and the surrogate's that replans where
// its data end (not for a reduced plant).
constexpr const char* kLaws[] = {"surrogate", "lqr", "replanning"};
enum LawIndex : std::size_t { kSurrogate, kLqr, kReplanning };

// One closed loop and its verdict.
struct Run {
  std::size_t start, scenario, law;
  json row;
};

// The perturbations of the scenarios, built once on the nominal plant.
struct Perturbations {
  std::vector<ForcePulse> pulses;
  Disturbance push;
  Measurement noise;
  double noise_hold, horizon;
  bool pulses_fit;  // the pulses are forces on the plant's inputs (for the GST the gripper's two)
  Perturbations(const RobustnessConfig& r, const DescriptorOcpTpl<double>& ocp)
      : noise_hold(r.noise_hold), horizon(ocp.horizon()), pulses_fit(ocp.controlDim() == 2) {
    for (const auto& p : r.pulses)
      pulses.push_back({p.start, p.duration, Eigen::Vector2d(p.force[0], p.force[1])});
    if (pulses_fit) push = forcePulses(ocp.D(), pulses);
    noise = heldGaussianNoise(ocp.stateDim(), r.noise_sigma, r.noise_hold, horizon, r.noise_seed);
  }
};

struct Laws {
  const FeedbackLaw& surrogate;  // on the plant (projected, with a reduction)
  const FeedbackLaw& lqr;
  const SurrogateFeedbackLaw& replanning;  // the surrogate's own law, which replanning runs
};

// The reference: the open-loop optimum of every plant from every start.
std::vector<OpenLoopBatchResult> openLoopOptima(const Config& config,
                                                const std::vector<PlantVariant>& plants,
                                                const std::vector<StartSpec>& starts,
                                                const fs::path& dir) {
  std::vector<OpenLoopBatchResult> optimum;
  ProgressLine progress("open-loop optima (" + std::to_string(plants.size()) + " plants)");
  for (std::size_t k = 0; k < plants.size(); ++k) {
    optimum.push_back(studyOptima(config, plants[k].plant, plants[k].name, starts,
                                  dir / ("plant-" + std::to_string(k)), [&](long done, long total) {
                                    progress.update(static_cast<long long>(k * total + done),
                                                    static_cast<long long>(plants.size() * total));
                                  }));
  }
  return optimum;
}

// The loop of the replanning law on `plant` (the controller knows `nominal`), judged.
json replannedRow(const Config& config,
                  const Plant& nominal,
                  const Plant& plant,
                  const Eigen::VectorXd& x0,
                  const OpenLoopRecord& ol,
                  const SurrogateFeedbackLaw& law,
                  const ClosedLoopOptions& settings,
                  const Disturbance& push,
                  const Measurement& noise,
                  const ClosedLoopVerdictRuleTpl<double>& rule) {
  try {
    const PlantReplanning replanning(config, nominal, law, settings,
                                     &plant == &nominal ? nullptr : &plant.closedLoopOcp());
    const ReplannedLoop loop = replanning.simulate(x0, push, noise);
    json row = judgedLoop(x0, ol, loop.loop, rule);
    row.update(PlantReplanning::report(loop));
    return row;
  } catch (const NumericalError& e) {  // CVODE gave up on the law's loop or the plan's
    return {{"success", false}, {"message", e.what()}};
  }
}

// The closed loop of one run against the open-loop optimum `ol` of its plant.
json closedLoopRow(const Config& config,
                   const Plant& nominal,
                   const Plant& plant,
                   const Scenario& scenario,
                   const StartSpec& s,
                   const OpenLoopRecord& ol,
                   const Laws& laws,
                   std::size_t law,
                   const Perturbations& perturbations,
                   const ClosedLoopVerdictRuleTpl<double>& rule) {
  const Eigen::VectorXd x0 = plant.lift(plant.shorthand->apply(s, plant.ocp.stateDim()));
  json row = {{"start", s.array()},
              {"scenario", scenario.name},
              {"open_loop_converged", ol.converged},
              {"open_loop_cost", nullIfNaN(ol.converged ? ol.cost : std::nan(""))},
              {"open_loop_penetration", std::max(0.0, ol.max_penetration)}};
  ClosedLoopOptions settings;
  if (scenario.pulses) settings.breakpoints = pulseEdges(perturbations.pulses);
  if (scenario.noise)
    settings.breakpoints = heldNoiseBreakpoints(perturbations.noise_hold, perturbations.horizon);
  const Disturbance push = scenario.pulses ? perturbations.push : nullptr;
  const Measurement noise = scenario.noise ? perturbations.noise : nullptr;
  if (law == kReplanning)
    row.update(
        replannedRow(config, nominal, plant, x0, ol, laws.replanning, settings, push, noise, rule));
  else
    row.update(judgedClosedLoop(plant.closedLoopOcp(), x0, ol,
                                law == kSurrogate ? laws.surrogate : laws.lqr, settings, rule, push,
                                noise));
  return row;
}

// The closed loops, shared out to threads (each run owns its simulator: CVODE and KLU keep
// per-solve state).
void runClosedLoops(const Config& config,
                    const std::vector<PlantVariant>& plants,
                    const std::vector<Scenario>& scenarios,
                    const std::vector<StartSpec>& starts,
                    const std::vector<OpenLoopBatchResult>& optimum,
                    const Perturbations& perturbations,
                    const Laws& laws,
                    std::vector<Run>& runs) {
  const ClosedLoopVerdictRuleTpl<double> rule = verdictRule(config);
  std::size_t done = 0;
  std::mutex progress_mutex;
  ProgressLine progress("closed loops");
  parallelFor(static_cast<long>(runs.size()), config.pipeline.threads, [&](long k) {
    Run& run = runs[static_cast<std::size_t>(k)];
    const Scenario& scenario = scenarios[run.scenario];
    json row = closedLoopRow(config, plants.front().plant, plants[scenario.plant].plant, scenario,
                             starts[run.start], optimum[scenario.plant].records[run.start], laws,
                             run.law, perturbations, rule);
    row["law"] = kLaws[run.law];
    run.row = std::move(row);
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.update(static_cast<long long>(++done), static_cast<long long>(runs.size()));
  });
}

// Per scenario and law: successes, failed integrations, cost ratios, the worst penetration.
json summarize(const std::vector<Scenario>& scenarios, const std::vector<Run>& runs) {
  json summary = json::array();
  for (std::size_t s = 0; s < scenarios.size(); ++s) {
    json entry = {{"scenario", scenarios[s].name}, {"description", scenarios[s].description}};
    for (std::size_t law = 0; law < std::size(kLaws); ++law) {
      int successes = 0, runs_here = 0, failed_integrations = 0, replans = 0;
      int solves = 0, warm_solves = 0;
      std::vector<double> ratios, solve_seconds;
      double worst_penetration = 0, worst_ratio = 0;
      for (const Run& run : runs) {
        if (run.scenario != s || run.law != law) continue;
        ++runs_here;
        replans += run.row.contains("replanned_at") && !run.row["replanned_at"].is_null();
        if (run.row.contains("replans") && run.row["replans"].get<int>() > 0) {
          solves += run.row["replans"].get<int>();
          warm_solves += run.row["warm_replans"].get<int>();
          solve_seconds.push_back(run.row["plan_seconds"].get<double>() /
                                  run.row["replans"].get<double>());
        }
        successes += run.row["success"].get<bool>() ? 1 : 0;
        if (run.row.contains("message")) {
          ++failed_integrations;
          continue;
        }
        worst_penetration = std::max(worst_penetration, run.row["penetration"].get<double>());
        if (!run.row["cost_ratio"].is_null()) {
          ratios.push_back(run.row["cost_ratio"].get<double>());
          worst_ratio = std::max(worst_ratio, ratios.back());
        }
      }
      if (runs_here == 0) continue;
      entry[kLaws[law]] = {{"runs", runs_here},
                           {"successes", successes},
                           {"failed_integrations", failed_integrations},
                           {"median_cost_ratio", nullIfNaN(median(ratios))},
                           {"max_cost_ratio", nullIfNaN(ratios.empty() ? NAN : worst_ratio)},
                           {"max_penetration", worst_penetration}};
      if (law == kReplanning) {
        entry[kLaws[law]]["replans"] = replans;
        entry[kLaws[law]]["online_solves"] = solves;
        entry[kLaws[law]]["warm_solves"] = warm_solves;
        entry[kLaws[law]]["median_plan_seconds"] = nullIfNaN(median(solve_seconds));
      }
    }
    summary.push_back(entry);
  }
  return summary;
}

void writePlot(const fs::path& dir, const json& summary, json& out) {
  std::ostringstream csv;
  csv << "scenario,success_sr,success_lqr,median_ratio_sr,median_ratio_lqr\n";
  for (const auto& s : summary) {
    auto fraction = [&](const char* law) {
      return s[law]["successes"].get<double>() / std::max(1.0, s[law]["runs"].get<double>());
    };
    auto ratio = [&](const char* law) {
      return s[law]["median_cost_ratio"].is_null() ? std::nan("")
                                                   : s[law]["median_cost_ratio"].get<double>();
    };
    csv << '"' << s["scenario"].get<std::string>() << "\"," << fraction("surrogate") << ","
        << fraction("lqr") << "," << ratio("surrogate") << "," << ratio("lqr") << "\n";
  }
  writeText(dir / "robustness-summary.csv", csv.str());
  writeText(dir / "robustness.gp",
            "# kfb robustness: success rate and median cost ratio per scenario\n"
            "set terminal pngcairo size 1100,800 font ',11'\n"
            "set output 'robustness.png'\n"
            "set datafile separator ','\n"
            "set datafile missing 'nan'\n"
            "set style data histograms\n"
            "set style histogram clustered gap 1\n"
            "set style fill solid 0.8 border -1\n"
            "set xtics rotate by -25 noenhanced\n"
            "set key top left\n"
            "set grid ytics\n"
            "set multiplot layout 2,1\n"
            "set title 'success: |x(T)| <= factor |x0| and penetration within the open loop'\n"
            "set yrange [0:1.1]\n"
            "set ylabel 'fraction of starts'\n"
            "plot 'robustness-summary.csv' every ::1 using 2:xtic(1) title 'surrogate' lc rgb "
            "'#1f77b4', '' every ::1 using 3 title 'LQR' lc rgb '#d62728'\n"
            "set title 'median excess cost over the open-loop optimum of the plant'\n"
            "set yrange [1e-4:*]\n"
            "set logscale y\n"
            "set format y '10^{%L}'\n"
            "set ylabel 'J_{closed loop} / J_{open loop} - 1'\n"
            "plot 'robustness-summary.csv' every ::1 using ($4-1):xtic(1) title 'surrogate' lc "
            "rgb '#1f77b4', '' every ::1 using ($5-1) title 'LQR' lc rgb '#d62728'\n"
            "unset multiplot\n");
  out["plot_script"] = "robustness.gp";
  out["png"] = renderPng(dir, "robustness.gp", "robustness.png");
}

}  // namespace

json runRobustness(const RobustnessOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  const Config config = loadConfigOrDefaults(options.config_path);
  const fs::path out(options.out);
  makeDirectory(out);

  Workload work = pipelineWorkload(config, options.surrogate.empty(), true);
  work.lqr = true;
  checkResources(config, work);
  const std::vector<PlantVariant> plants = makePlants(config);
  const Plant& nominal = plants.front().plant;
  // The perturbations act on the plant the loops run on: with a reduction the full-order one.
  const Perturbations perturbations(config.robustness, nominal.closedLoopOcp());
  const std::vector<Scenario> scenarios = makeScenarios(plants, perturbations.pulses_fit);
  json skipped;
  const std::vector<StartSpec> starts = testStarts(config.robustness, nominal, skipped);

  json training;
  const MultiStageSurrogateTpl<double> surrogate =
      options.surrogate.empty()
          ? trainSurrogate(config, options.data_dir, false, options.allow_failures, &training)
          : loadSurrogateOf(nominal, options.surrogate);
  if (options.surrogate.empty())
    saveSurrogate(surrogate, (out / "surrogate.kfbs").string(), nominal.coordinates());
  const SurrogateFeedbackLaw surrogate_law(surrogate, nominal.ocp);
  const LqrFeedbackLaw lqr_law{solveLqr(nominal.ocp)};
  // The controller knows the nominal plant only: its projection too (with a reduction).
  const ClosedLoopLaw surrogate_on_plant(nominal, surrogate_law), lqr_on_plant(nominal, lqr_law);

  const std::vector<OpenLoopBatchResult> optimum =
      openLoopOptima(config, plants, starts, out / "reference-parts");
  std::vector<Run> runs;
  for (std::size_t i = 0; i < starts.size(); ++i)
    for (std::size_t s = 0; s < scenarios.size(); ++s)
      for (std::size_t law = 0; law < std::size(kLaws); ++law) runs.push_back({i, s, law, json()});
  const Laws laws{*surrogate_on_plant, *lqr_on_plant, surrogate_law};
  runClosedLoops(config, plants, scenarios, starts, optimum, perturbations, laws, runs);

  json rows = json::array();
  for (const Run& run : runs) rows.push_back(run.row);
  json open_loop = json::array();
  for (std::size_t k = 0; k < plants.size(); ++k)
    open_loop.push_back({{"plant", plants[k].name},
                         {"failed", optimum[k].numFailed()},
                         {"seconds", optimum[k].seconds}});
  const json summary = summarize(scenarios, runs);
  json result = {
      {"summary", summary},
      {"model", nominal.source},
      {"reduction", nominal.reductionJson()},
      {"starts", starts.size()},
      {"skipped_inside_obstacle", skipped},
      {"open_loop", open_loop},
      {"surrogate", options.surrogate.empty() ? json("trained") : json(options.surrogate)},
      {"settings", toJson(config)["robustness"]}};
  const json not_run = scenariosNotRun(nominal, perturbations.pulses_fit);
  if (!not_run.empty()) result["scenarios_not_run"] = not_run;
  if (!training.is_null()) result["training"] = training;
  writePlot(out, summary, result);
  result["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json everything = result;
  everything["runs"] = rows;
  writeText(out / "robustness.json", everything.dump(2) + "\n");
  writeText(out / "robustness.md", robustnessMarkdown(result));
  removePartDirectory(out / "reference-parts");  // the study is written
  result["files"] = {"robustness.json", "robustness.md", "robustness-summary.csv", "robustness.gp"};
  return result;
}

std::string robustnessMarkdown(const json& result) {
  auto fmt = [](const json& v) {
    if (v.is_null()) return std::string("–");
    char b[32];
    std::snprintf(b, sizeof b, "%.4g", v.get<double>());
    return std::string(b);
  };
  std::ostringstream os;
  os << "| scenario | SR success | LQR success | SR median J/J* | LQR median J/J* | SR max J/J* | "
        "LQR max J/J* | SR max pen. | LQR max pen. |\n"
        "|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : result["summary"]) {
    const auto& a = s["surrogate"];
    const auto& b = s["lqr"];
    os << "| " << s["scenario"].get<std::string>() << " | " << a["successes"] << "/" << a["runs"]
       << " | " << b["successes"] << "/" << b["runs"] << " | " << fmt(a["median_cost_ratio"])
       << " | " << fmt(b["median_cost_ratio"]) << " | " << fmt(a["max_cost_ratio"]) << " | "
       << fmt(b["max_cost_ratio"]) << " | " << fmt(a["max_penetration"]) << " | "
       << fmt(b["max_penetration"]) << " |\n";
  }
  if (result["summary"].empty() || !result["summary"][0].contains("replanning")) return os.str();
  os << "\nThe surrogate law that replans where its data end (docs/coverage.md):\n\n"
        "| scenario | success | loops that replanned | online solves (warm) | median s per solve | "
        "median J/J* | max J/J* | max pen. |\n"
        "|---|---|---|---|---|---|---|---|\n";
  for (const auto& s : result["summary"]) {
    const auto& r = s["replanning"];
    os << "| " << s["scenario"].get<std::string>() << " | " << r["successes"] << "/" << r["runs"]
       << " | " << r["replans"] << " | " << r["online_solves"] << " (" << r["warm_solves"] << ") | "
       << fmt(r["median_plan_seconds"]) << " | " << fmt(r["median_cost_ratio"]) << " | "
       << fmt(r["max_cost_ratio"]) << " | " << fmt(r["max_penetration"]) << " |\n";
  }
  return os.str();
}

}  // namespace kfb::cli
