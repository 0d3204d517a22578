// SPDX-License-Identifier: BSD-3-Clause
// Private helpers of the binary file formats (surrogate and sample-set files): little-endian
// fixed-width fields and an FNV-1a 64 checksum over everything before the trailer.
#ifndef KFB_SRC_IO_BINARY_FORMAT_HPP_
#define KFB_SRC_IO_BINARY_FORMAT_HPP_

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

namespace kfb::io {

/// FNV-1a, 64 bit: detects truncation, bit flips and edits (not malice). Over bytes (the
/// surrogate files, sample sets of version 1) or over 64-bit little-endian words (sample sets of
/// version 2: one multiply per 8 bytes instead of per byte, and the byte count folded in last).
/// Until select() both are kept, so a reader can checksum the header that tells it which.
class Checksum {
 public:
  enum class Kind { kBytes, kWords };
  Checksum() = default;
  explicit Checksum(Kind kind) { select(kind); }
  void select(Kind kind) { kind_ = static_cast<int>(kind); }
  void add(const unsigned char* bytes, std::size_t n);
  std::uint64_t value() const;

 private:
  static constexpr std::uint64_t kOffset = 14695981039346656037ull, kPrime = 1099511628211ull;
  void addWords(const unsigned char* bytes, std::size_t n);

  enum { kBoth = -1 };
  int kind_ = kBoth;
  std::uint64_t byte_hash_ = kOffset, word_hash_ = kOffset, count_ = 0;
  unsigned char pending_[8] = {};  // the bytes of an incomplete word
  std::size_t pending_size_ = 0;
};

class BinaryWriter {
 public:
  explicit BinaryWriter(std::ostream& out, Checksum::Kind kind = Checksum::Kind::kBytes)
      : out_(out), checksum_(kind) {}
  void bytes(const void* data, std::size_t n);
  void u32(std::uint32_t v);
  void u64(std::uint64_t v);
  void i64(std::int64_t v);
  void f64(double v);
  void f64s(const double* v, std::size_t n);
  /// Writes the checksum of everything written so far (not itself checksummed).
  void finish();

 private:
  std::ostream& out_;
  Checksum checksum_;
};

/// Reads fields, checking each against the bytes left, so a truncated or lying header is a
/// FileError naming the file, the field and the offset — never a huge allocation or a crash.
class BinaryReader {
 public:
  /// \param[in] source the file name for messages  \param[in] size total bytes in the stream
  /// \param[in] checksum the file's checksum; Checksum() keeps both kinds until useChecksum()
  BinaryReader(std::istream& in,
               std::string source,
               std::uint64_t size,
               Checksum checksum = Checksum(Checksum::Kind::kBytes));
  void bytes(void* data, std::size_t n, const char* what);
  std::uint32_t u32(const char* what);
  std::uint64_t u64(const char* what);
  std::int64_t i64(const char* what);
  double f64(const char* what);
  void f64s(double* v, std::size_t n, const char* what);
  std::uint64_t offset() const { return offset_; }
  /// Bytes left before the 8-byte checksum trailer.
  std::uint64_t payloadLeft() const { return size_ - 8 - offset_; }
  /// Requires n more bytes before the trailer (check before allocating).
  void requirePayload(std::uint64_t n, const std::string& what) const;
  /// The checksum the file uses, once its header has said which (bytes until then: both).
  void useChecksum(Checksum::Kind kind) { checksum_.select(kind); }
  /// Reads and verifies the trailer, and that nothing follows it.
  void finish();
  [[noreturn]] void fail(const std::string& message) const;

 private:
  std::istream& in_;
  std::string source_;
  std::uint64_t size_, offset_ = 0;
  Checksum checksum_;
};

/// Size in bytes of a seekable stream (restores the position). \throws FileError
std::uint64_t streamSize(std::istream& in, const std::string& source);

}  // namespace kfb::io

#endif  // KFB_SRC_IO_BINARY_FORMAT_HPP_
