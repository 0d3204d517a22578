// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/csv-writer.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

std::vector<std::string> split(const std::string& text, char separator) {
  std::vector<std::string> parts;
  std::string part;
  std::istringstream in(text);
  while (std::getline(in, part, separator)) parts.push_back(part);
  return parts;
}

double bitsToDouble(std::uint64_t bits) {
  double value;
  std::memcpy(&value, &bits, sizeof value);
  return value;
}

// Doubles of every magnitude (random bit patterns), the extremes, subnormals and signed zeros.
std::vector<double> testValues() {
  std::vector<double> values = {0.0,
                                -0.0,
                                0.1,
                                1.0 / 3.0,
                                1e-5,
                                -2.5e300,
                                std::numeric_limits<double>::max(),
                                std::numeric_limits<double>::lowest(),
                                std::numeric_limits<double>::min(),
                                std::numeric_limits<double>::denorm_min(),
                                std::nextafter(1.0, 2.0)};
  std::mt19937_64 random(20);
  while (values.size() < 20000) {
    const double v = bitsToDouble(random());
    if (std::isfinite(v)) values.push_back(v);
  }
  return values;
}

// The shortest text printf's correctly rounded %.*g gives that reads back to `value`.
std::string shortestPrintf(double value) {
  char text[64];
  for (int digits = 1; digits <= 17; ++digits) {
    std::snprintf(text, sizeof text, "%.*g", digits, value);
    if (std::strtod(text, nullptr) == value) break;
  }
  return text;
}

// Every double read back by C's strtod (an independent parser) is the one written, bit for bit,
// and its text is no longer than the shortest of printf's %.*g that reads back.
TEST(CsvWriter, WritesEveryDoubleInItsShortestRoundTripForm) {
  const std::vector<double> values = testValues();
  std::ostringstream out;
  {
    kfb::CsvWriter csv(out);
    for (std::size_t i = 0; i < values.size(); ++i) {
      csv.field(values[i]);
      if (i % 7 == 6) csv.endRow();
    }
    csv.endRow().flush();
  }
  std::vector<std::string> fields;
  for (const std::string& row : split(out.str(), '\n'))
    for (const std::string& f : split(row, ',')) fields.push_back(f);
  ASSERT_EQ(fields.size(), values.size());
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double back = std::strtod(fields[i].c_str(), nullptr);
    ASSERT_EQ(std::memcmp(&back, &values[i], sizeof back), 0)
        << "wrote " << fields[i] << " for " << shortestPrintf(values[i]);
    EXPECT_LE(fields[i].size(), shortestPrintf(values[i]).size())
        << fields[i] << " is longer than " << shortestPrintf(values[i]);
  }
}

// Rows and fields where they were put, across the buffer's 64 KB blocks; integers of every
// width as std::to_string writes them; a text field longer than a block in its place.
TEST(CsvWriter, KeepsRowsFieldsAndTextInOrderAcrossBlocks) {
  std::ostringstream out;
  const std::string long_text(100000, 'a');
  const int rows = 5000;
  {
    kfb::CsvWriter csv(out);
    csv.field("t").names("x", 3).field(long_text).endRow();
    for (int k = 0; k < rows; ++k) {
      const std::int64_t big = std::numeric_limits<std::int64_t>::min() + k;
      csv.field(k).field(std::size_t(k) * 1000003u).field(big).field(-k).field(0.5 * k);
      csv.endRow();
    }
  }  // the destructor flushes the rest
  const std::vector<std::string> lines = split(out.str(), '\n');
  ASSERT_EQ(lines.size(), std::size_t(rows) + 1);
  EXPECT_EQ(lines[0], "t,x0,x1,x2," + long_text);
  for (int k = 0; k < rows; ++k) {
    const std::int64_t big = std::numeric_limits<std::int64_t>::min() + k;
    const std::vector<std::string> f = split(lines[std::size_t(k) + 1], ',');
    ASSERT_EQ(f.size(), 5u) << "row " << k;
    EXPECT_EQ(f[0], std::to_string(k));
    EXPECT_EQ(f[1], std::to_string(std::size_t(k) * 1000003u));
    EXPECT_EQ(f[2], std::to_string(big));
    EXPECT_EQ(f[3], std::to_string(-k));
    EXPECT_EQ(std::strtod(f[4].c_str(), nullptr), 0.5 * k);
  }
}

}  // namespace
