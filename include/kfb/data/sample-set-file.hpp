// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_SAMPLE_SET_FILE_HPP_
#define KFB_DATA_SAMPLE_SET_FILE_HPP_

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "kfb/data/sample-set.hpp"

namespace kfb {

/// \file
/// \brief Sample-set files: a binary format (`.kfbd`) and a CSV import/export.
///
/// **Binary, versions 1 and 2** (integers and IEEE-754 binary64 little-endian, matrices row-major):
///
/// | bytes | field |
/// |---|---|
/// | 8 | magic `89 4B 46 42 44 0D 0A 1A` ("\x89KFBD\r\n\x1a") |
/// | 4 | format version (uint32, 1 or 2) |
/// | 4 | reserved (uint32, = 0) |
/// | 8 | number of samples N (uint64) |
/// | 8 | input dimension d (uint64, 1 … 2²⁰) |
/// | 8 | output dimension q (uint64, 1 … 2²⁰) |
/// | 8·N | trajectory ids (int64) |
/// | 8·N | times (float64) |
/// | 8·N·d | x |
/// | 8·N·q | y |
/// | 8 | checksum of everything before it: FNV-1a-64 over its 64-bit little-endian words, then
///   the byte count (version 2); over its bytes (version 1) |
///
/// **CSV**: a header `trajectory,t,x0,…,x{d−1},y0,…,y{q−1}` (d and q are read from it), then
/// one sample per line; numbers as C's strtod/strtoll read them, and finite. The writer gives
/// each double in the shortest form that reads back to it bit for bit (kfb/io/csv-writer.hpp).
///
/// Loaders reject truncated, corrupt or inconsistent files with a FileError that names the file
/// and the field (or the line and column); savers write through a temporary file.

/// The version savers write: 2 (1: the same layout with the checksum over bytes; still read).
inline constexpr std::uint32_t kSampleSetFormatVersion = 2;

void saveSampleSet(const SampleSetTpl<double>& samples, const std::string& path);
SampleSetTpl<double> loadSampleSet(const std::string& path);
/// \brief Writes `samples` to `out` in the binary format.
/// \param[in] samples the set  \param[out] out the stream
/// \param[in] version 2, or 1 for a reader of an older library. \throws InvalidArgument else
void writeSampleSet(const SampleSetTpl<double>& samples,
                    std::ostream& out,
                    std::uint32_t version = kSampleSetFormatVersion);
SampleSetTpl<double> readSampleSet(std::istream& in, const std::string& source);

void saveSampleSetCsv(const SampleSetTpl<double>& samples, const std::string& path);
SampleSetTpl<double> loadSampleSetCsv(const std::string& path);
void writeSampleSetCsv(const SampleSetTpl<double>& samples, std::ostream& out);
SampleSetTpl<double> readSampleSetCsv(std::istream& in, const std::string& source);

/// \brief Binary or CSV by the file name's extension (`.csv` is CSV, anything else binary).
SampleSetTpl<double> loadSampleSetAuto(const std::string& path);
void saveSampleSetAuto(const SampleSetTpl<double>& samples, const std::string& path);

}  // namespace kfb

#endif  // KFB_DATA_SAMPLE_SET_FILE_HPP_
