// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/sample-set.hpp"

#include <cmath>
#include <filesystem>
#include <sstream>

#include <gtest/gtest.h>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/errors.hpp"

namespace {

using kfb::SampleSet;

SampleSet threeTrajectories() {
  auto s = SampleSet::empty(3, 2);
  for (long long id : {4, 11, 2}) {
    const int n = 5 + static_cast<int>(id);
    const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(n, 0.0, 22.0);
    s.appendTrajectory(id, t, Eigen::MatrixXd::Random(n, 3), Eigen::MatrixXd::Random(n, 2));
  }
  return s;
}

void expectIdentical(const SampleSet& a, const SampleSet& b) {
  EXPECT_TRUE(a.x == b.x);
  EXPECT_TRUE(a.y == b.y);
  EXPECT_TRUE(a.time == b.time);
  EXPECT_EQ(a.trajectory, b.trajectory);
}

TEST(SampleSet, TrajectoriesAreCountedAndAppended) {
  const SampleSet s = threeTrajectories();
  EXPECT_EQ(s.size(), 9 + 16 + 7);
  EXPECT_EQ(s.numTrajectories(), 3);
  EXPECT_EQ(s.numTrajectoriesAmong({0, 1, 2, 31}), 2);  // rows of trajectories 4 and 2
  SampleSet twice = s;
  twice.append(s);
  EXPECT_EQ(twice.size(), 2 * s.size());
  EXPECT_EQ(twice.numTrajectories(), 3);
  auto other = SampleSet::empty(2, 2);
  EXPECT_THROW(twice.append(other), kfb::InvalidArgument);
  EXPECT_THROW(s.numTrajectoriesAmong({s.size()}), kfb::InvalidArgument);
  auto bad = SampleSet::empty(3, 2);
  Eigen::MatrixXd x = Eigen::MatrixXd::Ones(2, 3);
  x(1, 2) = std::nan("");
  EXPECT_THROW(bad.appendTrajectory(1, Eigen::Vector2d(0, 1), x, Eigen::MatrixXd::Ones(2, 2)),
               kfb::InvalidArgument);
  EXPECT_THROW(bad.appendTrajectory(1, Eigen::Vector2d(0, 1), Eigen::MatrixXd::Ones(3, 3),
                                    Eigen::MatrixXd::Ones(2, 2)),
               kfb::InvalidArgument);
}

TEST(SampleSet, RowsFromUndoesAnAppend) {
  const SampleSet s = threeTrajectories();
  SampleSet twice = s;
  twice.append(threeTrajectories());
  const SampleSet tail = twice.rowsFrom(s.size());
  EXPECT_EQ(tail.size(), twice.size() - s.size());
  EXPECT_TRUE(tail.x == twice.x.bottomRows(tail.size()));
  EXPECT_TRUE(tail.y == twice.y.bottomRows(tail.size()));
  EXPECT_TRUE(tail.time == twice.time.tail(tail.size()));
  EXPECT_EQ(tail.trajectory.front(), 4);
  expectIdentical(s.rowsFrom(0), s);
  EXPECT_EQ(s.rowsFrom(s.size()).size(), 0);
  EXPECT_THROW(s.rowsFrom(s.size() + 1), kfb::InvalidArgument);
  EXPECT_THROW(s.rowsFrom(-1), kfb::InvalidArgument);
  // rows(0, n) undoes an append too (the prefix), and rows() refuses ranges outside the set.
  expectIdentical(twice.rows(0, s.size()), s);
  expectIdentical(twice.rows(s.size(), tail.size()), tail);
  EXPECT_EQ(s.rows(1, 0).size(), 0);
  EXPECT_THROW(s.rows(1, s.size()), kfb::InvalidArgument);
  EXPECT_THROW(s.rows(0, -1), kfb::InvalidArgument);
}

TEST(SampleSetFile, BinaryAndCsvRoundTripsAreExact) {
  const SampleSet s = threeTrajectories();
  const auto dir = std::filesystem::temp_directory_path();
  const std::string bin = (dir / "kfb-samples.kfbd").string(),
                    csv = (dir / "kfb-samples.csv").string();
  kfb::saveSampleSetAuto(s, bin);
  kfb::saveSampleSetAuto(s, csv);
  expectIdentical(kfb::loadSampleSetAuto(bin), s);
  expectIdentical(kfb::loadSampleSetAuto(csv), s);  // 17 significant digits round-trip
  std::filesystem::remove(bin);
  std::filesystem::remove(csv);
}

// Lines cross the reader's 1 MiB blocks, and a stream that cannot seek (no size to reserve
// from) reads the same.
TEST(SampleSetFile, LargeCsvReadsExactlyAcrossBlocksAndWithoutSeeking) {
  std::srand(3);
  SampleSet s = SampleSet::empty(7, 5);
  for (long long k = 0; k < 40; ++k) {
    const Eigen::MatrixXd x = Eigen::MatrixXd::Random(250, 7);
    s.appendTrajectory(k, Eigen::VectorXd::LinSpaced(250, 0, 24.9), x, x.leftCols(5) * 1e-7);
  }
  std::ostringstream out;
  kfb::writeSampleSetCsv(s, out);
  ASSERT_GT(out.str().size(), std::size_t(2) << 20);
  std::istringstream in(out.str());
  expectIdentical(kfb::readSampleSetCsv(in, "big.csv"), s);

  struct ForwardOnly : std::stringbuf {  // seekoff fails, as for a pipe
    using std::stringbuf::stringbuf;
    pos_type seekoff(off_type, std::ios_base::seekdir, std::ios_base::openmode) override {
      return pos_type(off_type(-1));
    }
  } pipe(out.str());
  std::istream piped(&pipe);
  expectIdentical(kfb::readSampleSetCsv(piped, "pipe"), s);
}

// What C's strtod reads beyond std::from_chars' grammar is still accepted, with its value.
TEST(SampleSetFile, CsvNumbersInStrtodsOtherFormsAreRead) {
  std::istringstream in("trajectory,t,x0,y0\n+3,+0.5, 2,0x1p-2\n");
  const SampleSet s = kfb::readSampleSetCsv(in, "d.csv");
  EXPECT_EQ(s.trajectory[0], 3);
  EXPECT_EQ(s.time(0), 0.5);
  EXPECT_EQ(s.x(0, 0), 2.0);
  EXPECT_EQ(s.y(0, 0), 0.25);
}

std::string binaryBytes(const SampleSet& s, std::uint32_t version = kfb::kSampleSetFormatVersion) {
  std::ostringstream out(std::ios::binary);
  kfb::writeSampleSet(s, out, version);
  return out.str();
}

std::uint64_t littleEndian(const std::string& bytes, std::size_t at, std::size_t n) {
  std::uint64_t v = 0;
  for (std::size_t i = 0; i < n && at + i < bytes.size(); ++i)
    v |= std::uint64_t(static_cast<unsigned char>(bytes[at + i])) << (8 * i);
  return v;
}

// The trailers as docs/file-formats.md defines them, computed here from the bytes: FNV-1a-64 over
// the bytes (version 1), over the 64-bit little-endian words — the last one zero-padded — and
// then the byte count (version 2).
std::uint64_t byteChecksum(const std::string& body) {
  std::uint64_t h = 14695981039346656037ull;
  for (unsigned char c : body) h = (h ^ c) * 1099511628211ull;
  return h;
}
std::uint64_t wordChecksum(const std::string& body) {
  std::uint64_t h = 14695981039346656037ull;
  for (std::size_t at = 0; at < body.size(); at += 8)
    h = (h ^ littleEndian(body, at, 8)) * 1099511628211ull;
  return (h ^ body.size()) * 1099511628211ull;
}

TEST(SampleSetFile, BothFormatVersionsReadBackWithTheirChecksums) {
  const SampleSet s = threeTrajectories();
  const std::string v1 = binaryBytes(s, 1), v2 = binaryBytes(s, 2);
  ASSERT_EQ(v1.size(), v2.size());
  EXPECT_EQ(littleEndian(v1, 8, 4), 1u);
  EXPECT_EQ(littleEndian(v2, 8, 4), 2u);
  const std::size_t body = v1.size() - 8;
  EXPECT_EQ(v1.substr(12, body - 12), v2.substr(12, body - 12));  // the same layout
  EXPECT_EQ(littleEndian(v1, body, 8), byteChecksum(v1.substr(0, body)));
  EXPECT_EQ(littleEndian(v2, body, 8), wordChecksum(v2.substr(0, body)));
  for (const std::string* bytes : {&v1, &v2}) {
    std::istringstream in(*bytes, std::ios::binary);
    expectIdentical(kfb::readSampleSet(in, "d.kfbd"), s);
  }
  // An odd-sized body, as a future field would make: the zero-padded last word counts, and so
  // does the length (a trailing zero byte changes the checksum).
  EXPECT_NE(wordChecksum("abcdefghi"), wordChecksum(std::string("abcdefghi\0", 10)));
  // An empty set (a failed solve's part): arrays without storage, in both versions.
  for (std::uint32_t version : {1u, 2u}) {
    std::istringstream in(binaryBytes(SampleSet::empty(3, 2), version), std::ios::binary);
    EXPECT_EQ(kfb::readSampleSet(in, "empty.kfbd").size(), 0) << version;
  }
  std::ostringstream out;
  EXPECT_THROW(kfb::writeSampleSet(s, out, 3), kfb::InvalidArgument);
}

std::string binaryError(const std::string& bytes) {
  std::istringstream in(bytes, std::ios::binary);
  try {
    kfb::readSampleSet(in, "d.kfbd");
  } catch (const kfb::FileError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SampleSetFile, TruncatedOrCorruptBinaryFilesAreRejected) {
  const std::string bytes = binaryBytes(threeTrajectories());
  for (std::size_t size = 0; size < bytes.size(); size += 13)
    EXPECT_NE(binaryError(bytes.substr(0, size)), "accepted") << size;
  for (std::uint32_t version : {1u, 2u}) {  // a flipped bit anywhere in the body, either checksum
    const std::string original = binaryBytes(threeTrajectories(), version);
    for (std::size_t at = 40; at + 8 < original.size(); at += 97) {  // after the header
      std::string flipped = original;
      flipped[at] ^= char(1 << (at % 8));
      EXPECT_NE(binaryError(flipped).find("checksum"), std::string::npos) << version << " " << at;
    }
  }
  std::string version3 = bytes;
  version3[8] = 3;
  EXPECT_NE(binaryError(version3).find("reads 1 and 2"), std::string::npos);
  std::string huge = bytes;  // the sample count at offset 16
  huge[23] = 0x40;
  EXPECT_NE(binaryError(huge).find("claims"), std::string::npos);
  EXPECT_NE(binaryError("not a sample file at all").find("magic"), std::string::npos);
}

std::string csvError(const std::string& text) {
  std::istringstream in(text);
  try {
    kfb::readSampleSetCsv(in, "d.csv");
  } catch (const kfb::FileError& e) {
    return e.what();
  }
  return "accepted";
}

TEST(SampleSetFile, MalformedCsvIsRejectedWithLineAndColumn) {
  const std::string header = "trajectory,t,x0,x1,y0\n";
  EXPECT_EQ(csvError(header + "1,0.0,1,2,3\n2,0.5,1e-3,-2,4\n"), "accepted");
  EXPECT_NE(csvError("").find("empty"), std::string::npos);
  EXPECT_NE(csvError("t,x0,y0\n").find("line 1"), std::string::npos);
  EXPECT_NE(csvError("trajectory,t,x0,x2,y0\n").find("'x2'"), std::string::npos);
  EXPECT_NE(csvError("trajectory,t,x0,x1\n").find("no x or no y"), std::string::npos);
  EXPECT_NE(csvError(header + "1,0,1,2\n").find("line 2: 4 fields"), std::string::npos);
  EXPECT_NE(csvError(header + "1,0,1,2,3\n1,0,1,abc,3\n").find("line 3: column x1"),
            std::string::npos);
  EXPECT_NE(csvError(header + "1,0,1,nan,3\n").find("finite"), std::string::npos);
  EXPECT_NE(csvError(header + "1,0,1,1e999,3\n").find("finite"), std::string::npos);
  EXPECT_NE(csvError(header + "x,0,1,2,3\n").find("trajectory id"), std::string::npos);
  // A header alone is an empty set (found by the sample-set fuzzer: UB on an empty table).
  {
    std::istringstream in(header);
    const auto empty = kfb::readSampleSetCsv(in, "d.csv");
    EXPECT_EQ(empty.size(), 0);
    EXPECT_EQ(empty.inputDim(), 2);
  }
  // Windows line ends are accepted.
  EXPECT_EQ(csvError("trajectory,t,x0,y0\r\n1,0,1,2\r\n"), "accepted");
}

}  // namespace
