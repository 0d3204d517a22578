// SPDX-License-Identifier: BSD-3-Clause
// Runs the real kfb binary (KFB_CLI_PATH) with its output captured in files of a directory.
#ifndef KFB_TEST_CLI_RUNNER_HPP_
#define KFB_TEST_CLI_RUNNER_HPP_

#include <sys/wait.h>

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
  nlohmann::json json() const { return nlohmann::json::parse(out); }
};

inline std::string slurp(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

/// `kfb <args>` with stdout and stderr captured in `dir`, stdin from /dev/null.
inline CliResult runKfb(const std::string& kfb,
                        const std::string& args,
                        const std::filesystem::path& dir) {
  const std::filesystem::path out = dir / "stdout", err = dir / "stderr";
  const std::string cmd =
      "'" + kfb + "' " + args + " >'" + out.string() + "' 2>'" + err.string() + "' </dev/null";
  const int status = std::system(cmd.c_str());
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, slurp(out), slurp(err)};
}

}  // namespace kfb_test

#endif  // KFB_TEST_CLI_RUNNER_HPP_
