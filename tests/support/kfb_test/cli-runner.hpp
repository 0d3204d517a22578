// SPDX-License-Identifier: BSD-3-Clause
// Runs the real kfb binary (KFB_CLI_PATH) with its output captured in files of a directory.
#ifndef KFB_TEST_CLI_RUNNER_HPP_
#define KFB_TEST_CLI_RUNNER_HPP_

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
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

/// Starts `kfb <args>` with stdout and stderr going to `dir`/stdout and `dir`/stderr, stdin from
/// /dev/null; returns its pid (the shell execs kfb), or −1.
inline pid_t spawnKfb(const std::string& kfb,
                      const std::string& args,
                      const std::filesystem::path& dir) {
  const std::string cmd = "exec '" + kfb + "' " + args + " >'" + (dir / "stdout").string() +
                          "' 2>'" + (dir / "stderr").string() + "' </dev/null";
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::execl("/bin/sh", "sh", "-c", cmd.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

/// What a spawned kfb left: its exit code (or −signal if a signal killed it) and output.
inline CliResult finishedKfb(int status, const std::filesystem::path& dir, long max_rss_kb = 0) {
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status), slurp(dir / "stdout"),
          slurp(dir / "stderr"), max_rss_kb};
}

/// `kfb <args>` with stdout and stderr captured in `dir`, stdin from /dev/null, and its peak
/// resident memory (wait4's rusage of the shell, which covers the process it ran).
inline CliResult runKfb(const std::string& kfb,
                        const std::string& args,
                        const std::filesystem::path& dir) {
  const pid_t pid = spawnKfb(kfb, args, dir);
  int status = 0;
  struct rusage usage {};
  if (pid < 0 || ::wait4(pid, &status, 0, &usage) != pid) return {-1, "", "fork/wait failed", 0};
  return finishedKfb(status, dir, usage.ru_maxrss);
}

/// `kfb <args>` as runKfb, sent `signal` once `ready()` is true (polled every 10 ms while it
/// runs). The exit code is the process's own, or −signal if the signal killed it.
template <typename Ready>
CliResult runKfbSignalled(const std::string& kfb,
                          const std::string& args,
                          const std::filesystem::path& dir,
                          Ready ready,
                          int signal) {
  const pid_t pid = spawnKfb(kfb, args, dir);
  if (pid < 0) return {-1, "", "fork failed", 0};
  int status = 0;
  bool sent = false;
  for (;;) {
    const pid_t done = ::waitpid(pid, &status, sent ? 0 : WNOHANG);
    if (done == pid) break;
    if (done < 0) return {-1, "", "wait failed", 0};
    if (!sent && ready()) {
      ::kill(pid, signal);
      sent = true;
    } else {
      ::usleep(10000);
    }
  }
  return finishedKfb(status, dir);
}

}  // namespace kfb_test

#endif  // KFB_TEST_CLI_RUNNER_HPP_
