// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/start-grid.hpp"

#include <cmath>
#include <string>

#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/validation.hpp"

namespace kfb {

std::vector<double> GridRange::values(const char* name) const {
  const std::string key(name);
  requireFinite(key + ".first", first);
  requireFinite(key + ".last", last);
  requirePositive(key + ".step", step);
  if (!(first <= last))
    throw InvalidArgument(key + ": first = " + internal::formatValue(first) +
                          " must be <= last = " + internal::formatValue(last));
  const auto count = static_cast<long long>(std::floor((last - first) / step + 1e-9)) + 1;
  if (count > 1000000) internal::throwOutOfRange(key, count, "at most 10^6 grid values");
  std::vector<double> out;
  for (long long i = 0; i < count; ++i) out.push_back(first + double(i) * step);
  return out;
}

std::vector<StartSpec> obstacleTrainingStarts(const GstModelTpl<double>& model,
                                              const GridRange& dx,
                                              const GridRange& dy) {
  const auto obstacle = model.bodyObstacle();
  std::vector<StartSpec> starts;
  for (double x : dx.values("grid.dx"))
    for (double y : dy.values("grid.dy"))
      if (obstacle.maxConstraint(model.startState(x, y, 0, 0)) < 0) starts.push_back({x, y, 0, 0});
  return starts;
}

namespace {

// SplitMix64 (Steele, Lea & Flood 2014): tiny, full-period, and fixed by its definition.
std::uint64_t splitMix64(std::uint64_t& state) {
  std::uint64_t z = (state += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

double uniform(std::uint64_t& state, const std::array<double, 2>& range) {
  const double unit = double(splitMix64(state) >> 11) * 0x1.0p-53;  // [0, 1)
  return range[0] + (range[1] - range[0]) * unit;
}

}  // namespace

std::vector<StartSpec> uniformStarts(std::size_t count,
                                     std::uint64_t seed,
                                     const std::array<double, 2>& dx,
                                     const std::array<double, 2>& dy,
                                     const std::array<double, 2>& vx,
                                     const std::array<double, 2>& vy) {
  for (const auto* r : {&dx, &dy, &vx, &vy})
    if (!(std::isfinite((*r)[0]) && std::isfinite((*r)[1]) && (*r)[0] <= (*r)[1]))
      throw InvalidArgument("uniformStarts: a range [" + internal::formatValue((*r)[0]) + ", " +
                            internal::formatValue((*r)[1]) + "] is not finite and ordered");
  std::uint64_t state = seed;
  std::vector<StartSpec> starts(count);
  for (auto& s : starts) {
    s.dx = uniform(state, dx);
    s.dy = uniform(state, dy);
    s.vx = uniform(state, vx);
    s.vy = uniform(state, vy);
  }
  return starts;
}

}  // namespace kfb
