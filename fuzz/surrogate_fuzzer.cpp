// SPDX-License-Identifier: BSD-3-Clause
// libFuzzer target: the surrogate-file loader. A file is loaded (and then evaluated at one point)
// or rejected with kfb::FileError / kfb::InvalidArgument; nothing else is acceptable.
#include <cstddef>
#include <cstdint>
#include <sstream>
#include <string>

#include "kfb/errors.hpp"
#include "kfb/kernels/surrogate-file.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::istringstream in(std::string(reinterpret_cast<const char*>(data), size), std::ios::binary);
  try {
    const auto surrogate = kfb::readSurrogate(in, "<fuzz>");
    if (surrogate.inputDim() <= 4096) {
      const Eigen::VectorXd s = surrogate.evaluate(Eigen::VectorXd::Ones(surrogate.inputDim()));
      if (s.size() != surrogate.outputDim()) __builtin_trap();
    }
  } catch (const kfb::FileError&) {
  } catch (const kfb::InvalidArgument&) {
  }
  return 0;
}
