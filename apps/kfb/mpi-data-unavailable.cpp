// SPDX-License-Identifier: BSD-3-Clause
// runDataMpi in a build without MPI (KFB_WITH_MPI off): a clear error instead of a silent
// single-process run under mpirun (where every rank would redo the whole grid).
#include "distributed-data.hpp"
#include "kfb/errors.hpp"

namespace kfb::cli {

nlohmann::json runDataMpi(const PipelineOptions&) {
  throw InvalidArgument(
      "kfb was built without MPI (KFB_WITH_MPI=OFF), but runs under mpirun: rebuild with "
      "-DKFB_WITH_MPI=ON (libopenmpi-dev), or use kfb data --shard i/K and kfb data merge");
}

}  // namespace kfb::cli
