#include "stewart/io/trace_file_impl.h"

#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>

#include "stewart/io/hdf5_objects.h"
#include "stewart/io/message_text.h"
#include "stewart/io/run_writer_state.h"
#include "stewart/io/temporary_registry.h"

namespace stewart {

using namespace io_detail;

void TraceFile::Impl::RequireWritable(const std::string& action) const {
  switch (phase) {
    case Phase::kOpen:
      if (!file) throw OutputError("cannot " + action + ": " + Describe() + " is being closed");
      if (!broken.empty()) {
        throw OutputError("cannot " + action + ": an earlier write to " + Describe() + " failed (" +
                          broken + ")");
      }
      return;
    case Phase::kCommitted:
      throw OutputError("cannot " + action + ": " + Describe() + " is already committed");
    case Phase::kAborted:
      throw OutputError("cannot " + action + ": " + Describe() + " was aborted");
    case Phase::kKept:
      throw OutputError("cannot " + action + ": " + Describe() + " is closed (kept at " +
                        Quote(temporary_path) + ")");
  }
}

bool TraceFile::Impl::CheckHealth() noexcept {
  if (!file) return false;
  if (!broken.empty()) return false;
  if (H5Fflush(file->getId(), H5F_SCOPE_LOCAL) >= 0) return true;
  broken = Hdf5Error("cannot flush");
  accepting.store(false);
  Neutralize();
  return false;
}

void TraceFile::Impl::Neutralize() noexcept {
  void* handle = nullptr;
  if (file && H5Fget_vfd_handle(file->getId(), H5P_DEFAULT, &handle) >= 0 && handle != nullptr) {
    const int fd = *static_cast<int*>(handle);  // the sec2 driver's descriptor
    const int spare = ::memfd_create("stewart-discarded-trace", MFD_CLOEXEC);
    if (spare < 0 || ::dup2(spare, fd) < 0) {
      (void)::ftruncate(fd, 0);  // at least give the disk space back
    }
    if (spare >= 0) ::close(spare);
    (void)H5Fflush(file->getId(), H5F_SCOPE_LOCAL);  // now into memory
  }
  H5Eclear2(H5E_DEFAULT);
  ::unlink(temporary_path.c_str());
}

void TraceFile::Impl::AddRun(const std::shared_ptr<RunWriter::State>& run) {
  runs.erase(std::remove_if(runs.begin(), runs.end(), [](const auto& w) { return w.expired(); }),
             runs.end());
  runs.push_back(run);
}

void TraceFile::Impl::CloseQuietlyAll() noexcept {
  CheckHealth();  // the flush before any close
  for (auto& weak : runs) {
    if (auto run = weak.lock()) run->Close();
  }
  runs.clear();
  CloseQuietly(file);
}

void TraceFile::Impl::CloseForCommit() {
  accepting.store(false);
  for (auto& weak : runs) {
    auto run = weak.lock();
    if (run && !run->closed && run->write_error.empty()) run->Flush();
  }
  if (!CheckHealth()) throw OutputError("cannot finish " + Describe() + ": " + broken);
  for (auto& weak : runs) {
    if (auto run = weak.lock()) run->Close();
  }
  runs.clear();
  try {
    file->close();  // nothing left to flush: cannot fail on a full disk
  } catch (const H5::Exception&) {
    (void)file.release();  // its id is unusable: never touch it again
    throw;
  }
  file.reset();
}

void TraceFile::Impl::Close(Phase to) {
  {
    std::lock_guard<std::mutex> lock(Hdf5Mutex());
    phase = to;
  }
  UnregisterTemporary(slot);
  slot = -1;
}

void TraceFile::Impl::Discard() noexcept {
  try {
    std::lock_guard<std::mutex> lock(Hdf5Mutex());
    SilenceHdf5();
    accepting.store(false);
    CloseQuietlyAll();
    phase = Phase::kAborted;
  } catch (...) {
    // Only std::mutex::lock could throw; the file is removed regardless.
    accepting.store(false);
    phase = Phase::kAborted;
  }
  ::unlink(temporary_path.c_str());
  UnregisterTemporary(slot);
  slot = -1;
}

}  // namespace stewart
