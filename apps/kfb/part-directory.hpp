// SPDX-License-Identifier: BSD-3-Clause
// The one checkpoint of kfb's open-loop batches — the training grid in one process, its shards,
// the ranks of an MPI job, the aggregation rounds: a directory with one pair of files per solve,
// start-<index>.kfbd (its samples) and start-<index>.json (its record and a checksum of both,
// written last: a part is complete when its .json is there), keyed to what the solves depend on.
#ifndef KFB_CLI_PART_DIRECTORY_HPP_
#define KFB_CLI_PART_DIRECTORY_HPP_

#include <atomic>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "interruption.hpp"
#include "kfb/data/open-loop-checkpoint.hpp"
#include "kfb/data/start-grid.hpp"

namespace kfb::cli {

/// A part as the text of its record (JSON, with a checksum of record and samples) and the bytes
/// of its samples (.kfbd): what a part file pair holds and what MPI ranks send.
struct EncodedPart {
  std::string record, samples;
};
EncodedPart encodePart(const OpenLoopPart& part);
/// The part back. \throws FileError naming `source` if malformed or the checksum differs
OpenLoopPart decodePart(const EncodedPart& encoded, const std::string& source);

/// Deletes a part directory and all in it (nothing if missing). \throws FileError
void removePartDirectory(const std::filesystem::path& root);

class PartDirectory : public OpenLoopCheckpoint {
 public:
  /// What to do with parts of another key found in the directory.
  enum class OtherKey { kRefuse, kDiscard };

  /// Opens `root` (created if missing) for the `count` solves of the batch keyed `key`: parts
  /// of another key are refused or deleted; stray temporaries of an abandoned write are
  /// removed. While it lives, a signal lets the running solves finish (interruption::Grace).
  /// \param[in] starts the shorthand start each part must record (empty for a batch of full
  ///   states, which the key alone identifies)
  /// \throws InvalidArgument for parts of another key with OtherKey::kRefuse
  PartDirectory(std::filesystem::path root,
                const std::string& key,
                long count,
                std::vector<StartSpec> starts = {},
                OtherKey other = OtherKey::kDiscard);

  /// The complete part of solve `index`, converged or not; nothing if there is none. A corrupt
  /// or truncated part (its checksum, its start) is reported on stderr, deleted and not loaded.
  std::optional<OpenLoopPart> read(long index);
  /// The part a resumed run keeps: read() if its solve converged — a failed solve is retried,
  /// so that a failure of an interrupted or overloaded run does not stick.
  std::optional<OpenLoopPart> load(long index) override;
  /// Writes the part (atomically, samples first, the record last).
  void save(long index, const OpenLoopPart& part) override;
  bool stopRequested() const override { return interruption::requested(); }

  /// Converged parts loaded or saved through this object so far.
  long saved() const { return saved_.load(); }
  /// "57 of 130 solves saved in results/data/parts".
  std::string savedReport() const;
  /// Deletes the directory (once the merged data set is written). \throws FileError
  void remove();

  const std::filesystem::path& root() const { return root_; }
  /// The part files of solve `index` (ext "kfbd" or "json").
  std::filesystem::path partPath(long index, const char* ext) const {
    return partPath(root_, index, ext);
  }
  static std::filesystem::path partPath(const std::filesystem::path& root,
                                        long index,
                                        const char* ext);
  /// Whether `root` holds parts keyed `key` (without creating or changing anything).
  static bool holdsKey(const std::filesystem::path& root, const std::string& key);

  /// The complete parts in `root` of the batch keyed `key`, read only (kfb data --status may
  /// look while shards write).
  struct Count {
    long converged = 0, failed = 0, corrupt = 0;
  };
  static Count count(const std::filesystem::path& root,
                     const std::string& key,
                     long count,
                     const std::vector<StartSpec>& starts = {});

 private:
  /// The complete part of solve `index` in `root`, nothing if none. \throws FileError if corrupt
  static std::optional<OpenLoopPart> readChecked(const std::filesystem::path& root,
                                                 long index,
                                                 const std::vector<StartSpec>& starts);

  std::filesystem::path root_;
  long count_;
  std::vector<StartSpec> starts_;
  std::atomic<long> saved_{0};
  interruption::Grace grace_;
};

}  // namespace kfb::cli

#endif  // KFB_CLI_PART_DIRECTORY_HPP_
