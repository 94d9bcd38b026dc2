#include "stewart/io/output_path.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

#include "stewart/io/message_text.h"
#include "stewart/io/object_path.h"
#include "stewart/io/output_error.h"
#include "stewart/io/temporary_names.h"

namespace stewart::io_detail {
namespace {

std::atomic<long> g_temporary_counter{0};

// Throws OutputError if the existing `path` may not be replaced.
void CheckExistingTarget(const std::string& path, const struct stat& st, bool overwrite) {
  if (S_ISDIR(st.st_mode)) throw OutputError("output path " + Quote(path) + " is a folder");
  if (!S_ISREG(st.st_mode)) {
    throw OutputError("output path " + Quote(path) + " exists and is not a regular file");
  }
  if (!overwrite) {
    throw OutputError("output file " + Quote(path) +
                      " already exists; not replacing it without --force");
  }
}

// Throws OutputError unless the folder of `path` exists and is writable.
void CheckFolder(const std::string& path) {
  const std::string folder = FolderOf(path);
  struct stat st {};
  if (::stat(folder.c_str(), &st) != 0) {
    throw OutputError("folder " + Quote(folder) + " of output file " + Quote(path) +
                      " does not exist (" + ErrnoText(errno) + ")");
  }
  if (!S_ISDIR(st.st_mode)) {
    throw OutputError(Quote(folder) + " (folder of output file " + Quote(path) +
                      ") is not a folder");
  }
  if (::access(folder.c_str(), W_OK | X_OK) != 0) {
    throw OutputError("folder " + Quote(folder) + " of output file " + Quote(path) +
                      " is not writable (" + ErrnoText(errno) + ")");
  }
}

}  // namespace

std::string FolderOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

std::string BasenameOf(const std::string& path) {
  const std::size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? path : path.substr(slash + 1);
}

std::string ErrnoText(int error) { return std::strerror(error); }

void CheckOutputPath(const std::string& path, bool overwrite) {
  if (path.empty()) throw OutputError("output path is empty");
  if (path == "-") {
    throw OutputError(
        "output path '-': an HDF5 trace cannot go to standard output (it needs a "
        "seekable file); name a file, e.g. -o out.h5");
  }
  if (BasenameOf(path).empty()) {
    throw OutputError("output path " + Quote(path) + " names a folder, not a file");
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    CheckExistingTarget(path, st, overwrite);
  } else if (errno != ENOENT) {
    throw OutputError("cannot access output path " + Quote(path) + ": " + ErrnoText(errno));
  }
  CheckFolder(path);
}

std::string TemporaryPathFor(const std::string& path) {
  const std::string prefix = (path.find('/') == std::string::npos) ? "" : FolderOf(path) + "/";
  return prefix + "." + BasenameOf(path) + ".tmp." +
         TemporarySuffix(g_temporary_counter.fetch_add(1));
}

int SyncToDisk(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return 0;
  const int rc = ::fsync(fd);
  const int error = errno;
  ::close(fd);
  return (rc != 0 && error != EINVAL && error != EROFS) ? error : 0;
}

int MoveIntoPlace(const std::string& temporary, const std::string& target, bool overwrite) {
  if (overwrite) return std::rename(temporary.c_str(), target.c_str()) == 0 ? 0 : errno;
#ifdef RENAME_NOREPLACE
  if (::renameat2(AT_FDCWD, temporary.c_str(), AT_FDCWD, target.c_str(), RENAME_NOREPLACE) == 0) {
    return 0;
  }
  if (errno != EINVAL && errno != ENOSYS && errno != ENOTSUP) return errno;
#endif
  // No atomic no-replace rename here: check, then rename.
  struct stat st {};
  if (::stat(target.c_str(), &st) == 0) return EEXIST;
  return std::rename(temporary.c_str(), target.c_str()) == 0 ? 0 : errno;
}

}  // namespace stewart::io_detail
