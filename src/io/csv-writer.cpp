// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/io/csv-writer.hpp"

namespace kfb {

CsvWriter::CsvWriter(std::ostream& out) : out_(out), buffer_(kBlock, '\0') {}

CsvWriter::~CsvWriter() { flush(); }

CsvWriter& CsvWriter::field(std::string_view text) {
  separate();
  if (used_ + text.size() > buffer_.size()) {  // longer than the room left: write it through
    flush();
    out_.write(text.data(), std::streamsize(text.size()));
    return *this;
  }
  text.copy(buffer_.data() + used_, text.size());
  used_ += text.size();
  return *this;
}

CsvWriter& CsvWriter::names(std::string_view prefix, std::ptrdiff_t count) {
  std::string name(prefix);
  for (std::ptrdiff_t i = 0; i < count; ++i) {
    name.resize(prefix.size());
    name += std::to_string(i);
    field(std::string_view(name));
  }
  return *this;
}

CsvWriter& CsvWriter::endRow() {
  if (used_ + 1 > buffer_.size()) flush();
  buffer_[used_++] = '\n';
  row_started_ = false;
  return *this;
}

void CsvWriter::flush() {
  if (used_ > 0) out_.write(buffer_.data(), std::streamsize(used_));
  used_ = 0;
}

}  // namespace kfb
