// Internal to lib/stewart/io/: the temporary files of the live TraceFiles,
// for TraceFile::RemoveAllTemporaries() from a signal handler: fixed
// storage, lock-free atomics, unlink() only.
#pragma once

#include <string>

namespace stewart::io_detail {

/// Records `path` (before the file exists, so that a signal never leaves it
/// behind). Returns its slot, or −1 when the path is too long or every slot
/// is taken (then the file is still removed by Abort/the destructor, not on
/// a signal).
int RegisterTemporary(const std::string& path);

/// Forgets the slot (−1: nothing).
void UnregisterTemporary(int slot);

/// Unlinks every registered path. Async-signal-safe.
void UnlinkRegisteredTemporaries() noexcept;

}  // namespace stewart::io_detail
