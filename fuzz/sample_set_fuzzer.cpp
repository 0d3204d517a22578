// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the sample-set loaders, binary and CSV, on the same input. Each either loads
// a valid set (validate() passes) or rejects the input with kfb::FileError / kfb::InvalidArgument.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string bytes(reinterpret_cast<const char*>(data), size);
  try {
    std::istringstream in(bytes, std::ios::binary);
    kfb::readSampleSet(in, "<fuzz>").validate();
  } catch (const kfb::FileError&) {
  } catch (const kfb::InvalidArgument&) {
  }
  try {
    std::istringstream in(bytes);
    kfb::readSampleSetCsv(in, "<fuzz>").validate();
  } catch (const kfb::FileError&) {
  } catch (const kfb::InvalidArgument&) {
  }
  return 0;
}
