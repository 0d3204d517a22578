// SPDX-License-Identifier: BSD-3-Clause
#include "figures.hpp"

#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "coverage.hpp"
#include "gnuplot.hpp"
#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

std::string obstacleCircle(const Config& config) {
  std::ostringstream os;
  os << "set object 1 circle at " << config.gst.obstacle.center(0) << ","
     << config.gst.obstacle.center(1) << " size " << config.gst.obstacle.radius
     << " fc rgb 'gray40' fs transparent solid 0.25 border lc rgb 'black' behind\n";
  return os.str();
}

std::string format(double v, const char* spec = "%.3g") {
  char b[64];
  std::snprintf(b, sizeof b, spec, v);
  return b;
}

}  // namespace

json writeFigures(const fs::path& dir,
                  const Config& config,
                  const std::vector<StartSpec>& starts,
                  const json& center_corners,
                  const std::vector<TrajectoryPair>& paths) {
  std::ostringstream s;
  s.precision(10);
  s << "dx,dy\n";
  for (const auto& st : starts) s << st.dx << "," << st.dy << "\n";
  writeText(dir / "fig2-starts.csv", s.str());
  std::ostringstream c;
  c.precision(10);
  c << "stage,x,y,speed\n";
  for (const auto& row : center_corners)
    c << row[0].get<int>() << "," << row[1].get<double>() << "," << row[2].get<double>() << ","
      << row[3].get<double>() << "\n";
  writeText(dir / "fig2-centers.csv", c.str());
  writeText(dir / "fig2.gp",
            "# Figure 2: start positions of the lower-left corner (training grid) and the\n"
            "# chosen centres' corner positions, coloured by the corner's speed.\n"
            "set terminal pngcairo size 900,650\nset output 'fig2.png'\n"
            "set datafile separator ','\nset key outside top center horizontal\n"
            "set xlabel 'x of the lower-left corner'\nset ylabel 'y of the lower-left corner'\n"
            "set size ratio -1\nset cblabel 'speed |v| of the corner'\nset palette rgb 33,13,10\n" +
                obstacleCircle(config) +
                "plot 'fig2-starts.csv' skip 1 using 1:2 with points pt 6 ps 1.2 lc rgb 'black' "
                "title 'training starts', \\\n"
                "     'fig2-centers.csv' skip 1 using ($1==2?$2:1/0):3:4 with points pt 7 ps 0.8 "
                "palette title 'stage-2 centres', \\\n"
                "     'fig2-centers.csv' skip 1 using ($1==1?$2:1/0):3:4 with points pt 5 ps 0.9 "
                "palette title 'stage-1 centres'\n");
  std::ostringstream t;
  t.precision(10);
  t << "start,t,ol_x,ol_y,sr_x,sr_y\n";
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const auto& p = paths[k];
    for (Eigen::Index i = 0; i < p.t.size(); ++i)
      t << k << "," << p.t(i) << "," << p.open_loop(0, i) << "," << p.open_loop(1, i) << ","
        << p.surrogate(0, i) << "," << p.surrogate(1, i) << "\n";
  }
  writeText(dir / "fig3.csv", t.str());
  std::ostringstream gp;
  gp << "# Figure 3: paths of the lower-left corner, open loop (solid) vs surrogate (dashed).\n"
        "set terminal pngcairo size 900,650\nset output 'fig3.png'\n"
        "set datafile separator ','\nset key top left\nset size ratio -1\n"
        "set xlabel 'x of the lower-left corner'\nset ylabel 'y of the lower-left corner'\n"
     << obstacleCircle(config) << "plot ";
  const char* colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  for (std::size_t k = 0; k < paths.size(); ++k) {
    const std::string col = colours[k % 4];
    gp << (k ? ", \\\n     " : "") << "'fig3.csv' skip 1 using ($1==" << k
       << "?$3:1/0):4 with lines lw 2 lc rgb '" << col << "' title '" << paths[k].name
       << " open loop', 'fig3.csv' skip 1 using ($1==" << k
       << "?$5:1/0):6 with lines lw 2 dt 2 lc rgb '" << col << "' title '" << paths[k].name
       << " surrogate'";
  }
  gp << "\n";
  writeText(dir / "fig3.gp", gp.str());

  json out = {{"fig2", {{"csv", {"fig2-starts.csv", "fig2-centers.csv"}}, {"script", "fig2.gp"}}},
              {"fig3", {{"csv", "fig3.csv"}, {"script", "fig3.gp"}}}};
  if (!haveGnuplot()) {
    out["png"] = "not written: gnuplot is not installed (apt-get install gnuplot-nox)";
    return out;
  }
  for (const char* fig : {"fig2", "fig3"}) {
    const std::string error = runGnuplot(dir, std::string(fig) + ".gp");
    out[fig]["png"] = error.empty() ? json(std::string(fig) + ".png") : json(error);
  }
  return out;
}

