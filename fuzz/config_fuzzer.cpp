// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the CLI's JSON config parser. Every input must either parse or be rejected
// with kfb::InvalidArgument / kfb::FileError; anything else (a crash, another exception, a
// sanitizer report) is a finding.
#include <cstddef>
#include <cstdint>
#include <string>

#include "config.hpp"
#include "kfb/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const kfb::cli::Config config = kfb::cli::parseConfig(text, "<fuzz>");
    (void)kfb::cli::toJson(config).dump();  // a parsed config must print
  } catch (const kfb::InvalidArgument&) {
  } catch (const kfb::FileError&) {
  }
  return 0;
}
