// SPDX-License-Identifier: BSD-3-Clause
#include "kfb/data/start-design.hpp"

#include <cmath>
#include <string>

#include "kfb/data/start-shorthand.hpp"
#include "kfb/errors.hpp"
#include "kfb/ocp/state-constraints.hpp"
#include "kfb/split-mix64.hpp"
#include "kfb/validation.hpp"

namespace kfb {

void StartBox::validate(const char* name) const {
  const std::pair<const char*, const std::array<double, 2>*> ranges[] = {
      {"dx", &dx}, {"dy", &dy}, {"vx", &vx}, {"vy", &vy}};
  for (const auto& [key, r] : ranges)
    if (!(std::isfinite((*r)[0]) && std::isfinite((*r)[1]) && (*r)[0] <= (*r)[1]))
      throw InvalidArgument(std::string(name) + "." + key + " = [" +
                            internal::formatValue((*r)[0]) + ", " + internal::formatValue((*r)[1]) +
                            "] is out of range: expected finite [min, max] with min <= max");
}

double radicalInverse(std::uint64_t index, unsigned base) {
  double inverse = 0, scale = 1.0 / base;
  for (; index > 0; index /= base, scale /= base) inverse += double(index % base) * scale;
  return inverse;
}

std::vector<StartSpec> feasibleStarts(StartSequence sequence,
                                      std::size_t count,
                                      std::uint64_t seed,
                                      const StartBox& box,
                                      const StartShorthand& shorthand,
                                      Eigen::Index n,
                                      const StateConstraintsTpl<double>* constraints,
                                      std::size_t* draws) {
  box.validate("box");
  SplitMix64 random(seed);
  auto at = [](const std::array<double, 2>& r, double unit) { return r[0] + (r[1] - r[0]) * unit; };
  std::vector<StartSpec> starts;
  const std::size_t max_draws = 100 * count;
  std::size_t k = 0;
  for (; starts.size() < count && k < max_draws; ++k) {
    StartSpec s;
    if (sequence == StartSequence::kUniform) {  // the order of uniformStarts()
      s.dx = at(box.dx, random.uniform());
      s.dy = at(box.dy, random.uniform());
      s.vx = at(box.vx, random.uniform());
      s.vy = at(box.vy, random.uniform());
    } else {
      const std::uint64_t index = seed + k + 1;  // point 0 is the box's corner
      s = {at(box.dx, radicalInverse(index, 2)), at(box.dy, radicalInverse(index, 3)),
           at(box.vx, radicalInverse(index, 5)), at(box.vy, radicalInverse(index, 7))};
    }
    if (!constraints || constraints->maxConstraint(shorthand.apply(s, n)) < 0) starts.push_back(s);
  }
  if (draws) *draws = k;
  if (starts.size() < count)
    throw InvalidArgument("box: only " + std::to_string(starts.size()) + " of " +
                          std::to_string(k) + " starts drawn from it lie outside the obstacle (" +
                          std::to_string(count) + " wanted)");
  return starts;
}

}  // namespace kfb
