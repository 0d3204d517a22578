// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_KERNELS_SURROGATE_FILE_HPP_
#define KFB_KERNELS_SURROGATE_FILE_HPP_

#include <cstdint>
#include <istream>
#include <ostream>
#include <string>

#include "kfb/kernels/multi-stage-surrogate.hpp"

namespace kfb {

/// \file
/// \brief The surrogate file format (`.kfbs`), versions 1 to 3. All integers little-endian,
/// floats IEEE-754 binary64 little-endian, matrices row-major:
///
/// | bytes | field |
/// |---|---|
/// | 8 | magic `89 4B 46 42 53 0D 0A 1A` ("\x89KFBS\r\n\x1a": catches text-mode mangling) |
/// | 4 | format version (uint32, 1 to 3) |
/// | 4 | reserved (uint32, = 0) |
/// | 8 | input dimension d (uint64, 1 … 2²⁰) |
/// | 8 | output dimension q (uint64, 1 … 2²⁰) |
/// | 8 | number of stages S (uint64, 0 … 1024) |
/// | version ≥ 2: 8 | length L of the coordinates tag (uint64; 1 … 4096 in version 2, 0 … 4096 in
/// 3) | | version ≥ 2: L | the coordinates tag (bytes, UTF-8) | | per stage: 4 | kernel type
/// (uint32: 0 linear, 1 gauss, 2 lingauss) | | 4 | reserved (uint32, = 0) | | 8 | γ (float64; 0 for
/// linear, finite > 0 otherwise) | | 8 | number of centres n (uint64) | | version 3: 8 | rows r of
/// the stage's input map L (uint64; 0: none, r = d) | | version 3: 8·r·d | the input map L (the
/// kernel compares z = Lx) | | 8·n·r | centres | | 8·n·q | coefficients α | | 8 | FNV-1a-64
/// checksum of every preceding byte (uint64) |
///
/// The loader checks every field (and every size against the bytes left before allocating) and
/// every value for finiteness; any violation is a FileError naming the file and the field.
/// Save → load reproduces the doubles bit for bit.
///
/// The *coordinates tag* says which coordinates the surrogate's input x is in, so that a
/// surrogate of a reduced model is never applied to the full-order state or to another
/// reduction: empty for the model's own state (written as version 1, as before the tag
/// existed), otherwise a description the writer chooses (the kfb CLI writes the reduction's
/// method, size and key as JSON) and written as version 2. A surrogate with a stage that has an
/// input map (KernelExpansionTpl) is written as version 3; the others keep the older versions, so
/// that older builds still read them.

/// The newest version this library writes; it reads 1 to 3.
inline constexpr std::uint32_t kSurrogateFormatVersion = 3;
/// Longest coordinates tag a file may carry.
inline constexpr std::size_t kMaxCoordinatesTag = 4096;

/// \param[in] surrogate what is saved
/// \param[in] path the file written
/// \param[in] coordinates the coordinates tag (empty: the model's own state; at most
///   kMaxCoordinatesTag bytes)
/// \throws InvalidArgument for a longer tag; FileError if the file cannot be written (the
///   target is then left untouched).
void saveSurrogate(const MultiStageSurrogateTpl<double>& surrogate,
                   const std::string& path,
                   const std::string& coordinates = {});
/// \param[in] path the file read
/// \param[out] coordinates if not null, the file's coordinates tag (empty for version 1)
/// \throws FileError for a missing, truncated, corrupt or invalid file.
MultiStageSurrogateTpl<double> loadSurrogate(const std::string& path,
                                             std::string* coordinates = nullptr);

/// \brief The same on streams (`source` names the stream in messages; `in` must be seekable).
void writeSurrogate(const MultiStageSurrogateTpl<double>& surrogate,
                    std::ostream& out,
                    const std::string& coordinates = {});
MultiStageSurrogateTpl<double> readSurrogate(std::istream& in,
                                             const std::string& source,
                                             std::string* coordinates = nullptr);

}  // namespace kfb

#endif  // KFB_KERNELS_SURROGATE_FILE_HPP_
