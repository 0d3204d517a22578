// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/read-file.hpp"

#include <fstream>
#include <sstream>

#include "kfb/errors.hpp"

namespace kfb {

std::string readFile(const std::string& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw FileError("cannot open " + what + " '" + path + "'");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw FileError("cannot read " + what + " '" + path + "'");
  return text.str();
}

}  // namespace kfb
