// SPDX-License-Identifier: BSD-3-Clause
// kfb — the KernelFeedback command line: drives the gripper–soft-tissue (GST) benchmark from a
// JSON config and prints machine-readable JSON summaries on stdout. `kfb --help` lists the
// commands, `kfb COMMAND --help` their options; README.md and docs/ explain them.
//
// Exit codes: 0 success, 2 bad input (one-line message on stderr), 3 numerical failure,
// 130 / 143 stopped by SIGINT / SIGTERM (what was finished is saved: kfb/interruption.hpp).
#include <functional>
#include <iostream>
#if defined(__GLIBC__)
#include <malloc.h>
#endif
#include <new>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "closed-loop-command.hpp"
#include "commands.hpp"
#include "config.hpp"
#include "coverage.hpp"
#include "distributed-data.hpp"
#include "figures.hpp"
#include "fit-command.hpp"
#include "interruption.hpp"
#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/version.hpp"
#include "pipeline.hpp"
#include "reduce-command.hpp"
#include "resource-check.hpp"
#include "robustness.hpp"
#include "stage.hpp"

namespace {

using json = nlohmann::json;
using namespace kfb::cli;

/// One command of kfb: its name (spelled only here), its help line, whether it reads a config,
/// its own options, and what it runs once they are parsed.
struct Command {
  std::string name, help;
  bool reads_config;
  std::function<void(CLI::App&)> add_options;
  std::function<json()> run;
};

/// What every command shares: the config path and the memory limit.
struct CommonOptions {
  std::string config_path, max_memory;
  void addTo(CLI::App& sub, bool reads_config) {
    if (reads_config)
      sub.add_option("--config", config_path,
                     "JSON config file (default: the benchmark of docs/benchmark.md)")
          ->check(CLI::ExistingFile);
    sub.add_option("--max-memory", max_memory,
                   "Refuse work that needs more memory than this (bytes, or with k/M/G/T: 8G); "
                   "default: the available memory");
  }
};

void addStartOption(CLI::App& sub, std::string& x0) {
  sub.add_option("--x0", x0, "Start state dx,dy,vx,vy (or all N entries)")->required();
}

void addOpenLoopOptions(CLI::App& sub, Options& o) {
  addStartOption(sub, o.x0);
  sub.add_flag("--no-obstacle", o.no_obstacle, "Solve the LQ problem without penalty");
  sub.add_option("--tol", o.tol, "Collocation relative tolerance (docs/math/bvp-collocation.md)")
      ->check(CLI::Range(1e-12, 0.1));
  sub.add_option("--order", o.order, "Collocation order: 4 (3-stage Lobatto IIIA) or 6 (4-stage)")
      ->check(CLI::IsMember({4, 6}));
  sub.add_option("--out", o.out_csv,
                 "Write t, x, p, u on the 0.01 grid as CSV (only if the solve converged)");
  sub.add_flag("--write-failed", o.write_failed,
               "Write the --out CSV even if the solve did not converge");
  sub.add_option("--max-nodes", o.max_nodes,
                 "Collocation mesh cap (default 5000); reaching it is a failure (exit 3)")
      ->check(CLI::Range(3, 10000000));
  sub.add_flag("--all-strategies", o.all_strategies,
               "Try every strategy (beta continuation, start homotopy from the start at rest and "
               "from each --anchor) and keep the cheapest; the JSON lists each as a local "
               "optimum, and with --out each converged one is written to <out>.optimum-<k>.csv");
  sub.add_option("--threads", o.threads,
                 "Threads of the solve (0: all cores): the Newton matrix is eliminated from both "
                 "ends at once on two; the result is the same for any count")
      ->check(CLI::Range(0, 1024));
  sub.add_option("--anchor", o.anchors,
                 "A further anchor of the start homotopy (as --x0; repeatable): a start whose "
                 "optimum is in the homotopy class wanted, e.g. below the ball");
}

void addFitOptions(CLI::App& sub, FitOptions& fit) {
  sub.add_option("--data", fit.data, "Sample set: .kfbd (binary) or .csv")
      ->required()
      ->check(CLI::ExistingFile);
  sub.add_option("--kernel", fit.kernel, "linear, gauss or lingauss")
      ->check(CLI::IsMember({"linear", "gauss", "lingauss"}));
  auto* gamma = sub.add_option("--gamma", fit.gamma, "Kernel width in exp(-gamma r^2)");
  sub.add_option("--gamma-cv", fit.gamma_cv, "Choose gamma from this grid by k-fold CV")
      ->delimiter(',')
      ->excludes(gamma);
  sub.add_option("--folds", fit.folds, "Cross-validation folds (by trajectory)")
      ->check(CLI::Range(2, 1000));
  sub.add_option("--max-centers", fit.max_centers, "Centre budget")
      ->check(CLI::Range(1LL, 100000000LL));
  sub.add_option("--tol", fit.tol, "Stop when max ||residual||_2 <= tol")
      ->check(CLI::Range(0.0, 1e300));
  sub.add_option("--power-tol", fit.power_tol, "Stop when max P^2 <= power_tol max k(x,x)")
      ->check(CLI::Range(0.0, 1.0));
  sub.add_option("--reg", fit.regularization, "Regularisation lambda >= 0")
      ->check(CLI::Range(0.0, 1e300));
  sub.add_option("--rule", fit.rule, "Greedy rule: f, p or fp")
      ->check(CLI::IsMember({"f", "p", "fp"}));
  sub.add_option("--base", fit.base, "Fit the residual of this surrogate (its stages are kept)")
      ->check(CLI::ExistingFile);
  sub.add_option("--out", fit.out, "Surrogate file to write")->required();
  sub.add_option("--history", fit.history_csv, "Write per-step residual and power as CSV");
  sub.add_option("--threads", fit.threads, "Threads (0: all cores)")->check(CLI::Range(0, 1024));
}

void addClosedLoopOptions(CLI::App& sub, ClosedLoopCommandOptions& closed) {
  auto* surrogate = sub.add_option("--surrogate", closed.surrogate, "Surrogate file (.kfbs)")
                        ->check(CLI::ExistingFile);
  sub.add_option("--law", closed.law, "Built-in law instead of a surrogate: lqr")
      ->excludes(surrogate);
  addStartOption(sub, closed.x0);
  sub.add_option("--reference", closed.reference, "Trajectory CSV for the L2 error")
      ->check(CLI::ExistingFile);
  sub.add_option("--out", closed.out_csv, "Write t, x, u on the 0.01 grid as CSV");
  sub.add_flag("--no-obstacle", closed.no_obstacle, "Cost without the obstacle penalty");
  sub.add_flag("--replan", closed.replan,
               "With --surrogate: replan online where the surrogate's data end "
               "(coverage.replanning settings; docs/coverage.md)")
      ->needs(surrogate);
  sub.add_option("--rtol", closed.rel_tol, "CVODE relative tolerance")
      ->check(CLI::Range(1e-14, 1e-1));
  sub.add_option("--atol", closed.abs_tol, "CVODE absolute tolerance")
      ->check(CLI::Range(1e-16, 1.0));
  sub.add_option("--method", closed.method, "bdf or adams")->check(CLI::IsMember({"bdf", "adams"}));
  sub.add_option("--newton-solver", closed.newton_solver,
                 "BDF's Newton systems: dense, krylov (sparse LU + GMRES) or auto (by N)")
      ->check(CLI::IsMember({"auto", "dense", "krylov"}));
}

void addAllowFailures(CLI::App& sub, bool& allow) {
  sub.add_flag("--allow-failures", allow,
               "Accept failed training solves (train on the others) instead of exit 3");
}

// kfb reproduce shows Table 1 on stderr and warns once per failed row: a failed row is a
// result, not an error of the command (exit code 0).
json reproduce(const PipelineOptions& pipeline) {
  json out = runReproduce(pipeline);
  std::cerr << table1Markdown(out["table1"]);
  for (const auto& row : out["table1"])
    if (!row["success"].get<bool>())
      std::cerr << "kfb: warning: Table 1 row " << row["start"].get<std::string>()
                << (row["obstacle"].get<bool>() ? " with" : " without")
                << " obstacle failed: " << failedRowReason(row) << "\n";
  return out;
}

// CLI11 reports an unknown command only as a missing subcommand; name it instead.
bool isKnownCommand(const std::vector<Command>& commands, const std::string& name) {
  for (const auto& c : commands)
    if (c.name == name) return true;
  return false;
}

std::string commandList(const std::vector<Command>& commands) {
  std::string list;
  for (std::size_t k = 0; k < commands.size(); ++k)
    list += (k == 0 ? "" : k + 1 == commands.size() ? " or " : ", ") + commands[k].name;
  return list;
}

// The commands whose open-loop batches are checkpointed: a signal lets them save and stop.
bool solvesBatches(const std::string& command) {
  for (const char* name : {"data", "train", "reproduce", "robustness", "coverage"})
    if (command == name) return true;
  return false;
}

int printResult(const json& out) {
  if (out.is_null()) return 0;  // kfb data on an MPI rank other than 0
  std::cout << out.dump(2) << "\n";
  if (out.is_object() && out.contains(kFailureKey)) {
    std::cerr << "kfb: numerical failure: " << out[kFailureKey].get<std::string>() << "\n";
    return 3;
  }
  return 0;
}

// Runs the parsed command and maps the library's errors to the exit codes.
int runReportingErrors(const std::function<json()>& run) {
  try {
    return printResult(run());
  } catch (const kfb::Interrupted& e) {
    return interruption::exitInterrupted(e.what());
  } catch (const kfb::InvalidArgument& e) {
    std::cerr << "kfb: " << e.what() << "\n";
    return 2;
  } catch (const kfb::FileError& e) {
    std::cerr << "kfb: " << e.what() << "\n";
    return 2;
  } catch (const kfb::NumericalError& e) {
    std::cerr << "kfb: numerical failure: " << e.what() << "\n";
    return 3;
  } catch (const std::bad_alloc&) {
    // A step whose size was not estimated beforehand (checkResources) ran out of memory.
    std::cerr << "kfb: numerical failure: out of memory in " << Stage::current()
              << " (try a smaller config, or more memory)\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "kfb: internal error: " << e.what() << "\n";
    return 1;
  }
}

// Large buffers (the collocation's factor storage, the training's matrices) from the heap, and
// kept there when freed: glibc would map each one afresh and unmap it on free, so that every
// step of a β continuation faults its factor storage in again, a page at a time (a fault is
// several µs in a VM). Measured on a cold `kfb open-loop` from x0,1: 0.23 s → 0.17 s
// (docs/math/bvp-collocation.md §5). Buffers beyond 64 MB are still mapped (VKOGA's basis
// asks for huge pages on them); free memory above 256 MB is still returned.
void keepLargeBuffersInTheHeap() {
#if defined(__GLIBC__)
  mallopt(M_MMAP_THRESHOLD, 64 << 20);
  mallopt(M_TRIM_THRESHOLD, 256 << 20);
#endif
}

}  // namespace

