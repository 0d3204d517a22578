// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/csv-fields.hpp"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <istream>
#include <string>
#include <system_error>

namespace kfb {

void splitCsvLine(std::string_view line, std::vector<std::string_view>& fields) {
  if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
  fields.clear();
  for (;;) {
    const auto comma = line.find(',');
    fields.push_back(line.substr(0, comma));
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
}

bool parseCsvNumber(std::string_view field, double& value) {
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, value);
  if (error == std::errc() && stop == end) return std::isfinite(value);
  if (error == std::errc::result_out_of_range || field.empty()) return false;
  const std::string copy(field);
  char* rest = nullptr;
  errno = 0;
  value = std::strtod(copy.c_str(), &rest);
  return *rest == '\0' && errno != ERANGE && std::isfinite(value);
}

bool parseCsvNumber(std::string_view field, long long& value) {
  const char* end = field.data() + field.size();
  const auto [stop, error] = std::from_chars(field.data(), end, value);
  if (error == std::errc() && stop == end) return true;
  if (error == std::errc::result_out_of_range || field.empty()) return false;
  const std::string copy(field);
  char* rest = nullptr;
  errno = 0;
  value = std::strtoll(copy.c_str(), &rest, 10);
  return *rest == '\0' && errno == 0;
}

bool forEachLine(std::istream& in, const std::function<void(std::string_view)>& line) {
  constexpr std::size_t kBlock = std::size_t(1) << 20;
  std::string buffer;
  std::size_t begin = 0;  // start of the first unprocessed line in buffer
  for (;;) {
    buffer.erase(0, begin);
    begin = 0;
    const std::size_t kept = buffer.size();
    buffer.resize(kept + kBlock);
    in.read(buffer.data() + kept, static_cast<std::streamsize>(kBlock));
    buffer.resize(kept + static_cast<std::size_t>(in.gcount()));
    const bool last = in.gcount() == 0 || in.eof();
    for (;;) {
      const std::size_t newline = buffer.find('\n', begin);
      if (newline == std::string::npos) break;
      line(std::string_view(buffer).substr(begin, newline - begin));
      begin = newline + 1;
    }
    if (in.bad()) return false;
    if (last) {
      if (begin < buffer.size()) line(std::string_view(buffer).substr(begin));
      return true;
    }
  }
}

}  // namespace kfb
