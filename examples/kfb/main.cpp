// SPDX-License-Identifier: BSD-3-Clause
// kfb — the KernelFeedback command line: drives the gripper–soft-tissue (GST) benchmark from a
// JSON config and prints machine-readable JSON summaries on stdout.
//
//   kfb config                          the full default config
//   kfb model [--config F] [--export DIR]
//   kfb lqr   [--config F] --x0 dx,dy,vx,vy
//   kfb open-loop [--config F] --x0 dx,dy,vx,vy [--no-obstacle] [--tol 1e-6] [--order 4|6]
//           [--out traj.csv]
//   kfb fit --data D --kernel linear|gauss|lingauss [--gamma g | --gamma-cv g1,g2,…]
//           [--max-centers n] [--tol t] [--rule f|p|fp] [--base S] --out S2
//   kfb closed-loop [--config F] (--surrogate S | --law lqr) --x0 dx,dy,vx,vy
//           [--reference traj.csv] [--out traj.csv] [--no-obstacle]
//   kfb data [--config F] [--out DIR] [--force] [--shard i/K]   (also under mpirun -np K)
//   kfb data merge [--config F] [--out DIR]
//   kfb train [--config F] --data DIR --out S
//   kfb reproduce [--config F] [--out results] [--force]
//   kfb robustness [--config F] [--surrogate S | --data results/data] [--out results/robustness]
//
// Exit codes: 0 success, 2 bad input (one-line message on stderr), 3 numerical failure.
#include <iostream>
#include <new>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "closed-loop-command.hpp"
#include "commands.hpp"
#include "config.hpp"
#include "distributed-data.hpp"
#include "figures.hpp"
#include "fit-command.hpp"
#include "kfb/errors.hpp"
#include "kfb/memory-limit.hpp"
#include "kfb/version.hpp"
#include "pipeline.hpp"
#include "resource-check.hpp"
#include "robustness.hpp"
#include "stage.hpp"

