// SPDX-License-Identifier: BSD-3-Clause
#include "coverage.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "commands.hpp"
#include "gnuplot.hpp"
#include "judged-closed-loop.hpp"
#include "kfb/data/open-loop-batch.hpp"
#include "kfb/data/start-design.hpp"
#include "kfb/errors.hpp"
#include "kfb/feedback/lqr-feedback-law.hpp"
#include "kfb/feedback/surrogate-feedback-law.hpp"
#include "kfb/kernels/power-function.hpp"
#include "kfb/kernels/surrogate-file.hpp"
#include "kfb/parallel-for.hpp"
#include "kfb/training/relative-power-along-loop.hpp"
#include "pipeline.hpp"
#include "progress-line.hpp"
#include "replanning.hpp"
#include "resource-check.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr const char* kLaws[] = {"surrogate", "lqr", "replanning"};

// A row of the study: the start, its speed and its open-loop optimum.
json startRow(const StartSpec& start, const OpenLoopRecord& ol) {
  return {{"start", start.array()},
          {"speed", std::hypot(start.vx, start.vy)},
          {"open_loop_converged", ol.converged},
          {"open_loop_cost", nullIfNaN(ol.converged ? ol.cost : std::nan(""))},
          {"open_loop_penetration", std::max(0.0, ol.max_penetration)}};
}

// The closed loop of every law from every start, shared out to threads (each owns its
// simulator: CVODE and KLU keep per-solve state). rows[law][start]; the first law's rows also
// get the largest relative power of `power` along the loop.
std::vector<std::vector<json>> judgeLaws(const Config& config,
                                         const Plant& plant,
                                         const std::vector<StartSpec>& starts,
                                         const OpenLoopBatchResult& optimum,
                                         const std::vector<const FeedbackLaw*>& laws,
                                         const PowerFunctionTpl<double>& power) {
  const ClosedLoopVerdictRuleTpl<double> rule = coverageRule(config);
  std::vector<std::vector<json>> rows(laws.size(), std::vector<json>(starts.size()));
  const long total = static_cast<long>(laws.size() * starts.size());
  long done = 0;
  std::mutex progress_mutex;
  ProgressLine progress("closed loops");
  std::vector<std::unique_ptr<ClosedLoopLaw>> on_plant;  // with a reduction: on the full plant
  for (const FeedbackLaw* law : laws)
    on_plant.push_back(std::make_unique<ClosedLoopLaw>(plant, *law));
  parallelFor(total, config.pipeline.threads, [&](long k) {
    const std::size_t law = std::size_t(k) / starts.size(), i = std::size_t(k) % starts.size();
    const OpenLoopRecord& ol = optimum.records[i];
    json row = startRow(starts[i], ol);
    Eigen::MatrixXd states;
    const Eigen::VectorXd x0 = plant.shorthand->apply(starts[i], plant.ocp.stateDim());
    row.update(judgedClosedLoop(plant.closedLoopOcp(), plant.lift(x0), ol, **on_plant[law],
                                ClosedLoopOptions(), rule, {}, {}, law == 0 ? &states : nullptr));
    if (law == 0 && states.cols() > 0)
      row["max_relative_power"] =
          nullIfNaN(maxRelativePowerNearObstacle(power, plant.ocp, plant.project(states)));
    rows[law][i] = std::move(row);
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.update(++done, total);
  });
  return rows;
}

