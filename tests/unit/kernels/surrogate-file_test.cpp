// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/kernels/surrogate-file.hpp"

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "kfb/errors.hpp"
#include "kfb/io/atomic-file.hpp"

namespace {

using kfb::Kernel;
using kfb::KernelExpansion;
using kfb::MultiStageSurrogate;

MultiStageSurrogate twoStages() {
  MultiStageSurrogate s(5, 3);
  s.addStage(KernelExpansion(Kernel::linear(), Eigen::MatrixXd::Random(4, 5),
                             Eigen::MatrixXd::Random(4, 3)));
  s.addStage(KernelExpansion(Kernel::linearGaussian(0.03), Eigen::MatrixXd::Random(11, 5),
                             Eigen::MatrixXd::Random(11, 3)));
  s.addStage(KernelExpansion(Kernel::gaussian(2.5), 5, 3));  // an empty stage is kept
  return s;
}

std::string bytesOf(const MultiStageSurrogate& s) {
  std::ostringstream out(std::ios::binary);
  kfb::writeSurrogate(s, out);
  return out.str();
}

MultiStageSurrogate parse(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  return kfb::readSurrogate(in, "test.kfbs");
}

// FNV-1a 64, written out here independently of the library, to forge valid checksums.
std::string withChecksum(std::string bytes) {
  bytes.resize(bytes.size() - 8);
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : bytes) h = (h ^ c) * 1099511628211ull;
  for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<char>(h >> (8 * i)));
  return bytes;
}

