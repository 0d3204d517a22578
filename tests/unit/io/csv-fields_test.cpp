// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/csv-fields.hpp"

#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace {

// Every line whole and in order, across the reader's 1 MiB blocks, with or without a final '\n';
// the fields of a line as views, a Windows '\r' dropped, empty fields kept.
TEST(CsvFields, SplitsLinesAcrossBlocksAndFieldsWithinThem) {
  std::string text;
  std::vector<std::string> lines;
  for (int k = 0; text.size() < 3u << 20; ++k) {
    lines.push_back(std::to_string(k) + std::string(std::size_t(k % 997), 'a') + ",,b");
    text += lines.back() + "\n";
  }
  for (const bool final_newline : {true, false}) {
    std::istringstream in(final_newline ? text : text.substr(0, text.size() - 1));
    std::vector<std::string> seen;
    ASSERT_TRUE(kfb::forEachLine(in, [&](std::string_view line) { seen.emplace_back(line); }));
    EXPECT_EQ(seen, lines);
  }
  std::vector<std::string_view> fields;
  kfb::splitCsvLine("t,,x0,\r", fields);
  EXPECT_EQ(fields, (std::vector<std::string_view>{"t", "", "x0", ""}));
  kfb::splitCsvLine("", fields);
  EXPECT_EQ(fields, (std::vector<std::string_view>{""}));
  EXPECT_TRUE(kfb::isBlankCsvLine(""));
  EXPECT_TRUE(kfb::isBlankCsvLine("\r"));
  EXPECT_FALSE(kfb::isBlankCsvLine(" "));
  EXPECT_FALSE(kfb::isBlankCsvLine(","));
  EXPECT_FALSE(kfb::isBlankCsvLine("\r\r"));
}

// What strtod reads is accepted (the fast path and the fallback agree with it); empty fields,
// trailing text, out-of-range and non-finite values are refused.
TEST(CsvFields, ParsesWhatStrtodReadsAndRefusesTheRest) {
  for (const char* text : {"0", "-0.5", "1e-300", "+2.5", " 3", "0x1p-2", "12345678901234567890"}) {
    double v = 0;
    ASSERT_TRUE(kfb::parseCsvNumber(text, v)) << text;
    EXPECT_EQ(v, std::strtod(text, nullptr)) << text;
  }
  for (const char* text : {"", "1x", "1,2", "nan", "inf", "-inf", "1e999", "--1"}) {
    double v = 0;
    EXPECT_FALSE(kfb::parseCsvNumber(text, v)) << text;
  }
  long long i = 0;
  EXPECT_TRUE(kfb::parseCsvNumber("-42", i));
  EXPECT_EQ(i, -42);
  EXPECT_TRUE(kfb::parseCsvNumber("+7", i));
  EXPECT_EQ(i, 7);
  for (const char* text : {"", "1.5", "99999999999999999999", "7 "}) {
    EXPECT_FALSE(kfb::parseCsvNumber(text, i)) << text;
  }
}

}  // namespace
