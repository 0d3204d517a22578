// SPDX-License-Identifier: BSD-3-Clause
#include "gnuplot.hpp"

#include <cstdio>
#include <cstdlib>

#include "kfb/io/atomic-file.hpp"

namespace kfb::cli {

void writeText(const std::filesystem::path& path, const std::string& text) {
  writeFileAtomically(
      path.string(), [&](std::ostream& out) { out << text; }, false);
}

bool haveGnuplot() { return std::system("command -v gnuplot >/dev/null 2>&1") == 0; }

std::string runGnuplot(const std::filesystem::path& dir, const std::string& script) {
  const std::string cmd = "cd '" + dir.string() + "' && gnuplot '" + script + "' 2>&1";
  FILE* pipe = ::popen(cmd.c_str(), "r");
  if (!pipe) return "cannot start gnuplot";
  std::string output;
  char buffer[256];
  while (std::fgets(buffer, sizeof buffer, pipe)) output += buffer;
  const int status = ::pclose(pipe);
  return status == 0 ? std::string() : "gnuplot failed: " + output;
}

std::string renderPng(const std::filesystem::path& dir,
                      const std::string& script,
                      const std::string& png) {
  if (!haveGnuplot()) return "not written: gnuplot is not installed (apt-get install gnuplot-nox)";
  const std::string error = runGnuplot(dir, script);
  return error.empty() ? png : "not written: " + error;
}

}  // namespace kfb::cli
