// Internal to lib/stewart/io/: the output file on disk (no HDF5): whether a
// target can be written, its temporary's name, the sync and the atomic
// rename that publish it.
#pragma once

#include <string>

namespace stewart::io_detail {

/// The folder of `path` ("." for a bare name, "/" for "/x").
std::string FolderOf(const std::string& path);
/// The last component of `path` (empty when it ends in '/').
std::string BasenameOf(const std::string& path);
/// strerror(error).
std::string ErrnoText(int error);

/// TraceFile::CheckWritable: throws OutputError, one line naming `path`,
/// unless `path` can be created (or, with `overwrite`, replaced).
void CheckOutputPath(const std::string& path, bool overwrite);

/// A new temporary name next to `path`:
/// "<folder>/.<basename>.tmp.<host>.<pid>.<start>.<n>" (temporary_names.h),
/// n counting the temporaries of the process.
std::string TemporaryPathFor(const std::string& path);

/// fsync()s the file at `path`: 0, or the errno of a failed sync (a file
/// that cannot be opened, or a file system that does not sync, counts as 0).
int SyncToDisk(const std::string& path);

/// Renames `temporary` to `target`, atomically. Without `overwrite` an
/// existing target is not replaced. Returns 0, or the errno of the failure
/// (EEXIST: the target exists).
int MoveIntoPlace(const std::string& temporary, const std::string& target, bool overwrite);

}  // namespace stewart::io_detail
