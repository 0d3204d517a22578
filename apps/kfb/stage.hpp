// SPDX-License-Identifier: BSD-3-Clause
// What the command is doing now, for the one message that cannot say it otherwise: running out
// of memory (std::bad_alloc) in a step whose size was not estimated beforehand.
#ifndef KFB_CLI_STAGE_HPP_
#define KFB_CLI_STAGE_HPP_

#include <string>

namespace kfb::cli {

/// Names the current stage while it lives (nested stages restore the outer one).
class Stage {
 public:
  explicit Stage(std::string name);
  ~Stage();
  Stage(const Stage&) = delete;
  Stage& operator=(const Stage&) = delete;

  /// Renames this stage (e.g. the next step of the same loop).
  void rename(std::string name);
  /// The innermost live stage's name ("starting" before any).
  static std::string current();

 private:
  std::string previous_;
};

}  // namespace kfb::cli

#endif  // KFB_CLI_STAGE_HPP_
