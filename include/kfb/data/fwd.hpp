// SPDX-License-Identifier: BSD-3-Clause
#ifndef KFB_DATA_FWD_HPP_
#define KFB_DATA_FWD_HPP_

/// \file
/// \brief Forward declarations of data/ (training data) and their `double` aliases, with those of
/// the modules it builds on.

#include "kfb/ocp/fwd.hpp"

namespace kfb {

template <typename Scalar>
struct SampleSetTpl;
struct StartSpec;
struct StartShorthand;
class OpenLoopBatch;
class OpenLoopCheckpoint;
struct OpenLoopPart;
struct OpenLoopRecord;

using SampleSet = SampleSetTpl<double>;

}  // namespace kfb

#endif  // KFB_DATA_FWD_HPP_
