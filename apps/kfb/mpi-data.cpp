// SPDX-License-Identifier: BSD-3-Clause
// mpirun kfb data: the obstacle grid's solves handed out one start at a time by rank 0 (dynamic
// load balancing: solves near the obstacle cost ten times the others), each rank solving on its
// own threads; every finished part is checkpointed to <out>/parts, the parts are gathered on
// rank 0, which writes the one data set a single process would write. Compiled with KFB_WITH_MPI.
#include <mpi.h>

#include <atomic>
#include <chrono>
#include <climits>
#include <iostream>
#include <memory>
#include <mutex>
#include <thread>

#include "config.hpp"
#include "distributed-data.hpp"
#include "kfb/errors.hpp"
#include "progress-line.hpp"

namespace kfb::cli {
namespace {

using json = nlohmann::json;
namespace fs = std::filesystem;

constexpr int kTagRequest = 1, kTagIndex = 2, kTagFinished = 3;

void check(int code, const char* call) {
  if (code != MPI_SUCCESS) {
    char text[MPI_MAX_ERROR_STRING];
    int length = 0;
    MPI_Error_string(code, text, &length);
    throw NumericalError(std::string("MPI: ") + call + " failed: " + std::string(text, length));
  }
}

// Rank 0's dispatcher: answers each request with the next start index (−1 when none is left)
// until every other rank has reported that its threads are done. It polls (MPI_Test + a short
// sleep) instead of blocking in MPI_Recv, which in Open MPI spins a core that rank 0's own
// solver threads need.
void dispatch(int ranks, const std::function<long()>& next) {
  int finished = 0;
  while (finished < ranks - 1) {
    int dummy = 0, flag = 0;
    MPI_Request request;
    MPI_Status status;
    check(MPI_Irecv(&dummy, 1, MPI_INT, MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &request),
          "MPI_Irecv");
    while (!flag) {
      check(MPI_Test(&request, &flag, &status), "MPI_Test");
      if (!flag) std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    if (status.MPI_TAG == kTagFinished) {
      ++finished;
      continue;
    }
    long index = next();
    check(MPI_Send(&index, 1, MPI_LONG, status.MPI_SOURCE, kTagIndex, MPI_COMM_WORLD), "MPI_Send");
  }
}

json runOnRanks(const PipelineOptions& options, int rank, int ranks) {
  const Config config = loadConfigOrDefaults(options.config_path);
  checkResources(config, pipelineWorkload(config, false, false));
  const Plant plant = loadPlant(config);
  const fs::path dir = dataDirectory(options);
  const auto starts = obstacleStarts(config, plant);
  const long total = static_cast<long>(starts.size());
  // Rank 0 prepares the directory (another config's parts refused, or deleted with --force),
  // then every rank opens it to write its parts.
  std::unique_ptr<PartDirectory> checkpoint;
  if (rank == 0)
    checkpoint = trainingGridParts(
        dir, config, starts,
        options.force ? PartDirectory::OtherKey::kDiscard : PartDirectory::OtherKey::kRefuse);
  check(MPI_Barrier(MPI_COMM_WORLD), "MPI_Barrier");
  if (rank != 0)
    checkpoint = trainingGridParts(dir, config, starts, PartDirectory::OtherKey::kRefuse);

  // Resume: rank 0 reads the parts a previous run left and hands out only the others.
  std::vector<std::optional<OpenLoopPart>> parts(starts.size());
  std::vector<long> todo;
  if (rank == 0) {
    for (long i = 0; i < total; ++i) {
      parts[static_cast<std::size_t>(i)] = checkpoint->load(i);
      if (!parts[static_cast<std::size_t>(i)]) todo.push_back(i);
    }
  }
  long todo_count = static_cast<long>(todo.size());
  check(MPI_Bcast(&todo_count, 1, MPI_LONG, 0, MPI_COMM_WORLD), "MPI_Bcast");
  const long resumed = total - todo_count;

  const OpenLoopBatch batch = obstacleBatch(config, plant);
  std::atomic<long> cursor{0};
  auto local_next = [&]() -> long {
    const long c = cursor.fetch_add(1);
    return c < todo_count ? todo[static_cast<std::size_t>(c)] : -1;
  };
  std::mutex mpi_mutex;  // MPI_THREAD_SERIALIZED: one thread in MPI at a time
  auto remote_next = [&]() -> long {
    std::lock_guard<std::mutex> lock(mpi_mutex);
    int dummy = 0;
    long index = -1;
    check(MPI_Send(&dummy, 1, MPI_INT, 0, kTagRequest, MPI_COMM_WORLD), "MPI_Send");
    check(MPI_Recv(&index, 1, MPI_LONG, 0, kTagIndex, MPI_COMM_WORLD, MPI_STATUS_IGNORE),
          "MPI_Recv");
    return index;
  };

  std::string mine;  // this rank's new parts, serialized for the gather
  long solved = 0;
  std::unique_ptr<ProgressLine> progress;
  if (rank == 0)
    progress = std::make_unique<ProgressLine>("open-loop solves on " + std::to_string(ranks) +
                                              " ranks (handed out)");
  std::thread dispatcher;
  if (rank == 0) dispatcher = std::thread(dispatch, ranks, std::function<long()>(local_next));
  try {
    batch.runScheduled(
        starts, rank == 0 ? std::function<long()>(local_next) : std::function<long()>(remote_next),
        [&](long i, OpenLoopPart&& part) {
          checkpoint->save(i, part);  // a rerun resumes from here
          mine += serializePart(i, part);
          ++solved;
          if (progress) progress->update(std::min(cursor.load(), todo_count), todo_count);
        });
  } catch (...) {
    if (dispatcher.joinable()) dispatcher.detach();  // the caller aborts the job
    throw;
  }
  if (rank == 0) {
    dispatcher.join();
  } else {
    int dummy = 0;
    check(MPI_Send(&dummy, 1, MPI_INT, 0, kTagFinished, MPI_COMM_WORLD), "MPI_Send");
  }
  progress.reset();

  // Gather the new parts on rank 0.
  if (mine.size() > static_cast<std::size_t>(INT_MAX))
    throw InvalidArgument("MPI gather: rank " + std::to_string(rank) + " holds " +
                          std::to_string(mine.size()) +
                          " bytes of parts, more than one MPI message carries (2^31): use more "
                          "ranks, or kfb data --shard and kfb data merge");
  int size = static_cast<int>(mine.size());
  std::vector<int> sizes(static_cast<std::size_t>(ranks)), offsets(static_cast<std::size_t>(ranks));
  check(MPI_Gather(&size, 1, MPI_INT, sizes.data(), 1, MPI_INT, 0, MPI_COMM_WORLD), "MPI_Gather");
  std::string gathered;
  if (rank == 0) {
    long long sum = 0;
    for (int r = 0; r < ranks; ++r) {
      offsets[static_cast<std::size_t>(r)] = static_cast<int>(sum);
      sum += sizes[static_cast<std::size_t>(r)];
    }
    if (sum > INT_MAX)
      throw InvalidArgument("MPI gather: " + std::to_string(sum) +
                            " bytes of parts exceed one MPI message (2^31): use kfb data "
                            "--shard and kfb data merge");
    gathered.resize(static_cast<std::size_t>(sum));
  }
  const auto gather_start = std::chrono::steady_clock::now();
  check(MPI_Gatherv(mine.data(), size, MPI_BYTE, gathered.data(), sizes.data(), offsets.data(),
                    MPI_BYTE, 0, MPI_COMM_WORLD),
        "MPI_Gatherv");
  const double gather_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - gather_start).count();
  std::vector<long> solved_per_rank(static_cast<std::size_t>(ranks));
  check(MPI_Gather(&solved, 1, MPI_LONG, solved_per_rank.data(), 1, MPI_LONG, 0, MPI_COMM_WORLD),
        "MPI_Gather");
  if (rank != 0) return nullptr;

  deserializeParts(gathered, parts);
  const ObstacleStage from_ranks = [&](const OpenLoopBatch&, const std::vector<StartSpec>&) {
    std::vector<OpenLoopPart> ordered;
    for (std::size_t i = 0; i < parts.size(); ++i) {
      if (!parts[i]) throw NumericalError("MPI: start " + std::to_string(i) + " was never solved");
      ordered.push_back(std::move(*parts[i]));
    }
    return OpenLoopBatch::assemble(std::move(ordered), plant.ocp.stateDim());
  };
  json out = runData(options, from_ranks);
  out["mpi"] = {{"ranks", ranks},
                {"solved_per_rank", solved_per_rank},
                {"resumed_parts", resumed},
                {"gathered_bytes", gathered.size()},
                {"gather_seconds", gather_seconds}};
  return out;
}

}  // namespace

json runDataMpi(const PipelineOptions& options) {
  int provided = 0;
  check(MPI_Init_thread(nullptr, nullptr, MPI_THREAD_SERIALIZED, &provided), "MPI_Init_thread");
  int rank = 0, ranks = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  try {
    if (provided < MPI_THREAD_SERIALIZED)
      throw InvalidArgument("this MPI library provides thread level " + std::to_string(provided) +
                            "; kfb data needs MPI_THREAD_SERIALIZED");
    json out = runOnRanks(options, rank, ranks);
    MPI_Finalize();
    return out;
  } catch (const std::exception& e) {
    // A failing rank must not leave the others waiting for it: report and end the whole job.
    const bool bad_input =
        dynamic_cast<const InvalidArgument*>(&e) || dynamic_cast<const FileError*>(&e);
    std::cerr << "kfb (rank " << rank << " of " << ranks << "): " << e.what() << "\n";
    MPI_Abort(MPI_COMM_WORLD, bad_input ? 2 : 3);
    return nullptr;
  }
}

}  // namespace kfb::cli
