// SPDX-License-Identifier: BSD-3-Clause
// Runs the real kfb binary (KFB_CLI_PATH) with its output captured in files of a directory.
#ifndef KFB_TEST_CLI_RUNNER_HPP_
#define KFB_TEST_CLI_RUNNER_HPP_

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

namespace kfb_test {

struct CliResult {
  int exit_code;
  std::string out, err;
  long max_rss_kb = 0;  ///< peak resident memory of the process (runKfb only)
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `kfb <args>` with stdout and stderr captured in `dir`, stdin from /dev/null, and its peak
/// resident memory (wait4's rusage of the shell, which covers the process it ran).
inline CliResult runKfb(const std::string& kfb,
                        const std::string& args,
                        const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd =
      "exec '" + kfb + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return {-1, "", "fork/wait failed", 0};
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err), usage.ru_maxrss};
}

}  // namespace kfb_test

#endif  // KFB_TEST_CLI_RUNNER_HPP_
