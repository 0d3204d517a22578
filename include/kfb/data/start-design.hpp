// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_START_DESIGN_HPP_
#define KFB_DATA_START_DESIGN_HPP_

#include <array>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "kfb/data/fwd.hpp"
#include "kfb/data/start-grid.hpp"

namespace kfb {

/// \brief A box of starts [dx] × [dy] × [vx] × [vy], each a [min, max] pair.
struct StartBox {
  std::array<double, 2> dx{0, 0}, dy{0, 0}, vx{0, 0}, vy{0, 0};
  /// \throws InvalidArgument naming `name`.dx … unless each range is finite with min ≤ max
  void validate(const char* name) const;
};

/// \brief How the points of a box are drawn: independently uniform (SplitMix64 from the seed),
/// or the 4-D Halton sequence (bases 2, 3, 5, 7), a low-discrepancy design that fills the box
/// evenly; for it the seed is the number of leading points skipped.
enum class StartSequence { kUniform, kHalton };

/// \brief The first `count` points of the sequence in `box` whose state
/// shorthand.apply(start, n) satisfies every constraint strictly (max C < 0; all points
/// without constraints), in sequence order. Platform-independent.
/// \param[in] sequence uniform or Halton \param[in] count points wanted
/// \param[in] seed SplitMix64 seed (uniform) or leading points skipped (Halton)
/// \param[in] box where \param[in] shorthand, n how a point becomes a state of size n
/// \param[in] constraints what it must satisfy (null: nothing)
/// \param[out] draws points of the sequence looked at (if not null)
/// \throws InvalidArgument if fewer than one point in 100 is feasible, or for a bad box
std::vector<StartSpec> feasibleStarts(StartSequence sequence,
                                      std::size_t count,
                                      std::uint64_t seed,
                                      const StartBox& box,
                                      const StartShorthand& shorthand,
                                      Eigen::Index n,
                                      const StateConstraintsTpl<double>* constraints,
                                      std::size_t* draws = nullptr);

/// \brief The radical inverse of `index` in `base` (∈ [0, 1)): the Halton sequence's coordinate.
double radicalInverse(std::uint64_t index, unsigned base);

}  // namespace kfb

#endif  // KFB_DATA_START_DESIGN_HPP_
