// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/start-grid.hpp"

#include <cmath>
#include <string>

#include "kfb/data/start-shorthand.hpp"
#include "kfb/errors.hpp"
#include "kfb/fem/gst-model.hpp"
#include "kfb/ocp/gst-ocp.hpp"
#include "kfb/split-mix64.hpp"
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
  // Checked as a double before the cast: a huge span (or last − first overflowing to inf) would
  // not fit the integer.
  const double span = std::floor((last - first) / step + 1e-9) + 1;
  if (!(span <= 1e6)) internal::throwOutOfRange(key, span, "at most 10^6 grid values");
  const auto count = static_cast<long long>(span);
  std::vector<double> out;
  for (long long i = 0; i < count; ++i) out.push_back(first + double(i) * step);
  return out;
}

std::vector<StartSpec> obstacleTrainingStarts(const GstModelTpl<double>& model,
                                              const GridRange& dx,
                                              const GridRange& dy) {
  const auto body = makeGstBodyObstacle(model);
  return feasibleGridStarts(gstStartShorthand(model), model.stateDim(), &body, dx, dy);
}

std::vector<StartSpec> feasibleGridStarts(const StartShorthand& shorthand,
                                          Eigen::Index n,
                                          const StateConstraintsTpl<double>* constraints,
                                          const GridRange& dx,
                                          const GridRange& dy) {
  std::vector<StartSpec> starts;
  for (double x : dx.values("grid.dx"))
    for (double y : dy.values("grid.dy")) {
      const StartSpec start{x, y, 0, 0};
      if (!constraints || constraints->maxConstraint(shorthand.apply(start, n)) < 0)
        starts.push_back(start);
    }
  return starts;
}

namespace {

double uniform(SplitMix64& random, const std::array<double, 2>& range) {
  return range[0] + (range[1] - range[0]) * random.uniform();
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
  SplitMix64 random(seed);
  std::vector<StartSpec> starts(count);
  for (auto& s : starts) {
    s.dx = uniform(random, dx);
    s.dy = uniform(random, dy);
    s.vx = uniform(random, vx);
    s.vy = uniform(random, vy);
  }
  return starts;
}

}  // namespace kfb
