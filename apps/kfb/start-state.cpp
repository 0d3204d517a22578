// SPDX-License-Identifier: BSD-3-Clause
#include "start-state.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <vector>

#include "kfb/errors.hpp"

namespace kfb::cli {

namespace {

std::vector<double> parseEntries(const std::string& text, const std::string& option) {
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
      throw InvalidArgument(option + ": entry " + std::to_string(values.size() + 1) + " '" + item +
                            "' is not a finite number (expected dx,dy,vx,vy)");
    if (std::abs(v) > kMaxStartMagnitude)
      throw InvalidArgument(option + ": entry " + std::to_string(values.size() + 1) + " = " + item +
                            " is out of range: expected |value| <= 1e6");
    values.push_back(v);
    if (end == std::string::npos) return values;
    begin = end + 1;
  }
}

}  // namespace

Eigen::VectorXd parseStartState(const std::string& text,
                                Eigen::Index n,
                                const std::optional<StartShorthand>& shorthand,
                                const std::string& option) {
  const std::vector<double> values = parseEntries(text, option);
  if (shorthand && values.size() == 4)
    return shorthand->apply({values[0], values[1], values[2], values[3]}, n);
  if (values.size() == static_cast<std::size_t>(n))
    return Eigen::Map<const Eigen::VectorXd>(values.data(), n);
  throw InvalidArgument(option + " has " + std::to_string(values.size()) + " entries: expected " +
                        (shorthand ? "4 (dx,dy,vx,vy) or " : "") + "N = " + std::to_string(n));
}

Eigen::VectorXd parseStartState(const std::string& text, const GstModelTpl<double>& model) {
  return parseStartState(text, model.stateDim(), gstStartShorthand(model));
}

}  // namespace kfb::cli