std::string failedRowReason(const json& row) {
  if (row.value("success", false)) return {};
  std::string reason;
  if (!row.value("reached", false))
    reason = "the surrogate loop ends at ||x(T)|| = " +
             format(row["final_state_ratio"].get<double>(), "%.3g") + " ||x0||";
  if (!row.value("penetration_ok", false))
    reason += std::string(reason.empty() ? "" : "; ") + "it enters the ball to max C = " +
              format(row["max_penetration_sr"].get<double>(), "%.4g") +
              " against the open loop's " + format(row["max_penetration_ol"].get<double>(), "%.4g");
  return reason;
}

std::string table1Markdown(const json& rows) {
  std::ostringstream md;
  md << "| start | obstacle | L2-Error | ExTimeOL [s] | ExTimeSR [s] | cost OL | cost SR | "
        "max C OL | max C SR | verdict |\n|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : rows)
    md << "| " << r["start"].get<std::string>() << " | "
       << (r["obstacle"].get<bool>() ? "yes" : "no") << " | "
       << format(r["l2_error"].get<double>(), "%.3e")
       << (r.contains("l2_error_projected")
               ? " (projected " + format(r["l2_error_projected"].get<double>(), "%.3e") + ")"
               : std::string())
       << " | " << format(r["ex_time_ol"].get<double>(), "%.3f") << " | "
       << format(r["ex_time_sr"].get<double>(), "%.4f") << " | "
       << format(r["cost_ol"].get<double>(), "%.7g") << " | "
       << format(r["cost_sr"].get<double>(), "%.7g") << " | "
       << format(r["max_penetration_ol"].get<double>(), "%.4f") << " | "
       << format(r["max_penetration_sr"].get<double>(), "%.4f") << " | "
       << (r.value("success", false) ? std::string("ok") : "**FAILED**: " + failedRowReason(r))
       << " |\n";
  return md.str();
}

namespace {

std::string failedRowsNote(const json& summary) {
  const int failed = summary.value("table1_failed_rows", 0);
  if (failed == 0) return "All rows succeeded.\n\n";
  return "**" + std::to_string(failed) + " of " + std::to_string(summary["table1"].size()) +
         " rows failed** (marked in the verdict column).\n\n";
}

}  // namespace

namespace {

// The coverage study's table and plot (kfb coverage, docs/coverage.md), or why it did not run.
std::string coverageSection(const json& coverage) {
  if (coverage.is_string()) return "## Coverage\n\n" + coverage.get<std::string>() + "\n\n";
  return "## Coverage: moving starts (docs/coverage.md)\n\n" + coverageMarkdown(coverage) +
         "\n![coverage](coverage/coverage.png)\n\n";
}

// With a reduction, what Table 1 compares (docs/math/model-reduction.md).
std::string reductionNote(const json& reduction) {
  if (!reduction.is_object()) return {};
  return "Model order reduction (config `reduction`): " + reduction["method"].get<std::string>() +
         " with " + reduction["modes"].dump() + " modes, N = " + reduction["N"].dump() + " → " +
         reduction["reduced_N"].dump() +
         ". The open loops, the data and the surrogate are of the reduced model; every closed "
         "loop runs on the full-order plant, the law acting on the projected state, and x_OL "
         "is the reduced open loop lifted to the full state. That reference lacks the deformation "
         "the "
         "reduction truncates, so its L2-Error includes the reduction's own state error; "
         "\"projected\" compares the projected loop W x_SR with the reduced open loop: what the "
         "law is answerable for. A full-order reference: `kfb open-loop` without the reduction, "
         "then `kfb closed-loop --reference` (docs/math/model-reduction.md).\n\n";
}

}  // namespace

