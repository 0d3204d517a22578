// SPDX-License-Identifier: BSD-3-Clause
// The memory check of a command before it starts: from the config alone (no model assembled),
// each large step the command will take is estimated with the library's own estimates
// (kfb/memory-limit.hpp) and refused, naming the config keys that make it large, if it would
// not fit into the limit (--max-memory, default the available memory). The library checks the
// same estimates again where it allocates; this check only comes first and speaks in config keys.
#ifndef KFB_CLI_RESOURCE_CHECK_HPP_
#define KFB_CLI_RESOURCE_CHECK_HPP_

#include <string>

#include "config.hpp"
#include "kfb/fem/gst-model.hpp"

namespace kfb::cli {

/// The large steps a command takes.
struct Workload {
  bool modal_analysis = false;  ///< kfb model (only for n_q within the dense limit)
  bool lqr = false;             ///< the dense Riccati solve
  bool open_loop = false;       ///< collocation solves (initial mesh, output grid)
  int parallel_solves = 1;      ///< open-loop solves running at once (the batch's threads)
  int order = 4;                ///< collocation order of the open-loop solves
  bool closed_loop = false;     ///< CVODE simulations (dense Newton matrices, output grid)
  bool training = false;        ///< the two VKOGA stages on the pipeline's data
};

/// \brief Refuses the command if a step would need more memory than the limit.
/// \throws MemoryLimitError naming the config keys, the estimate and the limit
void checkResources(const Config& config, const Workload& work);

/// \brief Parses a --max-memory value: bytes, or a number with a k, M, G or T suffix (decimal,
/// e.g. "8G", "500M"). \throws InvalidArgument naming --max-memory
double parseMemorySize(const std::string& text);

/// \brief The model of the config, assembled after a one-line note on stderr when it is large
/// (what is assembled and the memory it takes), so that a long assembly does not look hung.
GstModelTpl<double> assembleModel(const Config& config);

}  // namespace kfb::cli

#endif  // KFB_CLI_RESOURCE_CHECK_HPP_