// The surrogate law that replans where its data end (PlantReplanning), from every start: its
// verdict row with when it replanned and how long the online solve took.
std::vector<json> judgeReplanning(const Config& config,
                                  const Plant& plant,
                                  const std::vector<StartSpec>& starts,
                                  const OpenLoopBatchResult& optimum,
                                  const SurrogateFeedbackLaw& law) {
  const ClosedLoopVerdictRuleTpl<double> rule = coverageRule(config);
  const PlantReplanning replanning(config, plant, law);
  std::vector<json> rows(starts.size());
  long done = 0;
  std::mutex progress_mutex;
  ProgressLine progress("replanning loops");
  parallelFor(static_cast<long>(starts.size()), config.pipeline.threads, [&](long i) {
    const OpenLoopRecord& ol = optimum.records[std::size_t(i)];
    const StartSpec& start = starts[std::size_t(i)];
    json row = startRow(start, ol);
    const Eigen::VectorXd x0 =
        plant.lift(plant.shorthand->apply(start, plant.ocp.stateDim()));  // full-order if reduced
    try {
      const ReplannedLoop loop = replanning.simulate(x0);
      row.update(judgedLoop(x0, ol, loop.loop, rule));
      const json report = PlantReplanning::report(loop);
      for (const auto& [key, value] : report.items())
        if (!value.is_null() || key == "replanned_at") row[key] = value;
      if (loop.plan_status.empty()) row.erase("plan_seconds");
    } catch (const NumericalError& e) {  // CVODE gave up on the law's loop or the plan's
      row.update({{"success", false}, {"message", e.what()}});
    }
    rows[std::size_t(i)] = std::move(row);
    std::lock_guard<std::mutex> lock(progress_mutex);
    progress.update(++done, static_cast<long>(starts.size()));
  });
  return rows;
}

// The replanning law's online solves: how many loops replanned, how many solves they made, how
// many loops' last solve failed, and the median and largest wall time of a solve (per loop).
json summarizeReplans(const std::vector<json>& rows) {
  int loops = 0, solves = 0, failed = 0;
  std::vector<double> seconds;
  for (const json& row : rows) {
    if (!row.contains("plan_status")) continue;
    ++loops;
    solves += row["replans"].get<int>();
    failed += row["plan_status"] == "converged" ? 0 : 1;
    seconds.push_back(row["plan_seconds"].get<double>() / row["replans"].get<double>());
  }
  return {{"replanned_loops", loops},
          {"online_solves", solves},
          {"failed_plans", failed},
          {"median_plan_seconds", nullIfNaN(median(seconds))},
          {"max_plan_seconds",
           nullIfNaN(seconds.empty() ? std::nan("")
                                     : *std::max_element(seconds.begin(), seconds.end()))}};
}

// Successes of the judged loops that never came near the obstacle, and of those whose largest
// relative power there lies in each bin: does P(x) tell a loop that fails from one that holds?
json successByPower(const std::vector<json>& rows) {
  const double edges[] = {0, 0.1, 0.3, 0.5, 0.7, 0.9, 1.0};
  json bins = json::array();
  int never_near = 0, never_near_successes = 0;
  for (const json& row : rows)
    if (row["open_loop_converged"].get<bool>() && row.contains("max_relative_power") &&
        row["max_relative_power"].is_null()) {
      ++never_near;
      never_near_successes += row["success"].get<bool>() ? 1 : 0;
    }
  bins.push_back({{"from", nullptr},
                  {"to", nullptr},
                  {"judged", never_near},
                  {"successes", never_near_successes}});
  for (std::size_t b = 0; b + 1 < std::size(edges); ++b) {
    int judged = 0, successes = 0;
    for (const json& row : rows) {
      if (!row["open_loop_converged"].get<bool>() || !row.contains("max_relative_power") ||
          row["max_relative_power"].is_null())
        continue;
      const double p = row["max_relative_power"].get<double>();
      const bool last = b + 2 == std::size(edges);
      if (p < edges[b] || (last ? p > edges[b + 1] : p >= edges[b + 1])) continue;
      ++judged;
      successes += row["success"].get<bool>() ? 1 : 0;
    }
    bins.push_back(
        {{"from", edges[b]}, {"to", edges[b + 1]}, {"judged", judged}, {"successes", successes}});
  }
  return bins;
}

