#include "stewart/io/trace_file.h"

#include <cerrno>
#include <stdexcept>
#include <utility>

#include "stewart/io/hdf5_objects.h"
#include "stewart/io/message_text.h"
#include "stewart/io/output_path.h"
#include "stewart/io/run_writer_state.h"
#include "stewart/io/temporary_names.h"
#include "stewart/io/temporary_registry.h"
#include "stewart/io/trace_file_impl.h"

namespace stewart {

using namespace io_detail;

namespace {

// A fixed metadata cache of kMetadataCacheBytes instead of HDF5's adaptive
// one (2 MiB growing to 32 MiB). A trace is written once, run after run,
// and every run's objects are flushed when it finishes (trace_file_impl.h),
// so the cache only has to hold the objects of the runs being written and
// the groups above them; a bigger one keeps every finished run's clean
// objects, which each flush scans again and which grow the process' heap
// point by point. The file holds the same objects either way.
constexpr std::size_t kMetadataCacheBytes = std::size_t{256} << 10;

void LimitMetadataCache(hid_t fapl) {
  H5AC_cache_config_t mdc;
  mdc.version = H5AC__CURR_CACHE_CONFIG_VERSION;
  if (H5Pget_mdc_config(fapl, &mdc) < 0) {
    throw H5::PropListIException("H5Pget_mdc_config", "cannot read the metadata cache's settings");
  }
  mdc.set_initial_size = true;
  mdc.initial_size = kMetadataCacheBytes;
  mdc.min_size = kMetadataCacheBytes;
  mdc.max_size = kMetadataCacheBytes;
  mdc.incr_mode = H5C_incr__off;
  mdc.flash_incr_mode = H5C_flash_incr__off;
  mdc.decr_mode = H5C_decr__off;
  if (H5Pset_mdc_config(fapl, &mdc) < 0) {
    throw H5::PropListIException("H5Pset_mdc_config", "cannot size the metadata cache");
  }
}

// Creates the HDF5 file at `temporary` (which must not exist) with the root
// attributes `version` and `spec_name`. Call with Hdf5Mutex() held.
std::unique_ptr<H5::H5File> CreateTraceFile(const std::string& temporary,
                                            const std::string& spec_name,
                                            const std::string& version) {
  H5::FileAccPropList fapl;
  // The HDF5 1.8 format: readable everywhere, and it stores large attributes
  // (a long resolved spec) densely.
  fapl.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_V18);
  // No raw-data caching (see trace_file_impl.h): no chunk cache (rows are
  // written a whole chunk at a time anyway) and no sieve buffer.
  fapl.setCache(0, 521, 0, 0.75);
  fapl.setSieveBufSize(0);
  LimitMetadataCache(fapl.getId());
  H5::FileCreatPropList fcpl;  // the root group tracks creation order too
  TrackCreationOrder(fcpl.getId(), "root group");
  fcpl.setIstorek(kChunkIndexHalfWidth);
  auto file = std::make_unique<H5::H5File>(temporary, H5F_ACC_EXCL, fcpl, fapl);
  H5::Group root = file->openGroup("/");
  SetStringAttribute(root, "version", version);
  SetStringAttribute(root, "spec_name", spec_name);
  return file;
}

}  // namespace

void TraceFile::CheckWritable(const std::string& path, bool overwrite) {
  CheckOutputPath(path, overwrite);
}

TraceFile::TraceFile(const std::string& path, bool overwrite, const std::string& spec_name,
                     const std::string& version)
    : impl_(std::make_shared<Impl>()) {
  CheckWritable(path, overwrite);
  Impl& impl = *impl_;
  impl.path = path;
  impl.overwrite = overwrite;
  impl.version = version;
  impl.temporary_path = TemporaryPathFor(path);
  // Registered before it exists, so that a signal never leaves it behind.
  impl.slot = RegisterTemporary(impl.temporary_path);
  try {
    Guarded("cannot create temporary file " + Quote(impl.temporary_path) + " for " + Quote(path),
            [&] { impl.file = CreateTraceFile(impl.temporary_path, spec_name, version); });
  } catch (...) {
    impl_->Discard();
    throw;
  }
}

