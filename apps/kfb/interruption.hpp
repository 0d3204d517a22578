// SPDX-License-Identifier: BSD-3-Clause
// SIGINT and SIGTERM for kfb's long offline work: the first signal asks the checkpointed batches
// to stop handing out solves (OpenLoopCheckpoint::stopRequested); the running solves get a
// second to finish and be saved, then kfb exits 130 / 143 with one line saying what is saved
// and how to resume. A second signal exits at once. Outside a checkpointed batch the first
// signal exits at once too (every cache kfb writes is written atomically).
#ifndef KFB_CLI_INTERRUPTION_HPP_
#define KFB_CLI_INTERRUPTION_HPP_

#include <functional>
#include <string>

namespace kfb::cli::interruption {

/// Installs the handlers and the watchdog thread (once per process; later calls do nothing).
void install();
/// Whether a signal arrived.
bool requested();
/// 128 + the signal's number (130 for SIGINT, 143 for SIGTERM); 0 if none arrived.
int exitCode();

/// While one lives, a checkpointed batch runs: a signal gives its running solves a second, and
/// the exit line reports `saved()` ("57 of 130 starts saved in results/data/parts").
class Grace {
 public:
  explicit Grace(std::function<std::string()> saved);
  ~Grace();
  Grace(const Grace&) = delete;
  Grace& operator=(const Grace&) = delete;
};

/// Prints the exit line for work stopped by a signal (`what`: the kfb::Interrupted message)
/// and returns the exit code. If the watchdog is already exiting, waits for it instead.
int exitInterrupted(const std::string& what);

}  // namespace kfb::cli::interruption

#endif  // KFB_CLI_INTERRUPTION_HPP_