// One law over the starts whose optimum converged (the others have no reference and are
// counted apart): successes, J/J* median and p95, the worst excess penetration over the optimum.
json summarizeLaw(const std::vector<json>& rows) {
  int judged = 0, successes = 0, failed_integrations = 0;
  std::vector<double> ratios;
  double excess = 0;
  for (const json& row : rows) {
    if (!row["open_loop_converged"].get<bool>()) continue;
    ++judged;
    successes += row["success"].get<bool>() ? 1 : 0;
    if (row.contains("message")) {
      ++failed_integrations;
      continue;
    }
    if (!row["cost_ratio"].is_null()) ratios.push_back(row["cost_ratio"].get<double>());
    excess = std::max(
        excess, row["penetration"].get<double>() - row["open_loop_penetration"].get<double>());
  }
  json result = {{"judged", judged},
                 {"successes", successes},
                 {"success_rate", judged > 0 ? json(double(successes) / judged) : json()},
                 {"failed_integrations", failed_integrations},
                 {"median_cost_ratio", nullIfNaN(median(ratios))},
                 {"p95_cost_ratio", nullIfNaN(quantile(ratios, 0.95))},
                 {"max_excess_penetration", excess}};
  if (!rows.empty() && rows.front().contains("max_relative_power"))
    result["by_max_relative_power"] = successByPower(rows);
  return result;
}

// coverage.csv (one row per start: the start, its speed, each law's verdict and J/J*) and the
// plot of the verdicts over the (dx, dy) plane, coloured by speed.
void writeCoveragePlot(const fs::path& dir,
                       const Config& config,
                       const Plant& plant,
                       const std::vector<std::vector<json>>& rows,
                       json& out) {
  std::ostringstream csv;
  const bool replanning = rows.size() > 2;
  csv << "dx,dy,vx,vy,speed,open_loop_converged,success_surrogate,cost_ratio_surrogate,"
         "success_lqr,cost_ratio_lqr"
      << (replanning ? ",success_replanning,cost_ratio_replanning\n" : "\n");
  auto ratio = [](const json& r) {
    return r.contains("cost_ratio") && !r["cost_ratio"].is_null() ? r["cost_ratio"].get<double>()
                                                                  : std::nan("");
  };
  for (std::size_t i = 0; i < rows[0].size(); ++i) {
    const json& sr = rows[0][i];
    const json& lqr = rows[1][i];
    const auto s = sr["start"];
    csv << s[0].get<double>() << "," << s[1].get<double>() << "," << s[2].get<double>() << ","
        << s[3].get<double>() << "," << sr["speed"].get<double>() << ","
        << int(sr["open_loop_converged"].get<bool>()) << "," << int(sr["success"].get<bool>())
        << "," << ratio(sr) << "," << int(lqr["success"].get<bool>()) << "," << ratio(lqr);
    if (replanning)
      csv << "," << int(rows[2][i]["success"].get<bool>()) << "," << ratio(rows[2][i]);
    csv << "\n";
  }
  writeText(dir / "coverage.csv", csv.str());
  std::ostringstream gp;
  gp << "# kfb coverage: the verdict of each start over the (dx, dy) plane, coloured by speed\n"
     << "set terminal pngcairo size " << (replanning ? 1900 : 1300)
     << ",560 font ',11'\n"
        "set output 'coverage.png'\n"
        "set datafile separator ','\n"
        "set datafile missing 'nan'\n"
        "set xlabel 'dx'\n"
        "set ylabel 'dy'\n"
        "set cblabel 'speed |(vx, vy)|'\n"
        "set palette defined (0 '#2c7bb6', 0.5 '#fdae61', 1 '#d7191c')\n"
        "set key outside bottom center horizontal\n"
        "set grid\n";
  if (plant.isGst()) {
    const auto& ball = config.gst.obstacle;
    gp << "set object 1 circle at " << ball.center(0) << "," << ball.center(1) << " size "
       << ball.radius << " fc rgb '#dddddd' fs solid 0.5 border lc rgb '#888888' behind\n";
  }
  gp << "set multiplot layout 1," << rows.size()
     << " title 'success: |x(T)| <= " << config.coverage.success_factor
     << " |x0|, penetration within the optimum''s + " << config.coverage.penetration_tolerance
     << " r^2, J <= " << config.coverage.cost_factor << " J*' noenhanced\n";
  std::vector<std::pair<int, const char*>> panels = {{7, "surrogate"}, {9, "LQR"}};
  if (replanning) panels.emplace_back(11, "replanning surrogate");
  for (const auto& [column, name] : panels) {
    gp << "set title '" << name << " law'\n"
       << "plot 'coverage.csv' every ::1 using 1:($" << column << "==1 && $6==1 ? $2 : 1/0):5 "
       << "with points pt 7 ps 1.1 lc palette title 'success', "
       << "'' every ::1 using 1:($" << column << "==0 && $6==1 ? $2 : 1/0):5 "
       << "with points pt 2 ps 1.4 lw 2 lc palette title 'failure', "
       << "'' every ::1 using 1:($6==0 ? $2 : 1/0) with points pt 6 ps 1.4 lc rgb 'black' "
       << "title 'no optimum (open loop failed)'\n";
  }
  gp << "unset multiplot\n";
  writeText(dir / "coverage.gp", gp.str());
  out["plot_script"] = "coverage.gp";
  out["png"] = renderPng(dir, "coverage.gp", "coverage.png");
}

}  // namespace

