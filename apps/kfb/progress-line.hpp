// SPDX-License-Identifier: BSD-3-Clause
// A progress line on stderr for long work, only when stderr is a terminal (so logs and JSON
// consumers never see it): "label  k/n  12%  3.4 s, ~25 s left", redrawn in place. The label
// also names the current Stage.
#ifndef KFB_CLI_PROGRESS_LINE_HPP_
#define KFB_CLI_PROGRESS_LINE_HPP_

#include <chrono>
#include <functional>
#include <string>

#include "stage.hpp"

namespace kfb::cli {

class ProgressLine {
 public:
  /// Sees every update (label, done, total) whether or not stderr is a terminal: how the Python
  /// module's progress callbacks hear of the pipeline. Set it while no work runs.
  using Observer = std::function<void(const std::string& label, long long done, long long total)>;
  static void setObserver(Observer observer);

  explicit ProgressLine(std::string label);
  ~ProgressLine();  ///< ends the line (if one was drawn)
  ProgressLine(const ProgressLine&) = delete;
  ProgressLine& operator=(const ProgressLine&) = delete;

  /// Redraws at most ten times a second (and always at done == total).
  void update(long long done, long long total);
  /// Starts a new label (e.g. the next stage) on a fresh line.
  void relabel(std::string label);
  /// update() under `label`, relabelling first if it differs from the current one.
  void update(const std::string& label, long long done, long long total);
  /// Redraws with a free text instead of a count ("sign iteration 3, change 0.12").
  void status(const std::string& text);

 private:
  using Clock = std::chrono::steady_clock;
  void draw(const std::string& text, bool force);
  std::string label_;
  Stage stage_;
  bool enabled_, drawn_ = false;
  Clock::time_point start_, last_draw_;
};

}  // namespace kfb::cli

#endif  // KFB_CLI_PROGRESS_LINE_HPP_
