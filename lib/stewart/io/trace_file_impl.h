// Internal to lib/stewart/io/: the state of a TraceFile, shared with its
// RunWriters.
//
// Why the file is flushed before every close, and what "broken" means:
// HDF5 1.10 mishandles a close whose final flush fails (a full disk, an I/O
// error): it frees the object but keeps its id, and the library's exit
// handler then crashes on it (fixed upstream in 1.14.1). So (1) raw data is
// never cached (no chunk cache, no sieve buffer): a failed raw write fails
// its own H5Dwrite, harmlessly; (2) the file is flushed (H5Fflush, whose
// failure is harmless) before any handle of it is closed; (3) if that flush
// fails the file is "broken": its descriptor is swapped for an anonymous
// in-memory file, so that the remaining flushes and closes succeed, and the
// temporary is unlinked. A broken file can only be aborted.
#pragma once

#include <atomic>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <H5Cpp.h>

#include "stewart/io/hdf5_error.h"
#include "stewart/io/message_text.h"
#include "stewart/io/object_path.h"
#include "stewart/io/trace_file.h"

namespace stewart {

struct TraceFile::Impl {
  enum class Phase { kOpen, kCommitted, kAborted, kKept };

  std::string path, temporary_path, version;
  std::string kept_path;  // set when Commit() could not move the file into place
  bool overwrite = false;
  Phase phase = Phase::kOpen;
  int slot = -1;  // in the temporary registry (temporary_registry.h)
  std::unique_ptr<H5::H5File> file;
  std::vector<std::weak_ptr<RunWriter::State>> runs;
  std::string broken;  // why the file can no longer be written; empty while healthy
  // False once the file may have stopped taking samples (being committed,
  // aborted or broken): RunWriter::OnSample reads it without the lock and
  // then checks under the lock why. Set (only ever to false) with the lock.
  std::atomic<bool> accepting{true};

  std::string Describe() const { return "trace file " + Quote(path); }
  // The members below must be called with Hdf5Mutex() held.
  // Throws OutputError unless the file is open and healthy.
  void RequireWritable(const std::string& action) const;
  // Flushes the file; on failure marks it broken and neutralises it.
  // Returns whether the file is healthy. Never throws.
  bool CheckHealth() noexcept;
  // Swaps the file's descriptor for an in-memory file and unlinks the
  // temporary, so that HDF5 can flush and close without errors.
  void Neutralize() noexcept;
  // Forgets the runs that are gone, and remembers `run`.
  void AddRun(const std::shared_ptr<RunWriter::State>& run);
  // Closes every run, then the file. Never throws.
  void CloseQuietlyAll() noexcept;
  // Flushes every live run, checks the file's health, closes the runs and
  // then the file. Throws OutputError or H5::Exception.
  void CloseForCommit();
  // Sets `phase` (locks) and leaves the temporary registry.
  void Close(Phase to);
  // Closes everything and removes the temporary file. Never throws; locks.
  void Discard() noexcept;
};

namespace io_detail {

// Like Guarded, for an operation writing `impl`'s file: on an HDF5 failure
// the file's health is checked (and a broken file neutralised) before the
// OutputError is thrown.
template <typename F>
auto GuardedWrite(TraceFile::Impl& impl, const std::string& what, F&& body) -> decltype(body()) {
  return Guarded(what, std::forward<F>(body), [&impl] { impl.CheckHealth(); });
}

}  // namespace io_detail
}  // namespace stewart