int main(int argc, char** argv) {
  keepLargeBuffersInTheHeap();
  CLI::App app{"kfb — kernel surrogates for optimal feedback control of the GST benchmark"};
  app.set_version_flag("--version", std::string(KFB_VERSION_STRING));
  app.require_subcommand(1);

  CommonOptions common;
  Options basic;
  FitOptions fit;
  ClosedLoopCommandOptions closed;
  PipelineOptions pipeline;
  RobustnessOptions robust;
  CoverageOptions coverage;
  ReduceOptions reduce;
  std::string shard;
  bool data_status = false;
  CLI::App* merge = nullptr;
  auto withConfig = [&](auto& options) -> auto& {
    options.config_path = common.config_path;
    return options;
  };

  const std::vector<Command> commands = {
      {"config", "Print the full default config as JSON", false, [](CLI::App&) {}, runConfig},
      {"model", "Assemble the GST model and summarise it", true,
       [&](CLI::App& c) {
         c.add_option("--export", basic.export_dir,
                      "Write E, A, D, Q, R as Matrix Market files into this directory");
       },
       [&] { return runModel(withConfig(basic)); }},
      {"reduce", "Craig-Bampton reduction of the model: error indicator, frequencies, LQR values",
       true,
       [&](CLI::App& c) {
         c.add_option("--modes", reduce.modes,
                      "Fixed-interface modes kept, one reduction each (0 to the body's free "
                      "dofs; default 20)")
             ->delimiter(',');
         c.add_option("--open-loop", reduce.open_loop,
                      "Open-loop solves with the obstacle from x0,1-x0,3: 'reduced' on each "
                      "reduction, 'compare' also on the full model (their reference; long on "
                      "fine meshes)");
       },
       [&] { return runReduce(withConfig(reduce)); }},
      {"lqr", "LQR value x0ᵀPx0 of the obstacle-free problem", true,
       [&](CLI::App& c) { addStartOption(c, basic.x0); },
       [&] { return runLqr(withConfig(basic)); }},
      {"open-loop", "Optimal open-loop trajectory (PMP BVP)", true,
       [&](CLI::App& c) { addOpenLoopOptions(c, basic); },
       [&] { return runOpenLoop(withConfig(basic)); }},
      {"fit", "Fit one VKOGA surrogate stage to a sample set", false,
       [&](CLI::App& c) { addFitOptions(c, fit); }, [&] { return runFit(fit); }},
      {"closed-loop", "Simulate the GST model under a feedback law (CVODE)", true,
       [&](CLI::App& c) { addClosedLoopOptions(c, closed); },
       [&] { return runClosedLoop(withConfig(closed)); }},
      {"data", "Offline data: LQR stage and obstacle grid", true,
       [&](CLI::App& c) {
         c.add_option("--out", pipeline.out, "Directory (default results/data)");
         c.add_flag("--force", pipeline.force, "Recompute even if the cache matches");
         addAllowFailures(c, pipeline.allow_failures);
         c.add_option("--shard", shard,
                      "Solve only shard i of K of the obstacle grid into DIR/parts (job arrays; "
                      "then kfb data merge)");
         c.add_flag("--status", data_status,
                    "Say how many of the config's solves are saved in DIR and how many missing");
         c.add_flag("--keep-parts", pipeline.keep_parts,
                    "Keep DIR/parts (one file pair per solve) once the data set is written");
         merge = c.add_subcommand("merge", "Merge the shards' parts into the data set");
         common.addTo(*merge, true);
         merge->add_option("--out", pipeline.out, "Directory (default results/data)");
         merge->add_flag("--keep-parts", pipeline.keep_parts,
                         "Keep DIR/parts once the data set is written");
       },
       [&] {
         withConfig(pipeline);
         if (data_status) return dataStatus(pipeline);
         if (merge->parsed()) return runDataMerge(pipeline);
         if (!shard.empty()) return runDataShard(pipeline, Shard::parse(shard));
         if (launchedByMpi()) return runDataMpi(pipeline);  // null on ranks other than 0
         return runData(pipeline);
       }},
      {"train", "Two-stage surrogate from kfb data's output", true,
       [&](CLI::App& c) {
         c.add_option("--data", pipeline.data_dir, "Directory written by kfb data")
             ->required()
             ->check(CLI::ExistingDirectory);
         c.add_option("--out", pipeline.out, "Surrogate file to write")->required();
         addAllowFailures(c, pipeline.allow_failures);
       },
       [&] { return runTrain(withConfig(pipeline)); }},
      {"reproduce", "The whole pipeline: Table 1, Figures 2-3, report", true,
       [&](CLI::App& c) {
         c.add_option("--out", pipeline.out, "Directory (default results)");
         c.add_flag("--force", pipeline.force, "Recompute the data even if cached");
         addAllowFailures(c, pipeline.allow_failures);
       },
       [&] { return reproduce(withConfig(pipeline)); }},
      {"robustness", "Closed loop under force pulses, model mismatch and noise, vs LQR", true,
       [&](CLI::App& c) {
         c.add_option("--surrogate", robust.surrogate,
                      "Surrogate file (default: train it like kfb train)")
             ->check(CLI::ExistingFile);
         c.add_option("--data", robust.data_dir,
                      "Data cache for training (default results/data, shared with reproduce)");
         c.add_option("--out", robust.out, "Directory (default results/robustness)");
         addAllowFailures(c, robust.allow_failures);
       },
       [&] {
         json out = runRobustness(withConfig(robust));
         std::cerr << robustnessMarkdown(out);
         return out;
       }},
      {"coverage", "Surrogate and LQR laws from seeded moving starts vs the open-loop optima", true,
       [&](CLI::App& c) {
         c.add_option("--surrogate", coverage.surrogate,
                      "Surrogate file (default: train it like kfb train)")
             ->check(CLI::ExistingFile);
         c.add_option("--data", coverage.data_dir,
                      "Data cache for training (default results/data, shared with reproduce)");
         c.add_option("--out", coverage.out, "Directory (default results/coverage)");
         addAllowFailures(c, coverage.allow_failures);
       },
       [&] {
         json out = runCoverage(withConfig(coverage));
         std::cerr << coverageMarkdown(out);
         return out;
       }},
  };

  for (const Command& command : commands) {
    CLI::App* sub = app.add_subcommand(command.name, command.help);
    common.addTo(*sub, command.reads_config);
    command.add_options(*sub);
  }
  if (argc > 1 && argv[1][0] != '-' && !isKnownCommand(commands, argv[1])) {
    std::cerr << "kfb: unknown command '" << argv[1] << "' (expected " << commandList(commands)
              << ")\n";
    return 2;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "kfb: " << e.what() << " (see kfb --help)\n";
    return 2;
  }
  for (const Command& command : commands)
    if (app.got_subcommand(command.name))
      return runReportingErrors([&] {
        if (!common.max_memory.empty()) kfb::setMemoryLimit(parseMemorySize(common.max_memory));
        if (solvesBatches(command.name)) interruption::install();
        return command.run();
      });
  return 2;  // unreachable: require_subcommand(1)
}
