// SPDX-License-Identifier: BSD-3-Clause
// kfb reduce: the Craig-Bampton reduction of the GST model (kfb/ocp/reduced-gst-ocp.hpp) and how
// good it is — its error indicator, the reduced eigenfrequencies and the obstacle-free LQR values
// of the test starts against the full model's (docs/math/model-reduction.md).
#ifndef KFB_CLI_REDUCE_COMMAND_HPP_
#define KFB_CLI_REDUCE_COMMAND_HPP_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kfb::cli {

struct ReduceOptions {
  std::string config_path;        ///< empty: the default config
  std::vector<int> modes = {20};  ///< fixed-interface modes kept, one reduction each
};

/// One row per entry of options.modes, against the full model computed once.
/// \throws InvalidArgument for a model without a mesh (model.matrix_market) or modes out of range
nlohmann::json runReduce(const ReduceOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_REDUCE_COMMAND_HPP_