int main(int argc, char** argv) {
  CLI::App app{"kfb — kernel surrogates for optimal feedback control of the GST benchmark"};
  app.set_version_flag("--version", std::string(KFB_VERSION_STRING));
  app.require_subcommand(1);

  kfb::cli::Options options;
  auto add_config = [&](CLI::App* sub) {
    sub->add_option("--config", options.config_path,
                    "JSON config file (default: the benchmark of docs/benchmark.md)")
        ->check(CLI::ExistingFile);
  };

  CLI::App* config_cmd = app.add_subcommand("config", "Print the full default config as JSON");
  CLI::App* model_cmd = app.add_subcommand("model", "Assemble the GST model and summarise it");
  add_config(model_cmd);
  model_cmd->add_option("--export", options.export_dir,
                        "Write E, A, D, Q, R as Matrix Market files into this directory");
  CLI::App* lqr_cmd = app.add_subcommand("lqr", "LQR value x0ᵀPx0 of the obstacle-free problem");
  add_config(lqr_cmd);
  lqr_cmd->add_option("--x0", options.x0, "Start state dx,dy,vx,vy (or all N entries)")->required();
  CLI::App* ol_cmd = app.add_subcommand("open-loop", "Optimal open-loop trajectory (PMP BVP)");
  add_config(ol_cmd);
  ol_cmd->add_option("--x0", options.x0, "Start state dx,dy,vx,vy (or all N entries)")->required();
  ol_cmd->add_flag("--no-obstacle", options.no_obstacle, "Solve the LQ problem without penalty");
  ol_cmd
      ->add_option("--tol", options.tol,
                   "Collocation relative tolerance (docs/math/bvp-collocation.md)")
      ->check(CLI::Range(1e-12, 0.1));
  ol_cmd
      ->add_option("--order", options.order,
                   "Collocation order: 4 (3-stage Lobatto IIIA) or 6 (4-stage)")
      ->check(CLI::IsMember({4, 6}));
  ol_cmd->add_option("--out", options.out_csv,
                     "Write t, x, p, u on the 0.01 grid as CSV (only if the solve converged)");
  ol_cmd->add_flag("--write-failed", options.write_failed,
                   "Write the --out CSV even if the solve did not converge");
  ol_cmd
      ->add_option("--max-nodes", options.max_nodes,
                   "Collocation mesh cap (default 5000); reaching it is a failure (exit 3)")
      ->check(CLI::Range(3, 10000000));

  kfb::cli::FitOptions fit;
  CLI::App* fit_cmd = app.add_subcommand("fit", "Fit one VKOGA surrogate stage to a sample set");
  fit_cmd->add_option("--data", fit.data, "Sample set: .kfbd (binary) or .csv")
      ->required()
      ->check(CLI::ExistingFile);
  fit_cmd->add_option("--kernel", fit.kernel, "linear, gauss or lingauss")
      ->check(CLI::IsMember({"linear", "gauss", "lingauss"}));
  auto* gamma = fit_cmd->add_option("--gamma", fit.gamma, "Kernel width in exp(-gamma r^2)");
  fit_cmd->add_option("--gamma-cv", fit.gamma_cv, "Choose gamma from this grid by k-fold CV")
      ->delimiter(',')
      ->excludes(gamma);
  fit_cmd->add_option("--folds", fit.folds, "Cross-validation folds (by trajectory)")
      ->check(CLI::Range(2, 1000));
  fit_cmd->add_option("--max-centers", fit.max_centers, "Centre budget")
      ->check(CLI::Range(1LL, 100000000LL));
  fit_cmd->add_option("--tol", fit.tol, "Stop when max ||residual||_2 <= tol")
      ->check(CLI::Range(0.0, 1e300));
  fit_cmd->add_option("--power-tol", fit.power_tol, "Stop when max P^2 <= power_tol max k(x,x)")
      ->check(CLI::Range(0.0, 1.0));
  fit_cmd->add_option("--reg", fit.regularization, "Regularisation lambda >= 0")
      ->check(CLI::Range(0.0, 1e300));
  fit_cmd->add_option("--rule", fit.rule, "Greedy rule: f, p or fp")
      ->check(CLI::IsMember({"f", "p", "fp"}));
  fit_cmd
      ->add_option("--base", fit.base, "Fit the residual of this surrogate (its stages are kept)")
      ->check(CLI::ExistingFile);
  fit_cmd->add_option("--out", fit.out, "Surrogate file to write")->required();
  fit_cmd->add_option("--history", fit.history_csv, "Write per-step residual and power as CSV");
  fit_cmd->add_option("--threads", fit.threads, "Threads (0: all cores)")
      ->check(CLI::Range(0, 1024));

  kfb::cli::ClosedLoopCommandOptions closed;
  CLI::App* cl_cmd =
      app.add_subcommand("closed-loop", "Simulate the GST model under a feedback law (CVODE)");
  cl_cmd->add_option("--config", closed.config_path, "JSON config file")->check(CLI::ExistingFile);
  auto* surrogate_opt =
      cl_cmd->add_option("--surrogate", closed.surrogate, "Surrogate file (.kfbs)")
          ->check(CLI::ExistingFile);
  cl_cmd->add_option("--law", closed.law, "Built-in law instead of a surrogate: lqr")
      ->excludes(surrogate_opt);
  cl_cmd->add_option("--x0", closed.x0, "Start state dx,dy,vx,vy (or all N entries)")->required();
  cl_cmd->add_option("--reference", closed.reference, "Trajectory CSV for the L2 error")
      ->check(CLI::ExistingFile);
  cl_cmd->add_option("--out", closed.out_csv, "Write t, x, u on the 0.01 grid as CSV");
  cl_cmd->add_flag("--no-obstacle", closed.no_obstacle, "Cost without the obstacle penalty");
  cl_cmd->add_option("--rtol", closed.rel_tol, "CVODE relative tolerance")
      ->check(CLI::Range(1e-14, 1e-1));
  cl_cmd->add_option("--atol", closed.abs_tol, "CVODE absolute tolerance")
      ->check(CLI::Range(1e-16, 1.0));
  cl_cmd->add_option("--method", closed.method, "bdf or adams")
      ->check(CLI::IsMember({"bdf", "adams"}));

  kfb::cli::PipelineOptions pipeline;
  CLI::App* data_cmd = app.add_subcommand("data", "Offline data: LQR stage and obstacle grid");
  CLI::App* train_cmd = app.add_subcommand("train", "Two-stage surrogate from kfb data's output");
  CLI::App* repro_cmd =
      app.add_subcommand("reproduce", "The whole pipeline: Table 1, Figures 2-3, report");
  for (CLI::App* sub : {data_cmd, train_cmd, repro_cmd})
    sub->add_option("--config", pipeline.config_path, "JSON config file")->check(CLI::ExistingFile);
  data_cmd->add_option("--out", pipeline.out, "Directory (default results/data)");
  data_cmd->add_flag("--force", pipeline.force, "Recompute even if the cache matches");
  for (CLI::App* sub : {data_cmd, train_cmd, repro_cmd})
    sub->add_flag("--allow-failures", pipeline.allow_failures,
                  "Accept failed training solves (train on the others) instead of exit 3");
  std::string shard;
  data_cmd->add_option("--shard", shard,
                       "Solve only shard i of K of the obstacle grid into DIR/parts (job arrays; "
                       "then kfb data merge)");
  CLI::App* merge_cmd =
      data_cmd->add_subcommand("merge", "Merge the shards' parts into the data set");
  merge_cmd->add_option("--config", pipeline.config_path, "JSON config file")
      ->check(CLI::ExistingFile);
  merge_cmd->add_option("--out", pipeline.out, "Directory (default results/data)");
  train_cmd->add_option("--data", pipeline.data_dir, "Directory written by kfb data")
      ->required()
      ->check(CLI::ExistingDirectory);
  train_cmd->add_option("--out", pipeline.out, "Surrogate file to write")->required();
  repro_cmd->add_option("--out", pipeline.out, "Directory (default results)");
  repro_cmd->add_flag("--force", pipeline.force, "Recompute the data even if cached");

  kfb::cli::RobustnessOptions robust;
  CLI::App* robust_cmd = app.add_subcommand(
      "robustness", "Closed loop under force pulses, model mismatch and noise, vs LQR");
  robust_cmd->add_option("--config", robust.config_path, "JSON config file")
      ->check(CLI::ExistingFile);
  robust_cmd
      ->add_option("--surrogate", robust.surrogate,
                   "Surrogate file (default: train it like kfb train)")
      ->check(CLI::ExistingFile);
  robust_cmd->add_option("--data", robust.data_dir,
                         "Data cache for training (default results/data, shared with reproduce)");
  robust_cmd->add_option("--out", robust.out, "Directory (default results/robustness)");
  robust_cmd->add_flag("--allow-failures", robust.allow_failures,
                       "Train even if some training solves failed");

  std::string max_memory;
  for (CLI::App* sub : {model_cmd, lqr_cmd, ol_cmd, fit_cmd, cl_cmd, data_cmd, merge_cmd, train_cmd,
                        repro_cmd, robust_cmd})
    sub->add_option("--max-memory", max_memory,
                    "Refuse work that needs more memory than this (bytes, or with k/M/G/T: 8G); "
                    "default: the available memory");

  // CLI11 reports an unknown command only as a missing subcommand; name it instead.
  if (argc > 1 && argv[1][0] != '-') {
    const std::string command = argv[1];
    if (command != "config" && command != "model" && command != "lqr" && command != "open-loop" &&
        command != "fit" && command != "closed-loop" && command != "data" && command != "train" &&
        command != "reproduce" && command != "robustness") {
      std::cerr << "kfb: unknown command '" << command
                << "' (expected config, model, lqr, open-loop, fit, closed-loop, data, train, "
                   "reproduce or robustness)\n";
      return 2;
    }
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

  try {
    if (!max_memory.empty()) kfb::setMemoryLimit(kfb::cli::parseMemorySize(max_memory));
    nlohmann::json out;
    if (config_cmd->parsed()) out = kfb::cli::runConfig();
    if (model_cmd->parsed()) out = kfb::cli::runModel(options);
    if (lqr_cmd->parsed()) out = kfb::cli::runLqr(options);
    if (ol_cmd->parsed()) out = kfb::cli::runOpenLoop(options);
    if (fit_cmd->parsed()) out = kfb::cli::runFit(fit);
    if (cl_cmd->parsed()) out = kfb::cli::runClosedLoop(closed);
    if (data_cmd->parsed()) {
      if (merge_cmd->parsed())
        out = kfb::cli::runDataMerge(pipeline);
      else if (!shard.empty())
        out = kfb::cli::runDataShard(pipeline, kfb::cli::Shard::parse(shard));
      else if (kfb::cli::launchedByMpi())
        out = kfb::cli::runDataMpi(pipeline);  // null on ranks other than 0
      else
        out = kfb::cli::runData(pipeline);
      if (out.is_null()) return 0;
    }
    if (train_cmd->parsed()) out = kfb::cli::runTrain(pipeline);
    if (repro_cmd->parsed()) {
      out = kfb::cli::runReproduce(pipeline);
      std::cerr << kfb::cli::table1Markdown(out["table1"]);
      // A failed row is a result, not an error of the command: warned about, exit code 0.
      for (const auto& row : out["table1"])
        if (!row["success"].get<bool>())
          std::cerr << "kfb: warning: Table 1 row " << row["start"].get<std::string>()
                    << (row["obstacle"].get<bool>() ? " with" : " without")
                    << " obstacle failed: " << kfb::cli::failedRowReason(row) << "\n";
    }
    if (robust_cmd->parsed()) {
      out = kfb::cli::runRobustness(robust);
      std::cerr << kfb::cli::robustnessMarkdown(out);
    }
    std::cout << out.dump(2) << "\n";
    if (out.is_object() && out.contains(kfb::cli::kFailureKey)) {
      std::cerr << "kfb: numerical failure: " << out[kfb::cli::kFailureKey].get<std::string>()
                << "\n";
      return 3;
    }
    return 0;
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
    std::cerr << "kfb: numerical failure: out of memory in " << kfb::cli::Stage::current()
              << " (try a smaller config, or more memory)\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "kfb: internal error: " << e.what() << "\n";
    return 1;
  }
}