std::string gammaSelectionMarkdown(const json& train) {
  std::ostringstream md;
  const json cv = train.contains("cross_validation") ? train["cross_validation"] : json();
  if (!cv.is_null()) {
    md << "\nγ by " << cv["folds"]
       << "-fold cross-validation (folds by trajectory): chosen γ = " << cv["best_gamma"]
       << "\n\n| γ | RMS error | max error |\n|---|---|---|\n";
    for (std::size_t k = 0; k < cv["gammas"].size(); ++k)
      md << "| " << cv["gammas"][k] << " | " << format(cv["rms_error"][k].get<double>(), "%.4e")
         << " | " << format(cv["max_error"][k].get<double>(), "%.4e") << " |\n";
  }
  if (!train.contains("aggregation") || !train["aggregation"].contains("gamma_selection"))
    return md.str();
  const json& fits = train["aggregation"]["gamma_selection"];
  // A validation selection's candidates carry their successes against the optima.
  const bool judged = fits[0]["candidates"][0].contains("successes");
  md << (judged ? "\nγ by the validation starts' closed loops, judged against their optima at "
                  "every fit (most successes, then the smallest mean log J/J*):\n\n"
                : "\nγ by the aggregation's closed loops at every fit (fewest failed or missing "
                  "loops, then the smallest mean log J):\n\n")
     << "| fit | γ | λ | y_ref | failed loops | missed target | mean log J | "
     << (judged ? "successes | mean log J/J* | " : "") << "kept |\n|---|---|---|---|---|---|---|"
     << (judged ? "---|---|" : "") << "---|\n";
  for (const json& fit : fits)
    for (const json& c : fit["candidates"]) {
      md << "| " << fit["fit"].get<std::string>() << " | " << c["gamma"] << " | "
         << c["regularization"] << " | " << c["noise_reference"] << " | " << c["failed_loops"]
         << " | " << c["missed_target"] << " | " << format(c["mean_log_cost"].get<double>(), "%.4f")
         << " | ";
      if (judged)
        md << c["successes"] << "/" << c["judged"] << " | "
           << format(c["mean_log_cost_ratio"].get<double>(), "%.4f") << " | ";
      const bool kept = c["gamma"] == fit["gamma"] &&
                        c["regularization"] == fit["regularization"] &&
                        c["noise_reference"] == fit["noise_reference"];
      md << (kept ? "yes" : "") << " |\n";
    }
  return md.str();
}

void writeReport(const fs::path& dir, const json& summary) {
  const json& train = summary["train"];
  const json& data = summary["data"];
  std::ostringstream md;
  md << "# KernelFeedback: reproduction of the paper's GST experiment\n\n"
     << "Written by `kfb reproduce`; the numbers are in `table1.json` and `summary.json`.\n\n"
     << "## Table 1\n\n"
     << table1Markdown(summary["table1"]) << "\n"
     << "L2-Error = sqrt(Σ‖x_OL − x_SR‖² / Σ‖x_OL‖²) on the 0.01 grid; without obstacle the "
        "surrogate is stage 1 alone, against the obstacle-free open loop. max C: penetration "
        "(≤ 0: no node in the ball). ExTimeOL: the BVP solve; ExTimeSR: the CVODE solve. "
        "Verdict: ok if the surrogate loop reaches ‖x(T)‖ ≤ robustness.success_factor·‖x0‖ and "
        "max(C, 0) ≤ max(C_OL, 0) + robustness.penetration_tolerance·r_ob².\n\n"
     << failedRowsNote(summary) << reductionNote(summary["reduction"])
     << "## Figure 2: training starts and centres\n\n![Figure 2](fig2.png)\n\n"
     << "## Figure 3: lower-left corner paths, open loop vs surrogate\n\n![Figure 3](fig3.png)\n\n"
     << coverageSection(summary["coverage"]) << "## Training\n\n"
     << "| stage | kernel | centres | from trajectories | max residual |\n|---|---|---|---|---|\n";
  for (const char* stage : {"stage1", "stage2"})
    md << "| " << stage << " | " << train[stage]["kernel"].get<std::string>() << " | "
       << train[stage]["centers"] << " | " << train[stage]["trajectories"] << " | "
       << format(train[stage]["max_residual"].get<double>(), "%.3e") << " |\n";
  md << gammaSelectionMarkdown(train);
  md << "\n## Data\n\n"
     << "- LQR stage: " << data["lqr"]["trajectories"] << " superposed trajectories, "
     << data["lqr"]["samples"] << " samples\n"
     << "- obstacle grid: " << data["obstacle"]["starts"] << " starts, "
     << data["obstacle"]["failed"] << " failed, " << data["obstacle"]["samples"] << " samples, "
     << format(data["obstacle"]["seconds"].get<double>(), "%.1f")
     << " s (cache: " << data["cache"].get<std::string>() << ")\n"
     << "- wall time of the whole run: "
     << format(summary["seconds"]["total"].get<double>(), "%.1f") << " s\n";
  writeText(dir / "report.md", md.str());
  writeText(dir / "table1.md", table1Markdown(summary["table1"]));
  writeFileAtomically((dir / "summary.json").string(),
                      [&](std::ostream& out) { out << summary.dump(2) << "\n"; }, false);
}

}  // namespace kfb::cli
