// SPDX-License-Identifier: BSD-3-Clause
// kfb reduce: the Craig-Bampton reduction of the GST model (kfb/ocp/reduced-gst-ocp.hpp) and how
// good it is — its error indicator, the reduced eigenfrequencies, the obstacle-free LQR values and
// (on request) the open-loop costs with the obstacle of the test starts against the full model's
// (docs/math/model-reduction.md).
#ifndef KFB_CLI_REDUCE_COMMAND_HPP_
#define KFB_CLI_REDUCE_COMMAND_HPP_

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace kfb::cli {

struct ReduceOptions {
  std::string config_path;        ///< empty: the default config
  std::vector<int> modes = {20};  ///< fixed-interface modes kept, one reduction each
  /// Open-loop solves with the obstacle from the test starts: "" none, "reduced" on each
  /// reduction, "compare" also on the full model, the reference of their relative errors.
  std::string open_loop;
};

/// One row per entry of options.modes, against the full model computed once.
/// A solve that fails is reported in its row and makes the command fail (kFailureKey).
/// \throws InvalidArgument for a model without a mesh (model.matrix_market), modes out of range
/// or an unknown open-loop mode; MemoryLimitError if the full-order solves would not fit
nlohmann::json runReduce(const ReduceOptions& options);

}  // namespace kfb::cli

#endif  // KFB_CLI_REDUCE_COMMAND_HPP_
