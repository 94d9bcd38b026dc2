// `stewart-run merge`: joins the shard files of one experiment (written with
// `--shard I/N`, see runner.h) into the file the unsharded run would have
// written. Uses only TraceFile and TraceReader (io/hdf5_writer.h).
#pragma once

#include <atomic>
#include <cstddef>
#include <string>
#include <vector>

#include "stewart/common/user_error.h"

namespace stewart {

/// Shard files that do not fit together: not shard files, from different
/// experiments (root `spec_name`, `spec_hash` or `version` differ), or points
/// missing or held by more than one shard. One line naming the files or the
/// points (the first few of them). A UserError (common/user_error.h).
class MergeError : public UserError {
 public:
  using UserError::UserError;
};

/// What MergeShards did.
struct MergeOutcome {
  std::size_t points = 0;    // runs or sweep points written
  bool committed = false;    // the output file is in place
  bool interrupted = false;  // `cancel` was set: nothing was written
};

/// Checks that the files `shard_paths` are shards of one experiment that
/// together hold each of its runs or sweep points exactly once, then writes
/// `output_path` through a temporary file renamed into place: the root
/// attributes without the shard marks, every point's group copied from its
/// shard in spec order and, for a sweep, `/summary` with the shards' rows in
/// spec order (base run, then sweep_index). Stops without writing when
/// `cancel` becomes true. Throws MergeError for shards that do not fit,
/// OutputError when a shard cannot be read or the output cannot be written
/// (an existing one is replaced only with `overwrite`).
MergeOutcome MergeShards(const std::string& output_path,
                         const std::vector<std::string>& shard_paths, bool overwrite,
                         const std::atomic<bool>* cancel = nullptr);

}  // namespace stewart
