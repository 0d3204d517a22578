// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_IO_CSV_WRITER_HPP_
#define KFB_IO_CSV_WRITER_HPP_

#include <charconv>
#include <cstddef>
#include <ostream>
#include <string>
#include <string_view>
#include <type_traits>

namespace kfb {

/// \brief Writes comma-separated rows to a stream, fast: every number goes through
/// std::to_chars, in the shortest form that reads back to the same value (0.1 is written "0.1",
/// not "0.10000000000000001"; a double read back by strtod or std::from_chars is bit for bit the
/// one written), without locale, into a buffer handed to the stream in blocks of 64 KB.
///
/// Fields are not quoted: names and text must not contain commas, quotes or line breaks (the
/// project's CSV headers are identifiers). Non-finite numbers are written as std::to_chars does
/// ("nan", "inf", "-inf"); the project's CSV readers refuse them by line and column.
///
///     CsvWriter csv(out);
///     csv.field("t").names("x", n).endRow();
///     for (k …) { csv.field(t(k)); for (i …) csv.field(x(i, k)); csv.endRow(); }
///     csv.flush();  // write errors then show in the stream's state, as for any write
class CsvWriter {
 public:
  explicit CsvWriter(std::ostream& out);
  CsvWriter(const CsvWriter&) = delete;
  CsvWriter& operator=(const CsvWriter&) = delete;
  /// Flushes what is left; call flush() before the stream's state is checked.
  ~CsvWriter();

  /// \brief A number: floating point (shortest round-trip form) or integer.
  template <
      typename Number,
      std::enable_if_t<std::is_arithmetic_v<Number> && !std::is_same_v<Number, bool>, int> = 0>
  CsvWriter& field(Number value) {
    separate();
    char* first = buffer_.data() + used_;
    // Cannot fail: kLongestField holds any double or 64-bit integer.
    used_ = std::size_t(std::to_chars(first, first + kLongestField, value).ptr - buffer_.data());
    return *this;
  }
  /// \brief Text as given (see above: no quoting).
  CsvWriter& field(std::string_view text);
  CsvWriter& field(const char* text) { return field(std::string_view(text)); }
  CsvWriter& field(const std::string& text) { return field(std::string_view(text)); }
  /// \brief The header fields prefix0, prefix1, …, prefix{count − 1}.
  CsvWriter& names(std::string_view prefix, std::ptrdiff_t count);
  /// \brief Ends the row (a line feed); the next field starts a new one.
  CsvWriter& endRow();
  /// \brief Hands what is buffered to the stream.
  void flush();

 private:
  // "-1.2345678901234567e-308" has 24 characters, a 64-bit integer at most 20; one more for ','.
  static constexpr std::size_t kLongestField = 32;
  static constexpr std::size_t kBlock = std::size_t(1) << 16;

  /// The separator, after making room for one more number.
  void separate() {
    if (used_ + kLongestField + 1 > buffer_.size()) flush();
    if (row_started_) buffer_[used_++] = ',';
    row_started_ = true;
  }

  std::ostream& out_;
  std::string buffer_;  // kBlock bytes, of which used_ are written
  std::size_t used_ = 0;
  bool row_started_ = false;
};

}  // namespace kfb

#endif  // KFB_IO_CSV_WRITER_HPP_