std::vector<StartSpec> coverageStarts(const Config& config, const Plant& plant, long& draws) {
  const CoverageConfig& c = config.coverage;
  const StartShorthand& shorthand = plant.requireShorthand("kfb coverage (its starts)");
  std::size_t drawn = 0;
  try {
    auto starts =
        feasibleStarts(StartSequence::kUniform, static_cast<std::size_t>(c.starts), c.seed, c.box,
                       shorthand, plant.ocp.stateDim(), plant.start_constraints.get(), &drawn);
    draws = static_cast<long>(drawn);
    return starts;
  } catch (const InvalidArgument& e) {
    throw InvalidArgument(std::string("coverage.") + e.what());
  }
}

json coverageStudy(const Config& config,
                   const Plant& plant,
                   const MultiStageSurrogateTpl<double>& surrogate,
                   const fs::path& out,
                   const json& offline_solves) {
  const auto t0 = std::chrono::steady_clock::now();
  makeDirectory(out);
  long draws = 0;
  const std::vector<StartSpec> starts = coverageStarts(config, plant, draws);
  const SurrogateFeedbackLaw surrogate_law(surrogate, plant.ocp);
  const LqrFeedbackLaw lqr_law{solveLqr(plant.ocp)};
  OpenLoopBatchResult optimum;
  {
    ProgressLine progress("coverage: open-loop optima");
    optimum = studyOptima(config, plant, "nominal", starts, out / "reference-parts",
                          [&](long done, long total) { progress.update(done, total); });
  }
  if (surrogate.numStages() == 0)
    throw InvalidArgument("coverage: the surrogate has no stages (nothing was fitted)");
  const PowerFunctionTpl<double> power(surrogate.stages().back());
  auto rows = judgeLaws(config, plant, starts, optimum, {&surrogate_law, &lqr_law}, power);
  const bool replan = config.coverage.replan;
  if (replan) rows.push_back(judgeReplanning(config, plant, starts, optimum, surrogate_law));

  json result = {{"model", plant.source},
                 {"reduction", plant.reductionJson()},
                 {"starts", starts.size()},
                 {"draws", draws},
                 {"open_loop", {{"failed", optimum.numFailed()}, {"seconds", optimum.seconds}}},
                 {"offline_open_loop_solves", offline_solves},
                 {"settings", toJson(config)["coverage"]}};
  for (std::size_t law = 0; law < rows.size(); ++law) result[kLaws[law]] = summarizeLaw(rows[law]);
  if (replan)
    result["replanning"].update(summarizeReplans(rows[2]));
  else
    result["replanning"] = "off (coverage.replanning.enabled)";
  writeCoveragePlot(out, config, plant, rows, result);
  result["seconds"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json everything = result;
  for (std::size_t law = 0; law < rows.size(); ++law) everything["rows"][kLaws[law]] = rows[law];
  writeText(out / "coverage.json", everything.dump(2) + "\n");
  writeText(out / "coverage.md", coverageMarkdown(result));
  removePartDirectory(out / "reference-parts");  // the study is written
  result["files"] = {"coverage.json", "coverage.md", "coverage.csv", "coverage.gp"};
  return result;
}

json runCoverage(const CoverageOptions& options) {
  const Config config = loadConfigOrDefaults(options.config_path);
  Workload work = pipelineWorkload(config, options.surrogate.empty(), true);
  work.lqr = true;
  checkResources(config, work);
  const Plant plant = loadPlant(config);
  json training;
  const MultiStageSurrogateTpl<double> surrogate =
      options.surrogate.empty()
          ? trainSurrogate(config, options.data_dir, false, options.allow_failures, &training)
          : loadSurrogateOf(plant, options.surrogate);
  json result = coverageStudy(
      config, plant, surrogate, options.out,
      training.is_null() ? json("unknown: the surrogate is from a file")
                         : json(offlineOpenLoopSolves(training["data"], training["train"])));
  result["surrogate_file"] = options.surrogate.empty() ? json("trained") : json(options.surrogate);
  return result;
}

std::string coverageMarkdown(const json& result) {
  auto fmt = [](const json& v, const char* format) {
    if (v.is_null()) return std::string("–");
    char b[32];
    std::snprintf(b, sizeof b, format, v.get<double>());
    return std::string(b);
  };
  std::ostringstream os;
  os << "| law | success | rate | median J/J* | p95 J/J* | max excess penetration | "
        "failed integrations |\n|---|---|---|---|---|---|---|\n";
  for (const char* law : kLaws) {
    if (!result.contains(law) || !result[law].is_object()) continue;
    const json& s = result[law];
    os << "| " << law << " | " << s["successes"] << "/" << s["judged"] << " | "
       << fmt(s["success_rate"].is_null() ? s["success_rate"]
                                          : json(100 * s["success_rate"].get<double>()),
              "%.1f %%")
       << " | " << fmt(s["median_cost_ratio"], "%.4g") << " | " << fmt(s["p95_cost_ratio"], "%.4g")
       << " | " << fmt(s["max_excess_penetration"], "%.3g") << " | " << s["failed_integrations"]
       << " |\n";
  }
  if (result["surrogate"].is_object() && result["surrogate"].contains("by_max_relative_power")) {
    os << "\nSurrogate loops by the largest relative power P(x)/√k(x, x) of its last stage where "
          "the loop passes the obstacle (e^{βC} ≥ e^{−5}):\n\n| max P/√k | loops | successes "
          "|\n|---|---|---|\n";
    for (const json& bin : result["surrogate"]["by_max_relative_power"])
      os << "| "
         << (bin["from"].is_null() ? std::string("never near")
                                   : fmt(bin["from"], "%.1f") + "–" + fmt(bin["to"], "%.1f"))
         << " | " << bin["judged"] << " | " << bin["successes"] << " |\n";
  }
  if (result["replanning"].is_object())
    os << "\nThe replanning law solved " << result["replanning"]["online_solves"]
       << " open loops online on " << result["replanning"]["replanned_loops"] << " loops (median "
       << fmt(result["replanning"]["median_plan_seconds"], "%.3g") << " s, at most "
       << fmt(result["replanning"]["max_plan_seconds"], "%.3g") << " s; "
       << result["replanning"]["failed_plans"] << " failed).\n";
  else
    os << "\nReplanning: " << result["replanning"].get<std::string>() << ".\n";
  os << "\n"
     << result["starts"] << " starts (" << result["draws"]
     << " drawn; those with a node in the obstacle skipped), " << result["open_loop"]["failed"]
     << " open-loop optima failed (not judged).\n";
  return os.str();
}

}  // namespace kfb::cli
