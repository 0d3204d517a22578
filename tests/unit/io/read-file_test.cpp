// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/read-file.hpp"

#include <filesystem>
#include <fstream>
#include <string>

#include <unistd.h>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"

namespace {

namespace fs = std::filesystem;

// Byte for byte, binary contents included; a missing file names what it is and where.
TEST(ReadFile, GivesTheBytesWrittenAndNamesAMissingFile) {
  const fs::path dir = fs::temp_directory_path() / ("kfb-read-file-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::string bytes = std::string("line\r\n\0binary\xff", 14) + std::string(70000, 'x');
  std::ofstream(dir / "f", std::ios::binary) << bytes;
  EXPECT_EQ(kfb::readFile((dir / "f").string(), "test file"), bytes);
  std::ofstream(dir / "empty", std::ios::binary);
  EXPECT_EQ(kfb::readFile((dir / "empty").string(), "test file"), "");
  try {
    kfb::readFile((dir / "missing").string(), "config file");
    ADD_FAILURE() << "a missing file was read";
  } catch (const kfb::FileError& e) {
    EXPECT_NE(
        std::string(e.what()).find("cannot open config file '" + (dir / "missing").string() + "'"),
        std::string::npos)
        << e.what();
  }
  fs::remove_all(dir);
}

}  // namespace
