// SPDX-License-Identifier: BSD-3-Clause
#include "binary-format.hpp"

#include <algorithm>
#include <cstring>
#include <utility>
#include <vector>

#include "kfb/errors.hpp"

namespace kfb::io {
namespace {

void toLittleEndian(std::uint64_t v, unsigned char* out, int n) {
  for (int i = 0; i < n; ++i) out[i] = static_cast<unsigned char>(v >> (8 * i));
}

std::uint64_t fromLittleEndian(const unsigned char* in, int n) {
  std::uint64_t v = 0;
  for (int i = 0; i < n; ++i) v |= std::uint64_t(in[i]) << (8 * i);
  return v;
}

bool littleEndianHost() {
  const std::uint16_t one = 1;
  unsigned char first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

void Checksum::add(const unsigned char* bytes, std::size_t n) {
  if (kind_ != static_cast<int>(Kind::kWords))
    for (std::size_t i = 0; i < n; ++i) {
      byte_hash_ ^= bytes[i];
      byte_hash_ *= kPrime;
    }
  if (kind_ != static_cast<int>(Kind::kBytes)) addWords(bytes, n);
}

void Checksum::addWords(const unsigned char* bytes, std::size_t n) {
  count_ += n;
  while (n > 0 && pending_size_ > 0) {  // complete the pending word first
    pending_[pending_size_++] = *bytes++;
    --n;
    if (pending_size_ == 8) {
      word_hash_ = (word_hash_ ^ fromLittleEndian(pending_, 8)) * kPrime;
      pending_size_ = 0;
    }
  }
  std::uint64_t hash = word_hash_;
  const bool little = littleEndianHost();
  for (; n >= 8; bytes += 8, n -= 8) {
    std::uint64_t word;
    std::memcpy(&word, bytes, 8);
    if (!little) word = fromLittleEndian(bytes, 8);
    hash = (hash ^ word) * kPrime;
  }
  word_hash_ = hash;
  if (n > 0) std::memcpy(pending_, bytes, n);  // an empty array's data() may be null
  pending_size_ = n;
}

std::uint64_t Checksum::value() const {
  if (kind_ != static_cast<int>(Kind::kWords)) return byte_hash_;
  unsigned char last[8] = {};  // the incomplete word, zero-padded, then the byte count
  std::memcpy(last, pending_, pending_size_);
  std::uint64_t hash = word_hash_;
  if (pending_size_ > 0) hash = (hash ^ fromLittleEndian(last, 8)) * kPrime;
  return (hash ^ count_) * kPrime;
}

void BinaryWriter::bytes(const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  checksum_.add(p, n);
  out_.write(reinterpret_cast<const char*>(p), static_cast<std::streamsize>(n));
}

void BinaryWriter::u32(std::uint32_t v) {
  unsigned char b[4];
  toLittleEndian(v, b, 4);
  bytes(b, 4);
}

void BinaryWriter::u64(std::uint64_t v) {
  unsigned char b[8];
  toLittleEndian(v, b, 8);
  bytes(b, 8);
}

void BinaryWriter::i64(std::int64_t v) { u64(static_cast<std::uint64_t>(v)); }

void BinaryWriter::f64(double v) {
  std::uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  u64(bits);
}

void BinaryWriter::f64s(const double* v, std::size_t n) {
  std::vector<unsigned char> buffer(8 * 4096);
  for (std::size_t begin = 0; begin < n; begin += 4096) {
    const std::size_t count = std::min<std::size_t>(4096, n - begin);
    for (std::size_t i = 0; i < count; ++i) {
      std::uint64_t bits;
      std::memcpy(&bits, v + begin + i, sizeof bits);
      toLittleEndian(bits, buffer.data() + 8 * i, 8);
    }
    bytes(buffer.data(), 8 * count);
  }
}

void BinaryWriter::finish() {
  unsigned char b[8];
  toLittleEndian(checksum_.value(), b, 8);
  out_.write(reinterpret_cast<const char*>(b), 8);
}

BinaryReader::BinaryReader(std::istream& in,
                           std::string source,
                           std::uint64_t size,
                           Checksum checksum)
    : in_(in), source_(std::move(source)), size_(size), checksum_(checksum) {
  if (size_ < 8)
    fail("is too short (" + std::to_string(size_) + " bytes) for a KernelFeedback file");
}

void BinaryReader::fail(const std::string& message) const {
  throw FileError("'" + source_ + "' " + message);
}

void BinaryReader::requirePayload(std::uint64_t n, const std::string& what) const {
  if (n > payloadLeft())
    fail("is truncated or corrupt: " + what + " needs " + std::to_string(n) + " bytes at offset " +
         std::to_string(offset_) + ", but only " + std::to_string(payloadLeft()) +
         " are left before the checksum");
}

void BinaryReader::bytes(void* data, std::size_t n, const char* what) {
  requirePayload(n, what);
  in_.read(static_cast<char*>(data), static_cast<std::streamsize>(n));
  if (static_cast<std::size_t>(in_.gcount()) != n)
    fail("could not be read at offset " + std::to_string(offset_) + " (" + what + ")");
  checksum_.add(static_cast<const unsigned char*>(data), n);
  offset_ += n;
}

std::uint32_t BinaryReader::u32(const char* what) {
  unsigned char b[4];
  bytes(b, 4, what);
  return static_cast<std::uint32_t>(fromLittleEndian(b, 4));
}

std::uint64_t BinaryReader::u64(const char* what) {
  unsigned char b[8];
  bytes(b, 8, what);
  return fromLittleEndian(b, 8);
}

std::int64_t BinaryReader::i64(const char* what) { return static_cast<std::int64_t>(u64(what)); }

double BinaryReader::f64(const char* what) {
  const std::uint64_t bits = u64(what);
  double v;
  std::memcpy(&v, &bits, sizeof v);
  return v;
}

void BinaryReader::f64s(double* v, std::size_t n, const char* what) {
  requirePayload(8 * static_cast<std::uint64_t>(n), what);
  if (littleEndianHost()) return bytes(v, 8 * n, what);  // the file's layout: one read
  std::vector<unsigned char> buffer(8 * 4096);
  for (std::size_t begin = 0; begin < n; begin += 4096) {
    const std::size_t count = std::min<std::size_t>(4096, n - begin);
    bytes(buffer.data(), 8 * count, what);
    for (std::size_t i = 0; i < count; ++i) {
      const std::uint64_t bits = fromLittleEndian(buffer.data() + 8 * i, 8);
      std::memcpy(v + begin + i, &bits, sizeof bits);
    }
  }
}

void BinaryReader::finish() {
  if (payloadLeft() != 0)
    fail("has " + std::to_string(payloadLeft()) + " unexpected bytes at offset " +
         std::to_string(offset_) + " before the checksum");
  const std::uint64_t expected = checksum_.value();
  unsigned char b[8];
  in_.read(reinterpret_cast<char*>(b), 8);
  if (in_.gcount() != 8) fail("could not be read (checksum)");
  if (fromLittleEndian(b, 8) != expected) fail("is corrupt: checksum mismatch");
}

std::uint64_t streamSize(std::istream& in, const std::string& source) {
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  if (here < 0 || end < 0 || !in) throw FileError("'" + source + "' is not seekable");
  return static_cast<std::uint64_t>(end - here);
}

}  // namespace kfb::io
