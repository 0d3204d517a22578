// SPDX-License-Identifier: BSD-3-Clause
// Reading sample sets (issue 20): 20 000 samples R³⁶ → R³⁶ (the size `kfb fit` was measured on),
// as CSV (as kfb writes it) and as the binary .kfbd, parsed from memory (no disk: the parser's
// own cost); and writing the CSV. Counters: numbers per second, MB per second of file.
#include <benchmark/benchmark.h>

#include <sstream>
#include <string>

#include "kfb/data/sample-set-file.hpp"
#include "kfb/data/sample-set.hpp"

namespace {

const kfb::SampleSet& samples() {
  static const kfb::SampleSet s = [] {
    std::srand(1);
    kfb::SampleSet out = kfb::SampleSet::empty(36, 36);
    for (long long k = 0; k < 200; ++k) {
      const Eigen::MatrixXd x = Eigen::MatrixXd::Random(100, 36);
      out.appendTrajectory(k, Eigen::VectorXd::LinSpaced(100, 0, 9.9), x, 0.5 * x.array().sin());
    }
    return out;
  }();
  return s;
}

template <typename Write>
std::string bytesOf(Write write) {
  std::ostringstream out;
  write(samples(), out);
  return out.str();
}

template <typename Read>
void readBack(benchmark::State& state, const std::string& bytes, Read read) {
  for (auto _ : state) {
    std::istringstream in(bytes);
    benchmark::DoNotOptimize(read(in, "<memory>"));
  }
  const double numbers = double(samples().size()) * (2 + 36 + 36);
  state.counters["numbers_per_s"] =
      benchmark::Counter(numbers, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB_per_s"] =
      benchmark::Counter(double(bytes.size()) / 1e6, benchmark::Counter::kIsIterationInvariantRate);
}

void BM_ReadCsv(benchmark::State& state) {
  static const std::string bytes = bytesOf(kfb::writeSampleSetCsv);
  readBack(state, bytes, kfb::readSampleSetCsv);
}
BENCHMARK(BM_ReadCsv)->Unit(benchmark::kMillisecond);

// Writing the same set as CSV (what `kfb data --csv` and the CSV exports pay), into memory.
void BM_WriteCsv(benchmark::State& state) {
  std::size_t bytes = 0;
  for (auto _ : state) {
    std::ostringstream out;
    kfb::writeSampleSetCsv(samples(), out);
    bytes = out.str().size();
    benchmark::DoNotOptimize(bytes);
  }
  const double numbers = double(samples().size()) * (2 + 36 + 36);
  state.counters["numbers_per_s"] =
      benchmark::Counter(numbers, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["MB"] = double(bytes) / 1e6;
}
BENCHMARK(BM_WriteCsv)->Unit(benchmark::kMillisecond);

// Format version 2 (the checksum over words) and 1 (over bytes), as the argument.
void BM_ReadBinary(benchmark::State& state) {
  const auto version = static_cast<std::uint32_t>(state.range(0));
  const std::string bytes = bytesOf(
      [version](const auto& s, std::ostream& out) { kfb::writeSampleSet(s, out, version); });
  readBack(state, bytes, kfb::readSampleSet);
}
BENCHMARK(BM_ReadBinary)->Arg(2)->Arg(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
