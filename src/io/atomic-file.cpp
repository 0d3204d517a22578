// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/atomic-file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>

#include "kfb/errors.hpp"

namespace kfb {

void writeFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& body,
                         bool binary) {
  const std::filesystem::path target(path);
  // Same directory as the target, so that the rename cannot cross file systems.
  std::filesystem::path temporary = target;
  temporary += ".tmp-" + std::to_string(::getpid());
  try {
    {
      std::ofstream out(temporary, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
      if (!out) throw FileError("cannot write '" + temporary.string() + "'");
      body(out);
      out.flush();
      if (!out) throw FileError("cannot write '" + temporary.string() + "' (disk full?)");
    }
    std::error_code ec;
    std::filesystem::rename(temporary, target, ec);
    if (ec)
      throw FileError("cannot rename '" + temporary.string() + "' to '" + path +
                      "': " + ec.message());
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

}  // namespace kfb
