// SPDX-License-Identifier: BSD-3-Clause
#include "start-state.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "kfb/errors.hpp"

namespace kfb::cli {

Eigen::VectorXd parseStartState(const std::string& text, const GstModelTpl<double>& model) {
  std::vector<double> values;
  std::size_t begin = 0;
  while (true) {
    const std::size_t end = text.find(',', begin);
    const std::string item = text.substr(begin, end == std::string::npos ? end : end - begin);
    const char* first = item.c_str();
    char* last = nullptr;
    errno = 0;
    const double v = std::strtod(first, &last);
    // The whole item must be one finite number (strtod accepts leading blanks only).
    if (item.empty() || last == first || *last != '\0' || errno == ERANGE || !std::isfinite(v))
      throw InvalidArgument("--x0: entry " + std::to_string(values.size() + 1) + " '" + item +
                            "' is not a finite number (expected dx,dy,vx,vy)");
    if (std::abs(v) > kMaxStartMagnitude)
      throw InvalidArgument("--x0: entry " + std::to_string(values.size() + 1) + " = " + item +
                            " is out of range: expected |value| <= 1e6");
    values.push_back(v);
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  const auto n = static_cast<std::size_t>(model.stateDim());
  if (values.size() == 4) return model.startState(values[0], values[1], values[2], values[3]);
  if (values.size() == n) return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
  throw InvalidArgument("--x0 has " + std::to_string(values.size()) +
                        " entries: expected 4 (dx,dy,vx,vy) or N = " + std::to_string(n));
}

}  // namespace kfb::cli
