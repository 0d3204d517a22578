// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/atomic-file.hpp"

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <system_error>

#include "kfb/errors.hpp"

namespace kfb {

namespace {

std::filesystem::path temporaryBeside(const std::filesystem::path& target) {
  // Same directory as the target, so that the rename cannot cross file systems.
  std::filesystem::path temporary = target;
  temporary += ".tmp-" + std::to_string(::getpid());
  return temporary;
}

void replaceWith(const std::filesystem::path& temporary, const std::filesystem::path& target) {
  std::error_code ec;
  std::filesystem::rename(temporary, target, ec);
  if (ec)
    throw FileError("cannot rename '" + temporary.string() + "' to '" + target.string() +
                    "': " + ec.message());
}

}  // namespace

void writeFileAtomicallyByName(const std::string& path,
                               const std::function<void(const std::string& temporary)>& body) {
  const std::filesystem::path target(path), temporary = temporaryBeside(target);
  try {
    body(temporary.string());
    replaceWith(temporary, target);
  } catch (...) {
    std::error_code ignored;
    std::filesystem::remove(temporary, ignored);
    throw;
  }
}

void writeFileAtomically(const std::string& path,
                         const std::function<void(std::ostream&)>& body,
                         bool binary) {
  writeFileAtomicallyByName(path, [&](const std::string& temporary) {
    std::ofstream out(temporary, binary ? std::ios::binary | std::ios::trunc : std::ios::trunc);
    if (!out) throw FileError("cannot write '" + temporary + "'");
    body(out);
    out.flush();
    if (!out) throw FileError("cannot write '" + temporary + "' (disk full?)");
  });
}

}  // namespace kfb