std::string errorOf(const std::string& bytes) {
  try {
    parse(bytes);
  } catch (const kfb::FileError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SurrogateFile, SaveLoadReproducesPredictionsBitForBit) {
  const MultiStageSurrogate s = twoStages();
  const auto path = std::filesystem::temp_directory_path() / "kfb-surrogate-roundtrip.kfbs";
  kfb::saveSurrogate(s, path.string());
  const MultiStageSurrogate loaded = kfb::loadSurrogate(path.string());
  std::filesystem::remove(path);
  ASSERT_EQ(loaded.numStages(), 3);
  for (int k = 0; k < 3; ++k) {
    EXPECT_EQ(loaded.stages()[k].kernel().type(), s.stages()[k].kernel().type());
    EXPECT_EQ(loaded.stages()[k].kernel().gamma(), s.stages()[k].kernel().gamma());
    EXPECT_TRUE(loaded.stages()[k].centers() == s.stages()[k].centers());
    EXPECT_TRUE(loaded.stages()[k].coefficients() == s.stages()[k].coefficients());
  }
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(20, 5);
  EXPECT_TRUE(loaded.evaluateRows(x) == s.evaluateRows(x));
  // The layout is the documented one: 40 bytes of header, then the first stage's kernel type.
  const std::string bytes = bytesOf(s);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89KFBS\r\n\x1a", 8));
  EXPECT_EQ(bytes.size(), 40 + 3 * 24 + 8 * (4 + 11) * (5 + 3) + 8u);
}

TEST(SurrogateFile, EveryTruncationIsRejected) {
  const std::string bytes = bytesOf(twoStages());
  for (std::size_t size = 0; size < bytes.size(); size += 7)
    EXPECT_NE(errorOf(bytes.substr(0, size)), "accepted") << "truncated to " << size;
  EXPECT_NE(errorOf(bytes + "x"), "accepted");
}

TEST(SurrogateFile, CorruptFilesAreRejectedWithTheReason) {
  const std::string good = bytesOf(twoStages());
  std::string flipped = good;
  flipped[200] ^= 0x10;
  EXPECT_NE(errorOf(flipped).find("checksum"), std::string::npos);
  std::string magic = good;
  magic[1] = 'X';
  EXPECT_NE(errorOf(magic).find("magic"), std::string::npos);
  std::string version = good;
  version[8] = 4;
  EXPECT_NE(errorOf(withChecksum(version)).find("version 4"), std::string::npos);
  std::string kernel = good;
  kernel[40] = 7;  // the first stage's kernel type
  EXPECT_NE(errorOf(withChecksum(kernel)).find("kernel type 7"), std::string::npos);
  std::string gamma = good;  // stage 2's γ: after stage 1 (24 + 8·4·8 bytes)
  const std::size_t gamma_at = 40 + 24 + 8 * 4 * 8 + 8;
  const double bad_gamma = -1.0;
  std::memcpy(&gamma[gamma_at], &bad_gamma, 8);
  EXPECT_NE(errorOf(withChecksum(gamma)).find("gamma"), std::string::npos);
  std::string huge = good;  // a centre count far beyond the file
  for (int i = 0; i < 8; ++i) huge[40 + 16 + i] = static_cast<char>(0x7f);
  EXPECT_NE(errorOf(withChecksum(huge)).find("claims"), std::string::npos);
  std::string nan = good;  // the first centre coordinate
  const double not_a_number = std::nan("");
  std::memcpy(&nan[40 + 24], &not_a_number, 8);
  EXPECT_NE(errorOf(withChecksum(nan)).find("NaN"), std::string::npos);
  std::string dims = good;
  std::memset(&dims[16], 0, 8);  // d = 0
  EXPECT_NE(errorOf(withChecksum(dims)).find("dimensions"), std::string::npos);
  EXPECT_THROW(kfb::loadSurrogate("/nonexistent/dir/s.kfbs"), kfb::FileError);
}

TEST(SurrogateFile, TheCoordinatesTagRoundTripsAndAnUntaggedFileStaysVersionOne) {
  const MultiStageSurrogate s = twoStages();
  const std::string untagged = bytesOf(s);
  EXPECT_EQ(untagged[8], 1) << "a surrogate in the model's own coordinates is a version 1 file";
  const std::string tag = R"({"reduction":"craig-bampton","modes":6})";
  std::ostringstream out(std::ios::binary);
  kfb::writeSurrogate(s, out, tag);
  const std::string tagged = out.str();
  EXPECT_EQ(tagged[8], 2);
  EXPECT_EQ(tagged.size(), untagged.size() + 8 + tag.size());
  std::istringstream in(tagged, std::ios::binary);
  std::string read_tag = "not read";
  const MultiStageSurrogate back = kfb::readSurrogate(in, "tagged.kfbs", &read_tag);
  EXPECT_EQ(read_tag, tag);
  const Eigen::VectorXd x = Eigen::VectorXd::Random(5);
  EXPECT_EQ((back.evaluate(x) - s.evaluate(x)).norm(), 0.0);
  std::istringstream in_untagged(untagged, std::ios::binary);
  kfb::readSurrogate(in_untagged, "untagged.kfbs", &read_tag);
  EXPECT_EQ(read_tag, "");
  for (std::size_t size = 40; size < 48 + tag.size(); ++size)
    EXPECT_NE(errorOf(tagged.substr(0, size)), "accepted") << "truncated to " << size;
  std::string empty_tag = tagged;  // a version 2 file must carry a tag
  std::memset(&empty_tag[40], 0, 8);
  EXPECT_NE(errorOf(withChecksum(empty_tag)).find("coordinates tag"), std::string::npos);
  std::string long_tag = tagged;
  long_tag[41] = 0x20;  // 8192 + the tag's length
  EXPECT_NE(errorOf(withChecksum(long_tag)).find("coordinates tag"), std::string::npos);
  std::ostringstream sink(std::ios::binary);
  EXPECT_THROW(kfb::writeSurrogate(s, sink, std::string(kfb::kMaxCoordinatesTag + 1, 'x')),
               kfb::InvalidArgument);
}

TEST(SurrogateFile, AStageWithAnInputMapRoundTripsAsVersionThree) {
  MultiStageSurrogate s = twoStages();
  const Eigen::MatrixXd l = Eigen::MatrixXd::Random(2, 5);  // z ∈ R^2
  s.addStage(KernelExpansion(Kernel::linearGaussian(0.2), Eigen::MatrixXd::Random(6, 2),
                             Eigen::MatrixXd::Random(6, 3), l));
  const std::string bytes = bytesOf(s);
  EXPECT_EQ(bytes[8], 3);
  // Version 3: the (empty) tag's length, and per stage the map's row count and the map.
  EXPECT_EQ(bytes.size(),
            bytesOf(twoStages()).size() + 8 + 3 * 8 + (24 + 8 + 8 * (2 * 5 + 6 * 2 + 6 * 3)));
  const MultiStageSurrogate back = parse(bytes);
  ASSERT_EQ(back.numStages(), 4);
  EXPECT_FALSE(back.stages()[1].hasInputMap());
  EXPECT_TRUE(back.stages()[3].inputMap() == l);
  const Eigen::MatrixXd x = Eigen::MatrixXd::Random(20, 5);
  EXPECT_TRUE(back.evaluateRows(x) == s.evaluateRows(x));
  for (std::size_t size = 0; size < bytes.size(); size += 5)
    EXPECT_NE(errorOf(bytes.substr(0, size)), "accepted") << "truncated to " << size;
  // The last stage's map row count (after three stages and its own 24 header bytes).
  const std::size_t rows_at = bytesOf(twoStages()).size() - 8 + 8 + 3 * 8 + 24;
  std::string rows = bytes;
  rows[rows_at] = 9;  // a map of 9 rows: the centres' dimension no longer matches the bytes
  EXPECT_NE(errorOf(withChecksum(rows)), "accepted");
  for (int i = 0; i < 8; ++i) rows[rows_at + i] = static_cast<char>(0x7f);
  EXPECT_NE(errorOf(withChecksum(rows)).find("input map"), std::string::npos);
  std::string nan = bytes;
  const double not_a_number = std::nan("");
  std::memcpy(&nan[rows_at + 8], &not_a_number, 8);
  EXPECT_NE(errorOf(withChecksum(nan)).find("input map contain NaN"), std::string::npos);
}

TEST(SurrogateFile, AFailedSaveLeavesTheOldFileIntact) {
  const auto dir = std::filesystem::temp_directory_path() / "kfb-surrogate-atomic";
  std::filesystem::create_directories(dir);
  const auto path = dir / "s.kfbs";
  kfb::saveSurrogate(twoStages(), path.string());
  const auto before = std::filesystem::file_size(path);
  EXPECT_THROW(kfb::writeFileAtomically(path.string(),
                                        [](std::ostream& out) {
                                          out << "partial";
                                          throw kfb::FileError("simulated failure");
                                        }),
               kfb::FileError);
  EXPECT_EQ(std::filesystem::file_size(path), before);
  EXPECT_NO_THROW(kfb::loadSurrogate(path.string()));
  std::size_t entries = 0;
  for ([[maybe_unused]] const auto& e : std::filesystem::directory_iterator(dir)) ++entries;
  EXPECT_EQ(entries, 1u) << "a temporary file was left behind";
  std::filesystem::remove_all(dir);
}

}  // namespace
