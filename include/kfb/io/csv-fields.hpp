// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_IO_CSV_FIELDS_HPP_
#define KFB_IO_CSV_FIELDS_HPP_

#include <functional>
#include <istream>
#include <string_view>
#include <vector>

namespace kfb {

/// \brief Calls `line` for every line of `in` (without its line feed; the last line also without
/// one), reading blocks of 1 MiB: a file is parsed as it streams in, never held whole.
/// \return false if the stream failed (a read error, not the end of the file).
bool forEachLine(std::istream& in, const std::function<void(std::string_view)>& line);

/// \brief True for a line with nothing on it: empty, or only the carriage return of a Windows
/// line end. Readers skip such lines (a trailing blank line is common in hand-edited files).
inline bool isBlankCsvLine(std::string_view line) { return line.empty() || line == "\r"; }

/// \brief The comma-separated fields of one CSV line, as views into it (no quoting; a trailing
/// carriage return of a Windows line end is dropped). `fields` is cleared and refilled, so one
/// vector can serve a whole file without allocating per line.
void splitCsvLine(std::string_view line, std::vector<std::string_view>& fields);

/// \brief A CSV field as a finite double: std::from_chars where it takes the field whole (no
/// locale, no copy); anything else (a leading '+' or blank, hex) goes to C's strtod on a copy,
/// so every field strtod reads is accepted. \return false for an empty field, trailing text, a
/// value out of range, NaN or infinity.
bool parseCsvNumber(std::string_view field, double& value);
/// \brief The same for an integer (std::from_chars, else strtoll in base 10).
bool parseCsvNumber(std::string_view field, long long& value);

}  // namespace kfb

#endif  // KFB_IO_CSV_FIELDS_HPP_
