// The temporaries that runs killed before their end (SIGKILL, a scheduler's
// time limit, the OOM killer) leave beside their output: found, removed when
// their process is known to be dead, reported in one line.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace stewart {

/// What a clean-up of temporaries found (trace_file.h names them).
struct TemporaryCleanup {
  /// Temporaries of processes of this host that no longer run: removed.
  std::vector<std::string> removed;
  std::uintmax_t removed_bytes = 0;
  /// Temporaries named in the old form, without host and start time: their
  /// process cannot be told apart from a later one, so they are kept.
  std::vector<std::string> old_form;
  /// Temporaries of dead processes that could not be removed (with the
  /// system's reason).
  std::vector<std::string> unremovable;

  bool empty() const { return removed.empty() && old_form.empty() && unremovable.empty(); }
};

/// Removes the temporaries of `target` (its folder's files
/// ".<basename>.tmp.<host>.<pid>.<start>.<n>") whose process ran on this
/// host and no longer runs: no process `pid`, or one with another start
/// time. Temporaries of another host or of a live process are never
/// touched; those of the old form and those that could not be removed are
/// listed. Does nothing when this process cannot read its own start time
/// (no /proc: no process could be told dead). Never throws.
TemporaryCleanup RemoveDeadTemporaries(const std::string& target);

/// The same for every file of `folder` named ".<name>.tmp.<…>" whatever
/// <name> (the partial point files of a --resume folder).
TemporaryCleanup RemoveDeadTemporariesIn(const std::string& folder);

/// One line saying what `cleanup` removed and what it kept and why
/// ("removed 2 temporaries of dead runs (5.1 MB): …"), or "" when it found
/// nothing.
std::string DescribeCleanup(const TemporaryCleanup& cleanup);

}  // namespace stewart
