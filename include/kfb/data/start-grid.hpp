// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_START_GRID_HPP_
#define KFB_DATA_START_GRID_HPP_

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kfb/data/fwd.hpp"

namespace kfb {

/// \brief A rigid-translation start [dx dy vx vy] (docs/benchmark.md §5).
struct StartSpec {
  double dx = 0, dy = 0, vx = 0, vy = 0;
  std::array<double, 4> array() const { return {dx, dy, vx, vy}; }
};

/// \brief An inclusive equidistant range first, first + step, …, ≤ last.
struct GridRange {
  double first = 0, last = 0, step = 1;
  /// The values; the last is included up to a rounding tolerance of step·1e-9.
  /// \throws InvalidArgument naming `name` unless step > 0 and first ≤ last (finite).
  std::vector<double> values(const char* name) const;
};

/// \brief The obstacle training grid (§5): all (dx, dy) of the two ranges, zero velocity, except
/// the starts where some node of the body — clamped nodes included — lies in the closed ball.
std::vector<StartSpec> obstacleTrainingStarts(const GstModelTpl<double>& model,
                                              const GridRange& dx,
                                              const GridRange& dy);
/// \brief The same grid for any problem: all (dx, dy) at zero velocity whose state
/// shorthand.apply(start, n) satisfies every constraint strictly (max C < 0); all of them without
/// constraints (null).
std::vector<StartSpec> feasibleGridStarts(const StartShorthand& shorthand,
                                          Eigen::Index n,
                                          const StateConstraintsTpl<double>* constraints,
                                          const GridRange& dx,
                                          const GridRange& dy);

/// \brief `count` starts drawn uniformly from the box [dx] × [dy] × [vx] × [vy] (each a
/// [min, max] pair) by SplitMix64 from `seed`: the same sequence on every platform (unlike
/// std::uniform_real_distribution, whose algorithm the standard leaves open).
std::vector<StartSpec> uniformStarts(std::size_t count,
                                     std::uint64_t seed,
                                     const std::array<double, 2>& dx,
                                     const std::array<double, 2>& dy,
                                     const std::array<double, 2>& vx,
                                     const std::array<double, 2>& vy);

}  // namespace kfb

#endif  // KFB_DATA_START_GRID_HPP_