TraceFile::~TraceFile() { Abort(); }

const std::string& TraceFile::path() const { return impl_->path; }
const std::string& TraceFile::temporary_path() const { return impl_->temporary_path; }
const std::string& TraceFile::kept_path() const { return impl_->kept_path; }
bool TraceFile::committed() const {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  return impl_->phase == Impl::Phase::kCommitted;
}

std::unique_ptr<RunWriter> TraceFile::BeginRun(const std::string& group,
                                               const std::string& resolved_yaml, std::uint64_t seed,
                                               int every) {
  if (every < 1) {
    throw std::invalid_argument("output_every of run " + Quote(group) +
                                " must be at least 1, got " + std::to_string(every));
  }
  auto state = std::make_shared<RunWriter::State>(impl_, NormalizeObjectPath(group, "run name"),
                                                  group, every);
  const std::string& group_path = state->group_path;
  GuardedWrite(*impl_, "cannot start run " + Quote(group) + " in " + impl_->Describe(), [&] {
    impl_->RequireWritable("start run " + Quote(group));
    RequireFreePath(*impl_->file, group_path, "cannot start run " + Quote(group),
                    impl_->Describe());
    CreateGroups(*impl_->file, group_path, /*itself=*/true);
    state->group = std::make_unique<H5::Group>(impl_->file->openGroup(group_path));
    // On a failure below, `state` dies after the lock is released: its group
    // handle must be closed here, under the lock (another thread may be in
    // HDF5 as soon as the lock is released).
    struct CloseOnFailure {
      RunWriter::State* state;
      ~CloseOnFailure() {
        if (state != nullptr) {
          state->file->CheckHealth();  // the flush before any close
          state->Close();
        }
      }
    } close_on_failure{state.get()};
    state->WriteStartAttributes(resolved_yaml, seed);
    impl_->AddRun(state);
    close_on_failure.state = nullptr;
  });
  return std::unique_ptr<RunWriter>(new RunWriter(std::move(state)));
}

void TraceFile::Commit() {
  Impl& impl = *impl_;
  GuardedWrite(
      impl, "cannot finish " + impl.Describe() + " (temporary " + Quote(impl.temporary_path) + ")",
      [&] {
        impl.RequireWritable("commit");
        impl.CloseForCommit();
      });
  // The data must be on disk before the rename makes it visible.
  const int sync_error = SyncToDisk(impl.temporary_path);
  if (sync_error != 0) {
    impl.Discard();
    throw OutputError("cannot write " + impl.Describe() + ": fsync failed (" +
                      ErrnoText(sync_error) + ")");
  }
  const int error = MoveIntoPlace(impl.temporary_path, impl.path, impl.overwrite);
  if (error != 0) {
    impl.Close(Impl::Phase::kKept);
    // Out of the temporaries' names, so that no later run removes them.
    const std::string kept = KeptPathFor(impl.path);
    impl.kept_path =
        MoveIntoPlace(impl.temporary_path, kept, false) == 0 ? kept : impl.temporary_path;
    const std::string reason =
        error == EEXIST ? "it appeared while the experiment ran" : ErrnoText(error);
    throw OutputError("cannot move the results into " + Quote(impl.path) + " (" + reason +
                      "); they are kept in " + Quote(impl.kept_path));
  }
  impl.Close(Impl::Phase::kCommitted);
}

void TraceFile::Abort() noexcept {
  bool open = false;
  {
    std::lock_guard<std::mutex> lock(Hdf5Mutex());
    open = impl_->phase == Impl::Phase::kOpen;
  }
  if (open) impl_->Discard();
}

void TraceFile::RemoveAllTemporaries() noexcept { UnlinkRegisteredTemporaries(); }

bool TraceFile::AnyFileOpen() noexcept {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  return H5Fget_obj_count(H5F_OBJ_ALL, H5F_OBJ_FILE) != 0;
}

}  // namespace stewart
