#include "stewart/io/hdf5_writer.h"

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <mutex>
#include <sstream>
#include <utility>

#include <H5Cpp.h>
#include <zlib.h>

#include "stewart/estimation/motion_nees.h"

namespace stewart {
namespace {

// ---------------------------------------------------------------------------
// Process-wide serialisation of HDF5 (not built thread-safe here).

std::mutex& Hdf5Mutex() {
  static std::mutex mutex;
  return mutex;
}

// One line: newlines and tabs become spaces, runs of spaces collapse.
std::string OneLine(const std::string& text) {
  std::string out;
  for (char c : text) {
    const char d = (c == '\n' || c == '\r' || c == '\t') ? ' ' : c;
    if (d == ' ' && (out.empty() || out.back() == ' ')) continue;
    out.push_back(d);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  return out;
}

// Collects the outermost (API-level) and innermost (most specific) non-empty
// descriptions of an error stack walked downward.
struct ErrorEnds {
  std::string outermost, innermost;
};

herr_t CollectEnds(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  auto* ends = static_cast<ErrorEnds*>(data);
  if (error != nullptr && error->desc != nullptr && error->desc[0] != '\0') {
    if (ends->outermost.empty()) ends->outermost = error->desc;
    ends->innermost = error->desc;
  }
  return 0;
}

// "<outermost> (<innermost>)" of the first HDF5 failure since the last
// ResetHdf5Error(). HDF5 hands the error stack to CaptureHdf5Error, installed
// in place of its printing handler, as each failing API call returns: the
// stack must be read there, because the next API call (e.g. closing a
// property list while an exception unwinds) clears it. Guarded by
// Hdf5Mutex().
std::string g_first_hdf5_error;

herr_t CaptureHdf5Error(hid_t stack, void* /*client_data*/) {
  if (g_first_hdf5_error.empty()) {
    ErrorEnds ends;
    H5Ewalk2(stack, H5E_WALK_DOWNWARD, &CollectEnds, &ends);
    if (ends.outermost.empty()) {
      g_first_hdf5_error = "unknown HDF5 error";
    } else {
      // The innermost message of a failed system call lists buffers, offsets
      // and times; keep its head and the system's reason.
      std::string inner = ends.innermost;
      const std::string marker = "error message = '";
      const std::size_t at = inner.find(marker);
      if (at != std::string::npos) {
        const std::size_t end = inner.find('\'', at + marker.size());
        inner = inner.substr(0, inner.find(':')) + ": " +
                inner.substr(at + marker.size(), end == std::string::npos ? std::string::npos
                                                                           : end - at - marker.size());
      }
      g_first_hdf5_error =
          OneLine(ends.outermost == inner ? inner : ends.outermost + " (" + inner + ")");
    }
  }
  return 0;
}

// Call with Hdf5Mutex() held: HDF5 errors are captured, never printed.
void SilenceHdf5() {
  static bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, &CaptureHdf5Error, nullptr);
    silenced = true;
  }
}

void ResetHdf5Error() { g_first_hdf5_error.clear(); }

std::string Hdf5Error(const std::string& fallback) {
  return g_first_hdf5_error.empty() ? OneLine(fallback) : g_first_hdf5_error;
}

// Runs `body` with the HDF5 mutex held, converting H5::Exception to
// OutputError("<what>: <HDF5 message>"). Every HDF5 object that
// `body` creates is destroyed before the lock is released.
template <typename F>
auto Guarded(const std::string& what, F&& body) -> decltype(body()) {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  ResetHdf5Error();
  try {
    return body();
  } catch (const H5::Exception& e) {
    throw OutputError(OneLine(what) + ": " + Hdf5Error(e.getDetailMsg()));
  }
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

// ---------------------------------------------------------------------------
// Names and paths.

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::string part;
  for (char c : path) {
    if (c == '/') {
      if (!part.empty()) parts.push_back(part);
      part.clear();
    } else {
      part.push_back(c);
    }
  }
  if (!part.empty()) parts.push_back(part);
  return parts;
}

// "a/b" or "/a/b" → "/a/b"; throws std::invalid_argument on an empty path,
// an empty component ("a//b", "a/") or a "." / ".." component.
std::string NormalizeObjectPath(const std::string& path, const char* what) {
  const std::string body = (!path.empty() && path.front() == '/') ? path.substr(1) : path;
  if (body.empty()) throw std::invalid_argument(std::string(what) + " is empty");
  std::string normalized;
  std::size_t start = 0;
  while (true) {
    const std::size_t slash = body.find('/', start);
    const std::string part = body.substr(start, slash == std::string::npos ? std::string::npos : slash - start);
    if (part.empty() || part == "." || part == "..") {
      throw std::invalid_argument(std::string(what) + " " + Quote(path) +
                                  " has an empty, '.' or '..' component");
    }
    normalized += "/" + part;
    if (slash == std::string::npos) break;
    start = slash + 1;
  }
  return normalized;
}

// Absolute form of a reader path (no validation: HDF5 reports bad names).
std::string Absolute(const std::string& path) {
  if (path.empty()) return "/";
  return path.front() == '/' ? path : "/" + path;
}

// True if every component of `path` exists, each but the last being a group.
// Call with Hdf5Mutex() held.
bool ObjectExists(const H5::H5Location& root, const std::string& path) {
  std::string prefix;
  const std::vector<std::string> parts = SplitPath(path);
  if (parts.empty()) return true;  // the root
  for (std::size_t i = 0; i < parts.size(); ++i) {
    prefix += "/" + parts[i];
    if (!root.nameExists(prefix)) return false;
    if (i + 1 < parts.size() && root.childObjType(prefix) != H5O_TYPE_GROUP) return false;
  }
  return true;
}

// Calls f(H5::H5Object&) on the group or dataset at the absolute path `abs`
// of `file`; `describe` names it in errors. Call with Hdf5Mutex() held.
template <typename F>
void WithObjectAt(const H5::H5File& file, const std::string& abs, const std::string& describe,
                  F&& f) {
  if (!ObjectExists(file, abs)) throw OutputError("no object " + describe);
  if (abs == "/" || file.childObjType(abs) == H5O_TYPE_GROUP) {
    H5::Group g = file.openGroup(abs);
    f(static_cast<H5::H5Object&>(g));
  } else if (file.childObjType(abs) == H5O_TYPE_DATASET) {
    H5::DataSet d = file.openDataSet(abs);
    f(static_cast<H5::H5Object&>(d));
  } else {
    throw OutputError(describe + " is neither a group nor a dataset");
  }
}

// Throws OutputError if `path` exists, or if a prefix of it is not a group
// (so intermediate groups cannot be created). Call with Hdf5Mutex() held.
void RequireFreePath(const H5::H5Location& root, const std::string& path,
                     const std::string& what, const std::string& file) {
  std::string prefix;
  const std::vector<std::string> parts = SplitPath(path);
  for (std::size_t i = 0; i < parts.size(); ++i) {
    prefix += "/" + parts[i];
    if (!root.nameExists(prefix)) return;
    if (i + 1 == parts.size()) {
      throw OutputError(what + ": " + file + " already holds " + Quote(path));
    }
    if (root.childObjType(prefix) != H5O_TYPE_GROUP) {
      throw OutputError(what + ": " + Quote(prefix) + " of " + file + " is not a group");
    }
  }
}

// Groups track and index the creation order of their links, so that readers
// (h5py) list runs and datasets in the order they were written: spec order.
// A group-creation property list saying so (RAII; the C++ API of HDF5 1.10
// has no group-creation property list class).
class TrackedOrder {
 public:
  TrackedOrder() : id_(H5Pcreate(H5P_GROUP_CREATE)) {
    if (id_ < 0 ||
        H5Pset_link_creation_order(id_, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED) < 0) {
      if (id_ >= 0) H5Pclose(id_);
      throw H5::PropListIException("H5Pset_link_creation_order", "cannot track creation order");
    }
  }
  ~TrackedOrder() { H5Pclose(id_); }
  TrackedOrder(const TrackedOrder&) = delete;
  TrackedOrder& operator=(const TrackedOrder&) = delete;
  hid_t id() const { return id_; }

 private:
  hid_t id_;
};

// Creates the group `path` (absolute) of `file`, which must not exist and
// whose parent must. Call with Hdf5Mutex() held.
void CreateTrackedGroup(const H5::H5Location& file, const std::string& path) {
  H5::LinkCreatPropList lcpl;
  lcpl.setCharEncoding(H5T_CSET_UTF8);
  const TrackedOrder gcpl;
  const hid_t group = H5Gcreate2(file.getId(), path.c_str(), lcpl.getId(), gcpl.id(), H5P_DEFAULT);
  if (group < 0) throw H5::GroupIException("H5Gcreate2", "cannot create group " + path);
  H5Gclose(group);
}

// Creates the missing groups of `path` ("/a/b/c": "/a", "/a/b" and, when
// `itself`, "/a/b/c"), each tracking creation order. Call with Hdf5Mutex()
// held.
void CreateGroups(const H5::H5Location& file, const std::string& path, bool itself) {
  const std::vector<std::string> parts = SplitPath(path);
  std::string prefix;
  for (std::size_t i = 0; i + (itself ? 0 : 1) < parts.size(); ++i) {
    prefix += "/" + parts[i];
    if (!file.nameExists(prefix)) CreateTrackedGroup(file, prefix);
  }
}

H5::LinkCreatPropList IntermediateGroups() {
  H5::LinkCreatPropList lcpl;
  lcpl.setCreateIntermediateGroup(true);
  lcpl.setCharEncoding(H5T_CSET_UTF8);
  return lcpl;
}

H5::StrType VariableString() {
  H5::StrType type(H5::PredType::C_S1, H5T_VARIABLE);
  type.setCset(H5T_CSET_UTF8);
  return type;
}

void SetStringAttribute(H5::H5Object& object, const std::string& name, const std::string& value) {
  if (object.attrExists(name)) object.removeAttr(name);
  const H5::StrType type = VariableString();
  H5::Attribute attribute = object.createAttribute(name, type, H5::DataSpace(H5S_SCALAR));
  attribute.write(type, value);
}

template <typename T>
void SetScalarAttribute(H5::H5Object& object, const std::string& name, const H5::PredType& file_type,
                        const H5::PredType& memory_type, T value) {
  if (object.attrExists(name)) object.removeAttr(name);
  H5::Attribute attribute = object.createAttribute(name, file_type, H5::DataSpace(H5S_SCALAR));
  attribute.write(memory_type, &value);
}

// ---------------------------------------------------------------------------
// Files and folders.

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

// ---------------------------------------------------------------------------
// Registry of live temporary files, for RemoveAllTemporaries() from a signal
// handler: fixed storage, lock-free atomics, unlink() only.

constexpr int kMaxTemporaries = 64;
constexpr std::size_t kMaxTemporaryPath = 4096;
enum SlotState : int { kSlotFree = 0, kSlotFilling = 1, kSlotLive = 2 };

struct TemporarySlot {
  std::atomic<int> state;
  char path[kMaxTemporaryPath];
};
static_assert(std::atomic<int>::is_always_lock_free, "signal safety needs lock-free atomics");

TemporarySlot g_temporaries[kMaxTemporaries];  // zero-initialised: all free

// Returns the slot, or −1 when the path is too long or all slots are taken
// (then the file is still removed by Abort/the destructor, not on a signal).
int RegisterTemporary(const std::string& path) {
  if (path.size() + 1 > kMaxTemporaryPath) return -1;
  for (int i = 0; i < kMaxTemporaries; ++i) {
    int expected = kSlotFree;
    if (g_temporaries[i].state.compare_exchange_strong(expected, kSlotFilling)) {
      std::memcpy(g_temporaries[i].path, path.c_str(), path.size() + 1);
      g_temporaries[i].state.store(kSlotLive);
      return i;
    }
  }
  return -1;
}

void UnregisterTemporary(int slot) {
  if (slot >= 0) g_temporaries[slot].state.store(kSlotFree);
}

std::atomic<long> g_temporary_counter{0};

// ---------------------------------------------------------------------------
// The trace layout of a run.

constexpr hsize_t kChunkRows = 1024;  // rows per chunk and per buffered flush
constexpr int kDeflateLevel = 1;

// Chunks are shuffled and deflated here, by the thread of the run, outside
// the HDF5 mutex, and handed to HDF5 already filtered (H5Dwrite_chunk), so
// that the runs of a sweep compress in parallel. They are what HDF5's own
// shuffle + deflate pipeline reads back: the shuffle filter groups byte j of
// every element together (byte j·n + i of the output is byte j of element
// i), and the deflate filter inflates any zlib stream. The file stores IEEE
// little-endian float64, which must be the in-memory double for the bytes
// to be copied as they are.
//
// Where the speed comes from (callgrind, one 8 s step run, every sample
// kept): HDF5's own pipeline at level 4 spent 70k instructions a sample in
// zlib, a third of the whole closed loop. Shuffled float64 has two kinds of
// byte planes: the sign/exponent/high-mantissa planes, which compress, and
// the low-mantissa planes, near noise, on which deflate spends ~100
// instructions a byte to save a few per cent. So a plane whose order-0
// entropy is above 90 % of 8 bits a byte is stored (deflate level 0, a
// copy inside the zlib stream) and the others are deflated at level 1.
// On that run: 2.30 → 1.93 G instructions for the whole process (the trace
// alone 619 → 243 M), for a file 3 % larger than level 4's (3.54 MB against
// 3.44 MB; uncompressed 4.9 MB).
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__ && sizeof(double) == 8,
              "chunks are written as raw little-endian float64");
constexpr double kStoredEntropyFraction = 0.90;

// Whether a byte plane is worth deflating: its order-0 entropy, estimated
// from every 4th byte of planes of 4096 bytes and more (at least 1024
// samples of 256 values: the estimate of noise stays above 97 % of 8 bits),
// is below kStoredEntropyFraction of 8 bits a byte.
bool WorthDeflating(const unsigned char* bytes, std::size_t size) {
  if (size < 256) return true;  // tiny planes: no statistics, and cheap anyway
  const std::size_t stride = size >= 4096 ? 4 : 1;
  std::size_t counts[256] = {};
  std::size_t n = 0;
  for (std::size_t i = 0; i < size; i += stride, ++n) ++counts[bytes[i]];
  // n·H = n·log2(n) − Σ c·log2(c)
  double sum = 0;
  for (std::size_t c : counts) {
    if (c > 0) sum += static_cast<double>(c) * std::log2(static_cast<double>(c));
  }
  const double dn = static_cast<double>(n);
  const double entropy_bits = dn * std::log2(dn) - sum;
  return entropy_bits < kStoredEntropyFraction * 8.0 * dn;
}

// A zlib deflate stream, reused from chunk to chunk (RAII).
class Deflater {
 public:
  Deflater() {
    if (deflateInit(&stream_, kDeflateLevel) != Z_OK) throw std::bad_alloc();
  }
  ~Deflater() { deflateEnd(&stream_); }
  Deflater(const Deflater&) = delete;
  Deflater& operator=(const Deflater&) = delete;

  // Shuffles and deflates `count` doubles from `values` into `out` (resized
  // to the compressed size), using `scratch` for the shuffled bytes.
  void CompressChunk(const double* values, std::size_t count, std::vector<unsigned char>* scratch,
                     std::vector<unsigned char>* out) {
    constexpr std::size_t kSize = sizeof(double);
    const std::size_t bytes = count * kSize;
    scratch->resize(bytes);
    const auto* in = reinterpret_cast<const unsigned char*>(values);
    for (std::size_t j = 0; j < kSize; ++j) {
      unsigned char* plane = scratch->data() + j * count;
      for (std::size_t i = 0; i < count; ++i) plane[i] = in[i * kSize + j];
    }
    // Stored blocks cost 5 bytes per 64 KiB and per level switch: room for
    // the worst case of a switch at every plane, with a margin.
    out->resize(compressBound(static_cast<uLong>(bytes)) + 64 * kSize);
    Check(deflateReset(&stream_), "deflateReset");
    stream_.next_out = out->data();
    stream_.avail_out = static_cast<uInt>(out->size());
    int level = -2;  // none yet
    for (std::size_t j = 0; j < kSize; ++j) {
      unsigned char* plane = scratch->data() + j * count;
      const int wanted = WorthDeflating(plane, count) ? kDeflateLevel : 0;
      if (wanted != level) {
        Check(deflateParams(&stream_, wanted, Z_DEFAULT_STRATEGY), "deflateParams");
        level = wanted;
      }
      stream_.next_in = plane;
      stream_.avail_in = static_cast<uInt>(count);
      Check(deflate(&stream_, Z_NO_FLUSH), "deflate");
      if (stream_.avail_in != 0) throw std::logic_error("deflate: output bound too small");
    }
    if (deflate(&stream_, Z_FINISH) != Z_STREAM_END) {
      throw std::logic_error("deflate: output bound too small");
    }
    out->resize(out->size() - stream_.avail_out);
  }

 private:
  static void Check(int rc, const char* what) {
    if (rc == Z_MEM_ERROR) throw std::bad_alloc();
    if (rc != Z_OK) throw std::logic_error(std::string("zlib ") + what + " failed");
  }
  z_stream stream_{};
};

constexpr std::size_t kCompactBytes = 16384;  // datasets up to this size are compact

// One dataset of a run: its name, width, rank, units and the names of its
// columns (the `columns` attribute; a dataset added later adds a row here).
struct ColumnSpec {
  const char* name;
  int width;     // columns; 1 with rank1 → an N dataset
  bool rank1;
  const char* units;
  const char* columns = nullptr;  // one name per column, ", "-separated
  // Optional columns are written only when the run's first sample has them
  // finite (mode_probability: mh-ekf only).
  bool optional = false;
};

const ColumnSpec kColumns[] = {
    {"t", 1, true, "s", "t"},
    {"q", 6, false, "m, m, m, rad, rad, rad", "x, y, z, θx, θy, θz"},
    {"qdot", 6, false, "m/s, m/s, m/s, rad/s, rad/s, rad/s", "ẋ, ẏ, ż, ωx, ωy, ωz"},
    {"x_hat", 18, false,
     "m, m, m, rad, rad, rad, m/s, m/s, m/s, rad/s, rad/s, rad/s, N, N, N, m, m, m",
     "x, y, z, θx, θy, θz, ẋ, ẏ, ż, ωx, ωy, ωz, fx, fy, fz, rx, ry, rz"},
    {"P_diag", 18, false,
     "m^2, m^2, m^2, rad^2, rad^2, rad^2, (m/s)^2, (m/s)^2, (m/s)^2, "
     "(rad/s)^2, (rad/s)^2, (rad/s)^2, N^2, N^2, N^2, m^2, m^2, m^2",
     "x, y, z, θx, θy, θz, ẋ, ẏ, ż, ωx, ωy, ωz, fx, fy, fz, rx, ry, rz"},
    {"y", 9, false, "m", "l1, l2, l3, l4, l5, l6, rx, ry, rz"},
    {"u", 6, false, "N", "u1, u2, u3, u4, u5, u6"},
    {"u_ff", 6, false, "N", "u1, u2, u3, u4, u5, u6"},
    {"f", 3, false, "N", "fx, fy, fz"},
    {"r", 3, false, "m", "rx, ry, rz"},
    {"nis", 1, true, "1", "nis"},
    {"q_ref", 6, false, "m, m, m, rad, rad, rad", "x, y, z, θx, θy, θz"},
    {"nees", 1, true, "1", "nees"},
    {"mode_probability", 2, false, "1", "no_force, force", true},
};
constexpr int kNumColumns = sizeof(kColumns) / sizeof(kColumns[0]);

// Units of the Metrics::Named() entries (metrics.h documents them).
std::string MetricUnits(const std::string& name) {
  static const std::map<std::string, std::string> kUnits = {
      {"peak_z", "m"},
      {"peak_theta_y", "rad"},
      {"peak_angle", "rad"},
      {"rms_position_error", "m"},
      {"rms_angle_error", "rad"},
      {"force_settle_time", "s"},
      {"rms_force_error", "N"},
      {"rms_angular_velocity_error", "rad/s"},
      {"mean_nees", "1"},
      {"steady_angle_error", "rad"},
      {"saturated_samples", "1"},
      {"rms_tracking_position_error", "m"},
      {"rms_tracking_angle_error", "rad"},
      {"detection_delay", "s"},
      {"false_alarms", "1"},
      {"steady_force_error", "N"},
  };
  const auto it = kUnits.find(name);
  return it == kUnits.end() ? "unknown" : it->second;
}

// Closes an HDF5 object, swallowing a failure; a handle whose close failed
// is leaked rather than destroyed, because the C++ API's destructors print
// their close errors. Call with Hdf5Mutex() held.
template <typename T>
void CloseQuietly(std::unique_ptr<T>& object) {
  if (!object) return;
  try {
    object->close();
    object.reset();
  } catch (const H5::Exception&) {
    H5Eclear2(H5E_DEFAULT);
    (void)object.release();
  }
}

}  // namespace

// ---------------------------------------------------------------------------
// State shared between a TraceFile and its RunWriters.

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
struct TraceFile::Impl {
  enum class Phase { kOpen, kCommitted, kAborted, kKept };

  std::string path, temporary_path, version;
  bool overwrite = false;
  Phase phase = Phase::kOpen;
  int slot = -1;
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
  // Closes every run, then the file. Never throws.
  void CloseQuietlyAll() noexcept;
  // Closes everything and removes the temporary file. Never throws; locks.
  void Discard() noexcept;
};

// Like Guarded, for an operation writing `impl`'s file: on an HDF5 failure
// the file's health is checked (and a broken file neutralised) before the
// OutputError is thrown.
template <typename F>
auto GuardedWrite(TraceFile::Impl& impl, const std::string& what, F&& body) -> decltype(body()) {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  ResetHdf5Error();
  try {
    return body();
  } catch (const H5::Exception& e) {
    const std::string message = OneLine(what) + ": " + Hdf5Error(e.getDetailMsg());
    impl.CheckHealth();
    throw OutputError(message);
  }
}

struct RunWriter::State {
  struct Column {
    const ColumnSpec* spec = nullptr;
    std::vector<double> buffer;  // row-major, rows_buffered × width
    std::vector<unsigned char> shuffled;    // CompressChunk's scratch
    std::vector<unsigned char> compressed;  // the buffered rows as one filtered chunk
    std::unique_ptr<H5::DataSet> dataset;
    bool enabled = true;  // false: an optional column this run does not write
  };

  std::shared_ptr<TraceFile::Impl> file;
  std::string group_path;  // normalised, "/a/b"
  std::string name;        // as given to BeginRun
  int every = 1;
  std::unique_ptr<H5::Group> group;
  Column columns[kNumColumns];
  hsize_t rows_written = 0;
  hsize_t rows_buffered = 0;
  hsize_t chunk_rows = 0;   // fixed by the first flush (0 until then)
  bool compressed = false;  // the columns' `compressed` hold the buffered rows
  std::unique_ptr<Deflater> deflater;  // created by the first Compress()
  bool finished = false;
  bool closed = false;
  std::string write_error;  // set when writing the rows failed: the run refuses more

  std::string Describe() const { return "run " + Quote(name) + " of " + file->Describe(); }
  void Append(const Sample& s);
  // Fixes the chunk size if needed and compresses the buffered rows into one
  // chunk per column. Needs no lock: only the run's thread touches buffers.
  void Compress();
  // The members below must be called with Hdf5Mutex() held.
  // Throws OutputError unless samples can still be written.
  void RequireWritable(const std::string& action) const;
  // Writes the buffered rows (creating the datasets on the first call),
  // compressing them first unless Compress() was called. Throws
  // H5::Exception.
  void Flush();
  // Flush(), turning a failure into write_error (recorded in the group's
  // `message` when the file is still healthy) and an OutputError.
  void FlushOrFail();
  // Releases every handle of the run (the file must have been flushed, see
  // TraceFile::Impl). Never throws.
  void Close() noexcept;
};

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

void TraceFile::Impl::CloseQuietlyAll() noexcept {
  CheckHealth();  // the flush before any close
  for (auto& weak : runs) {
    if (auto run = weak.lock()) run->Close();
  }
  runs.clear();
  CloseQuietly(file);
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

void RunWriter::State::RequireWritable(const std::string& action) const {
  if (closed) {
    throw OutputError("cannot " + action + ": " + Describe() +
                      " is closed (the file was committed or aborted)");
  }
  if (!write_error.empty()) throw OutputError("cannot " + action + ": " + write_error);
  file->RequireWritable(action + " for run " + Quote(name));
}

void RunWriter::State::FlushOrFail() {
  try {
    Flush();
  } catch (const H5::Exception& e) {
    write_error = "cannot write the samples of " + Describe() + ": " + Hdf5Error(e.getDetailMsg());
    if (file->CheckHealth()) {
      try {
        SetStringAttribute(*group, "message", write_error);
      } catch (const H5::Exception&) {
        // The status stays "failed" with its "incomplete" message.
      }
    }
    throw OutputError(write_error);
  }
}

void RunWriter::State::Append(const Sample& s) {
  using namespace state;
  auto put = [](Column& c, const auto& v) {
    for (Eigen::Index i = 0; i < v.size(); ++i) c.buffer.push_back(v(i));
  };
  // In the order of kColumns.
  columns[0].buffer.push_back(s.t);
  put(columns[1], s.chi.segment<6>(kPose));
  put(columns[2], s.chi.segment<6>(kTwist));
  put(columns[3], s.x_hat);
  put(columns[4], s.P.diagonal());
  put(columns[5], s.y);
  put(columns[6], s.u);
  put(columns[7], s.u_ff);
  put(columns[8], s.f);
  put(columns[9], s.r);
  columns[10].buffer.push_back(s.nis);
  put(columns[11], s.q_ref);
  columns[12].buffer.push_back(MotionNees(s.x_hat, s.chi, s.P));
  if (rows_written == 0 && rows_buffered == 0) {
    for (Column& c : columns) c.enabled = !c.spec->optional || s.mode_probability.allFinite();
  }
  if (columns[13].enabled) put(columns[13], s.mode_probability);
  ++rows_buffered;
}

void RunWriter::State::Compress() {
  if (compressed || rows_buffered == 0) return;
  // Chunks of kChunkRows rows, fewer when the whole run is shorter. Every
  // flush but the last writes exactly one whole chunk (OnSample flushes at
  // kChunkRows rows), so each flush starts on a chunk boundary; the last
  // chunk is padded with zeros past the dataset's extent, where HDF5 would
  // put its fill value (0), unreadable either way.
  if (chunk_rows == 0) chunk_rows = std::min(kChunkRows, rows_buffered);
  if (!deflater) deflater = std::make_unique<Deflater>();
  for (Column& c : columns) {
    if (!c.enabled) continue;
    const std::size_t width = static_cast<std::size_t>(c.spec->width);
    c.buffer.resize(static_cast<std::size_t>(chunk_rows) * width, 0.0);
    deflater->CompressChunk(c.buffer.data(), c.buffer.size(), &c.shuffled, &c.compressed);
  }
  compressed = true;
}

void RunWriter::State::Flush() {
  if (columns[0].dataset && rows_buffered == 0) return;
  Compress();
  for (Column& c : columns) {
    if (!c.enabled) continue;
    const hsize_t width = static_cast<hsize_t>(c.spec->width);
    const int rank = c.spec->rank1 ? 1 : 2;
    if (!c.dataset) {
      const hsize_t dims[2] = {0, width};
      const hsize_t max_dims[2] = {H5S_UNLIMITED, width};
      const hsize_t chunk[2] = {std::max<hsize_t>(1, chunk_rows), width};
      H5::DataSpace space(rank, dims, max_dims);
      H5::DSetCreatPropList dcpl;
      dcpl.setChunk(rank, chunk);
      dcpl.setShuffle();
      dcpl.setDeflate(kDeflateLevel);
      c.dataset = std::make_unique<H5::DataSet>(
          group->createDataSet(c.spec->name, H5::PredType::IEEE_F64LE, space, dcpl));
      SetStringAttribute(*c.dataset, "units", c.spec->units);
      if (!c.spec->rank1 && c.spec->columns != nullptr) {
        SetStringAttribute(*c.dataset, "columns", c.spec->columns);
      }
    }
    if (rows_buffered == 0) continue;
    const hsize_t new_dims[2] = {rows_written + rows_buffered, width};
    c.dataset->extend(new_dims);
    const hsize_t offset[2] = {rows_written, 0};
    if (H5Dwrite_chunk(c.dataset->getId(), H5P_DEFAULT, /*filters: all applied*/ 0, offset,
                       c.compressed.size(), c.compressed.data()) < 0) {
      throw H5::DataSetIException("H5Dwrite_chunk", "cannot write a chunk of " +
                                                        std::string(c.spec->name));
    }
    c.buffer.clear();
  }
  rows_written += rows_buffered;
  rows_buffered = 0;
  compressed = false;
}

void RunWriter::State::Close() noexcept {
  for (Column& c : columns) {
    CloseQuietly(c.dataset);
    c.buffer.clear();
    c.buffer.shrink_to_fit();
  }
  CloseQuietly(group);
  closed = true;
}

// ---------------------------------------------------------------------------
// TraceFile.

void TraceFile::CheckWritable(const std::string& path, bool overwrite) {
  if (path.empty()) throw OutputError("output path is empty");
  if (path == "-") {
    throw OutputError("output path '-': an HDF5 trace cannot go to standard output (it needs a "
                      "seekable file); name a file, e.g. -o out.h5");
  }
  if (BasenameOf(path).empty()) {
    throw OutputError("output path " + Quote(path) + " names a folder, not a file");
  }
  struct stat st {};
  if (::stat(path.c_str(), &st) == 0) {
    if (S_ISDIR(st.st_mode)) throw OutputError("output path " + Quote(path) + " is a folder");
    if (!S_ISREG(st.st_mode)) {
      throw OutputError("output path " + Quote(path) + " exists and is not a regular file");
    }
    if (!overwrite) {
      throw OutputError("output file " + Quote(path) +
                        " already exists; not replacing it without --force");
    }
  } else if (errno != ENOENT) {
    throw OutputError("cannot access output path " + Quote(path) + ": " + ErrnoText(errno));
  }
  const std::string folder = FolderOf(path);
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

TraceFile::TraceFile(const std::string& path, bool overwrite, const std::string& spec_name,
                     const std::string& version)
    : impl_(std::make_shared<Impl>()) {
  CheckWritable(path, overwrite);
  Impl& impl = *impl_;
  impl.path = path;
  impl.overwrite = overwrite;
  impl.version = version;
  const std::string folder = FolderOf(path);
  const std::string prefix = (path.find('/') == std::string::npos) ? "" : folder + "/";
  impl.temporary_path = prefix + "." + BasenameOf(path) + ".tmp." + std::to_string(::getpid()) +
                        "." + std::to_string(g_temporary_counter.fetch_add(1));
  // Registered before it exists, so that a signal never leaves it behind.
  impl.slot = RegisterTemporary(impl.temporary_path);
  try {
    Guarded("cannot create temporary file " + Quote(impl.temporary_path) + " for " +
                Quote(path),
            [&] {
              H5::FileAccPropList fapl;
              // The HDF5 1.8 format: readable everywhere, and it stores large
              // attributes (a long resolved spec) densely.
              fapl.setLibverBounds(H5F_LIBVER_V18, H5F_LIBVER_V18);
              // No raw-data caching (see TraceFile::Impl): no chunk cache
              // (rows are written a whole chunk at a time anyway) and no
              // sieve buffer.
              fapl.setCache(0, 521, 0, 0.75);
              fapl.setSieveBufSize(0);
              H5::FileCreatPropList fcpl;  // the root group tracks creation order too
              if (H5Pset_link_creation_order(fcpl.getId(), H5P_CRT_ORDER_TRACKED |
                                                               H5P_CRT_ORDER_INDEXED) < 0) {
                throw H5::PropListIException("H5Pset_link_creation_order", "root group");
              }
              impl.file = std::make_unique<H5::H5File>(impl.temporary_path, H5F_ACC_EXCL, fcpl,
                                                       fapl);
              H5::Group root = impl.file->openGroup("/");
              SetStringAttribute(root, "version", version);
              SetStringAttribute(root, "spec_name", spec_name);
            });
  } catch (...) {
    impl_->Discard();
    throw;
  }
}

TraceFile::~TraceFile() { Abort(); }

const std::string& TraceFile::path() const { return impl_->path; }
const std::string& TraceFile::temporary_path() const { return impl_->temporary_path; }
bool TraceFile::committed() const {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  return impl_->phase == Impl::Phase::kCommitted;
}

std::unique_ptr<RunWriter> TraceFile::BeginRun(const std::string& group,
                                               const std::string& resolved_yaml,
                                               std::uint64_t seed, int every) {
  if (every < 1) {
    throw std::invalid_argument("output_every of run " + Quote(group) + " must be at least 1, got " +
                                std::to_string(every));
  }
  const std::string group_path = NormalizeObjectPath(group, "run name");
  auto state = std::make_shared<RunWriter::State>();
  state->file = impl_;
  state->group_path = group_path;
  state->name = group;
  state->every = every;
  for (int i = 0; i < kNumColumns; ++i) {
    state->columns[i].spec = &kColumns[i];
    state->columns[i].buffer.reserve(kChunkRows * static_cast<std::size_t>(kColumns[i].width));
  }
  GuardedWrite(*impl_, "cannot start run " + Quote(group) + " in " + impl_->Describe(), [&] {
    impl_->RequireWritable("start run " + Quote(group));
    RequireFreePath(*impl_->file, group_path, "cannot start run " + Quote(group), impl_->Describe());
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
    H5::Group& g = *state->group;
    SetStringAttribute(g, "spec", resolved_yaml);
    SetScalarAttribute<std::uint64_t>(g, "seed", H5::PredType::STD_U64LE, H5::PredType::NATIVE_UINT64,
                                      seed);
    SetStringAttribute(g, "version", impl_->version);
    SetScalarAttribute<std::int64_t>(g, "output_every", H5::PredType::STD_I64LE,
                                     H5::PredType::NATIVE_INT64, every);
    SetStringAttribute(g, "status", "failed");
    SetStringAttribute(g, "message", "incomplete: the run did not finish");
    SetStringAttribute(g, "status_quantity", "incomplete");
    SetScalarAttribute<double>(g, "status_time", H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                               0.0);
    impl_->runs.erase(std::remove_if(impl_->runs.begin(), impl_->runs.end(),
                                     [](const auto& w) { return w.expired(); }),
                      impl_->runs.end());
    impl_->runs.push_back(state);
    close_on_failure.state = nullptr;
  });
  return std::unique_ptr<RunWriter>(new RunWriter(std::move(state)));
}

void TraceFile::WriteSummary(const SummaryTable& table) {
  enum Kind { kString, kNumber, kInteger };
  struct Column {
    std::string name;
    Kind kind;
    std::size_t index;  // within its kind
    std::size_t width = 0, offset = 0;  // bytes in a row
  };
  std::vector<Column> columns;
  for (std::size_t c = 0; c < table.string_columns.size(); ++c)
    columns.push_back({table.string_columns[c], kString, c});
  for (std::size_t c = 0; c < table.integer_columns.size(); ++c)
    columns.push_back({table.integer_columns[c], kInteger, c});
  for (std::size_t c = 0; c < table.number_columns.size(); ++c)
    columns.push_back({table.number_columns[c], kNumber, c});
  if (columns.empty()) throw std::invalid_argument("summary table has no columns");
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name.empty()) throw std::invalid_argument("summary table: empty column name");
    for (std::size_t j = 0; j < i; ++j) {
      if (columns[i].name == columns[j].name) {
        throw std::invalid_argument("summary table: repeated column " + Quote(columns[i].name));
      }
    }
  }
  if (!table.order.empty()) {
    std::vector<Column> ordered;
    for (const std::string& name : table.order) {
      const auto it = std::find_if(columns.begin(), columns.end(),
                                   [&](const Column& c) { return c.name == name; });
      if (it == columns.end()) {
        throw std::invalid_argument("summary table: order names an unknown column " + Quote(name));
      }
      ordered.push_back(*it);
    }
    if (ordered.size() != columns.size()) {
      throw std::invalid_argument("summary table: order does not name every column once");
    }
    columns = ordered;
  }
  const std::size_t n_strings = table.string_columns.size();
  const std::size_t n_numbers = table.number_columns.size();
  const std::size_t n_integers = table.integer_columns.size();
  if (table.numbers.size() != table.strings.size()) {
    throw std::invalid_argument("summary table: " + std::to_string(table.strings.size()) +
                                " rows of strings but " + std::to_string(table.numbers.size()) +
                                " rows of numbers");
  }
  if (n_integers > 0 && table.integers.size() != table.strings.size()) {
    throw std::invalid_argument("summary table: " + std::to_string(table.strings.size()) +
                                " rows of strings but " + std::to_string(table.integers.size()) +
                                " rows of integers");
  }
  const std::size_t rows = table.rows();
  for (std::size_t r = 0; r < rows; ++r) {
    const std::size_t ints = n_integers > 0 ? table.integers[r].size() : 0;
    if (table.strings[r].size() != n_strings || table.numbers[r].size() != n_numbers ||
        ints != n_integers) {
      throw std::invalid_argument("summary table: row " + std::to_string(r) + " has " +
                                  std::to_string(table.strings[r].size()) + " strings, " +
                                  std::to_string(table.numbers[r].size()) + " numbers and " +
                                  std::to_string(ints) + " integers, expected " +
                                  std::to_string(n_strings) + ", " + std::to_string(n_numbers) +
                                  " and " + std::to_string(n_integers));
    }
  }
  std::size_t row_size = 0;
  for (Column& c : columns) {
    if (c.kind == kString) {
      c.width = 1;  // bytes of the fixed-length string
      for (std::size_t r = 0; r < rows; ++r) c.width = std::max(c.width, table.strings[r][c.index].size());
    } else {
      c.width = 8;
    }
    c.offset = row_size;
    row_size += c.width;
  }
  std::vector<char> buffer(rows * row_size, '\0');
  for (std::size_t r = 0; r < rows; ++r) {
    char* row = buffer.data() + r * row_size;
    for (const Column& c : columns) {
      if (c.kind == kString) {
        std::memcpy(row + c.offset, table.strings[r][c.index].data(), table.strings[r][c.index].size());
      } else if (c.kind == kNumber) {
        std::memcpy(row + c.offset, &table.numbers[r][c.index], sizeof(double));
      } else {
        std::memcpy(row + c.offset, &table.integers[r][c.index], sizeof(std::int64_t));
      }
    }
  }
  GuardedWrite(*impl_, "cannot write /summary of " + impl_->Describe(), [&] {
    impl_->RequireWritable("write /summary");
    RequireFreePath(*impl_->file, "/summary", "cannot write /summary", impl_->Describe());
    H5::CompType type(row_size);
    for (const Column& c : columns) {
      if (c.kind == kString) {
        H5::StrType string_type(H5::PredType::C_S1, c.width);
        string_type.setStrpad(H5T_STR_NULLPAD);
        string_type.setCset(H5T_CSET_UTF8);
        type.insertMember(c.name, c.offset, string_type);
      } else {
        type.insertMember(c.name, c.offset,
                          c.kind == kNumber ? H5::PredType::NATIVE_DOUBLE : H5::PredType::NATIVE_INT64);
      }
    }
    const hsize_t dims[1] = {rows};
    H5::DataSet dataset = impl_->file->createDataSet("/summary", type, H5::DataSpace(1, dims));
    if (rows > 0) dataset.write(buffer.data(), type);
  });
}

// A rows×cols dataset of `file_type` at `path` holding `m` (WriteMatrix,
// WriteIntegerMatrix), with `units` and, when not empty, `columns`.
template <typename T>
void WriteMatrixDataset(TraceFile::Impl& impl, const std::string& path,
                        const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic>& m,
                        const H5::PredType& file_type, const H5::PredType& memory_type,
                        const std::string& units, const std::string& columns) {
  const std::string object = NormalizeObjectPath(path, "dataset path");
  const Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> row_major = m;
  GuardedWrite(impl, "cannot write " + Quote(object) + " to " + impl.Describe(), [&] {
    impl.RequireWritable("write " + Quote(object));
    RequireFreePath(*impl.file, object, "cannot write " + Quote(object), impl.Describe());
    CreateGroups(*impl.file, object, /*itself=*/false);
    const hsize_t dims[2] = {static_cast<hsize_t>(m.rows()), static_cast<hsize_t>(m.cols())};
    H5::DSetCreatPropList dcpl;
    // Small matrices (gains, tables) live in the object header.
    if (static_cast<std::size_t>(m.size()) * sizeof(T) <= kCompactBytes) dcpl.setLayout(H5D_COMPACT);
    H5::DataSet dataset = impl.file->createDataSet(object, file_type, H5::DataSpace(2, dims), dcpl,
                                                   H5::DSetAccPropList::DEFAULT, IntermediateGroups());
    if (m.size() > 0) dataset.write(row_major.data(), memory_type);
    SetStringAttribute(dataset, "units", units);
    if (!columns.empty()) SetStringAttribute(dataset, "columns", columns);
  });
}

void TraceFile::WriteMatrix(const std::string& path, const Eigen::MatrixXd& m,
                            const std::string& units, const std::string& columns) {
  WriteMatrixDataset<double>(*impl_, path, m, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                             units, columns);
}

void TraceFile::WriteIntegerMatrix(const std::string& path,
                                   const Eigen::Matrix<std::int64_t, Eigen::Dynamic, Eigen::Dynamic>& m,
                                   const std::string& units, const std::string& columns) {
  WriteMatrixDataset<std::int64_t>(*impl_, path, m, H5::PredType::STD_I64LE,
                                   H5::PredType::NATIVE_INT64, units, columns);
}

// A scalar dataset of `file_type` at `path` holding *value (`memory_type`),
// with `units` (WriteScalar, WriteInteger).
template <typename T>
void WriteScalarDataset(TraceFile::Impl& impl, const std::string& path, const H5::PredType& file_type,
                        const H5::PredType& memory_type, T value, const std::string& units) {
  const std::string object = NormalizeObjectPath(path, "dataset path");
  GuardedWrite(impl, "cannot write " + Quote(object) + " to " + impl.Describe(), [&] {
    impl.RequireWritable("write " + Quote(object));
    RequireFreePath(*impl.file, object, "cannot write " + Quote(object), impl.Describe());
    CreateGroups(*impl.file, object, /*itself=*/false);
    H5::DSetCreatPropList compact;
    compact.setLayout(H5D_COMPACT);
    H5::DataSet dataset = impl.file->createDataSet(object, file_type, H5::DataSpace(H5S_SCALAR),
                                                   compact);
    dataset.write(&value, memory_type);
    SetStringAttribute(dataset, "units", units);
  });
}

void TraceFile::WriteScalar(const std::string& path, double value, const std::string& units) {
  WriteScalarDataset(*impl_, path, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE, value,
                     units);
}

void TraceFile::WriteInteger(const std::string& path, std::int64_t value, const std::string& units) {
  WriteScalarDataset(*impl_, path, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, value,
                     units);
}

void TraceFile::WriteString(const std::string& path, const std::string& text) {
  const std::string object = NormalizeObjectPath(path, "dataset path");
  GuardedWrite(*impl_, "cannot write " + Quote(object) + " to " + impl_->Describe(), [&] {
    impl_->RequireWritable("write " + Quote(object));
    RequireFreePath(*impl_->file, object, "cannot write " + Quote(object), impl_->Describe());
    CreateGroups(*impl_->file, object, /*itself=*/false);
    const H5::StrType type = VariableString();
    H5::DataSet dataset = impl_->file->createDataSet(object, type, H5::DataSpace(H5S_SCALAR),
                                                     H5::DSetCreatPropList::DEFAULT,
                                                     H5::DSetAccPropList::DEFAULT, IntermediateGroups());
    dataset.write(text, type);
  });
}

// Runs `set` on the object at `object` of `impl`'s file (for the attribute
// writers below).
template <typename F>
void SetAttributeOf(TraceFile::Impl& impl, const std::string& object, const std::string& name,
                    F&& set) {
  const std::string abs = Absolute(object) == "/" ? "/" : NormalizeObjectPath(object, "object path");
  const std::string describe = Quote(abs) + " of " + impl.Describe();
  GuardedWrite(impl, "cannot write attribute " + Quote(name) + " of " + describe, [&] {
    impl.RequireWritable("write attribute " + Quote(name));
    WithObjectAt(*impl.file, abs, describe, [&](H5::H5Object& o) { set(o); });
  });
}

void TraceFile::WriteStringAttribute(const std::string& object, const std::string& name,
                                     const std::string& value) {
  SetAttributeOf(*impl_, object, name, [&](H5::H5Object& o) { SetStringAttribute(o, name, value); });
}

void TraceFile::WriteIntegerAttribute(const std::string& object, const std::string& name,
                                      std::int64_t value) {
  SetAttributeOf(*impl_, object, name, [&](H5::H5Object& o) {
    SetScalarAttribute<std::int64_t>(o, name, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64,
                                     value);
  });
}

void TraceFile::CopyFrom(const std::string& source_file, const std::string& source_object,
                         const std::string& target_object) {
  const std::string source = NormalizeObjectPath(source_object, "source object");
  const std::string target = NormalizeObjectPath(target_object, "target object");
  const std::string what = "cannot copy " + Quote(source) + " of " + Quote(source_file) + " to " +
                           Quote(target) + " of " + impl_->Describe();
  GuardedWrite(*impl_, what, [&] {
    impl_->RequireWritable("copy " + Quote(source));
    RequireFreePath(*impl_->file, target, "cannot copy to " + Quote(target), impl_->Describe());
    H5::H5File input(source_file, H5F_ACC_RDONLY);
    if (!ObjectExists(input, source)) throw OutputError(what + ": no such object");
    CreateGroups(*impl_->file, target, /*itself=*/false);
    const H5::LinkCreatPropList lcpl = IntermediateGroups();
    if (H5Ocopy(input.getId(), source.c_str(), impl_->file->getId(), target.c_str(), H5P_DEFAULT,
                lcpl.getId()) < 0) {
      const std::string message = OneLine(what) + ": " + Hdf5Error("H5Ocopy failed");
      impl_->CheckHealth();
      throw OutputError(message);
    }
  });
}

void TraceFile::Commit() {
  Impl& impl = *impl_;
  GuardedWrite(impl, "cannot finish " + impl.Describe() + " (temporary " + Quote(impl.temporary_path) + ")",
               [&] {
                 impl.RequireWritable("commit");
                 impl.accepting.store(false);
                 for (auto& weak : impl.runs) {
                   auto run = weak.lock();
                   if (run && !run->closed && run->write_error.empty()) run->Flush();
                 }
                 if (!impl.CheckHealth()) {
                   throw OutputError("cannot finish " + impl.Describe() + ": " + impl.broken);
                 }
                 for (auto& weak : impl.runs) {
                   if (auto run = weak.lock()) run->Close();
                 }
                 impl.runs.clear();
                 try {
                   impl.file->close();  // nothing left to flush: cannot fail on a full disk
                 } catch (const H5::Exception&) {
                   (void)impl.file.release();  // its id is unusable: never touch it again
                   throw;
                 }
                 impl.file.reset();
               });
  // The data must be on disk before the rename makes it visible.
  const int fd = ::open(impl.temporary_path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd >= 0) {
    const int rc = ::fsync(fd);
    const int error = errno;
    ::close(fd);
    if (rc != 0 && error != EINVAL && error != EROFS) {
      impl.Discard();
      throw OutputError("cannot write " + impl.Describe() + ": fsync failed (" + ErrnoText(error) +
                        ")");
    }
  }
  int rc = 0;
  if (impl.overwrite) {
    rc = std::rename(impl.temporary_path.c_str(), impl.path.c_str());
  } else {
#ifdef RENAME_NOREPLACE
    rc = ::renameat2(AT_FDCWD, impl.temporary_path.c_str(), AT_FDCWD, impl.path.c_str(),
                     RENAME_NOREPLACE);
    if (rc != 0 && (errno == EINVAL || errno == ENOSYS || errno == ENOTSUP))
#endif
    {
      struct stat st {};
      if (::stat(impl.path.c_str(), &st) == 0) {
        rc = -1;
        errno = EEXIST;
      } else {
        rc = std::rename(impl.temporary_path.c_str(), impl.path.c_str());
      }
    }
  }
  if (rc != 0) {
    const int error = errno;
    {
      std::lock_guard<std::mutex> lock(Hdf5Mutex());
      impl.phase = Impl::Phase::kKept;
    }
    UnregisterTemporary(impl.slot);
    impl.slot = -1;
    const std::string reason = error == EEXIST ? "it appeared while the experiment ran"
                                               : ErrnoText(error);
    throw OutputError("cannot move the results into " + Quote(impl.path) + " (" + reason +
                      "); they are kept in " + Quote(impl.temporary_path));
  }
  {
    std::lock_guard<std::mutex> lock(Hdf5Mutex());
    impl.phase = Impl::Phase::kCommitted;
  }
  UnregisterTemporary(impl.slot);
  impl.slot = -1;
}

void TraceFile::Abort() noexcept {
  bool open = false;
  {
    std::lock_guard<std::mutex> lock(Hdf5Mutex());
    open = impl_->phase == Impl::Phase::kOpen;
  }
  if (open) impl_->Discard();
}

void TraceFile::RemoveAllTemporaries() noexcept {
  for (TemporarySlot& slot : g_temporaries) {
    if (slot.state.load() == kSlotLive) ::unlink(slot.path);
  }
}

// ---------------------------------------------------------------------------
// RunWriter.

RunWriter::RunWriter(std::shared_ptr<State> state) : state_(std::move(state)) {}

RunWriter::~RunWriter() {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  if (state_->closed) return;
  if (state_->write_error.empty() && state_->file->broken.empty()) {
    try {
      state_->Flush();  // best effort: the status says "incomplete" anyway
    } catch (const H5::Exception&) {
      H5Eclear2(H5E_DEFAULT);
    }
  }
  state_->file->CheckHealth();  // the flush before any close
  state_->Close();
}

void RunWriter::OnSample(const Sample& s) {
  if (s.index % state_->every != 0) return;
  State& state = *state_;
  if (state.finished) {
    throw std::logic_error("RunWriter::OnSample after Finish for " + state.Describe());
  }
  // Rows are buffered and compressed without the HDF5 mutex (the buffers are
  // this run's alone); the lock is taken once per chunk, to write it, or
  // when the file may no longer take samples, to say why.
  if (state.closed || !state.write_error.empty() || !state.file->accepting.load()) {
    GuardedWrite(*state.file, "cannot write samples of " + state.Describe(),
                 [&] { state.RequireWritable("write samples"); });
  }
  state.Append(s);
  if (state.rows_buffered < kChunkRows) return;
  state.Compress();
  GuardedWrite(*state.file, "cannot write samples of " + state.Describe(), [&] {
    state.RequireWritable("write samples");
    state.FlushOrFail();
  });
}

void RunWriter::Finish(const Metrics& metrics, const IntegratorCounters& counters,
                       const RunStatus& status) {
  if (state_->finished) {
    throw std::logic_error("RunWriter::Finish called twice for " + state_->Describe());
  }
  std::string message = status.message;
  if (!status.ok && message.empty()) {
    std::ostringstream text;
    text << (status.quantity.empty() ? "run" : status.quantity) << " failed at t = " << status.time
         << " s";
    message = text.str();
  }
  // The last rows are compressed before the lock is taken (see OnSample).
  if (!state_->closed && state_->write_error.empty()) state_->Compress();
  GuardedWrite(*state_->file, "cannot finish " + state_->Describe(), [&] {
    state_->RequireWritable("finish");
    state_->FlushOrFail();
    H5::Group& g = *state_->group;
    CreateTrackedGroup(g, "metrics");
    H5::Group metrics_group = g.openGroup("metrics");
    H5::DSetCreatPropList compact;
    compact.setLayout(H5D_COMPACT);
    for (const auto& [name, value] : metrics.Named()) {
      H5::DataSet d = metrics_group.createDataSet(name, H5::PredType::IEEE_F64LE,
                                                  H5::DataSpace(H5S_SCALAR), compact);
      d.write(&value, H5::PredType::NATIVE_DOUBLE);
      SetStringAttribute(d, "units", MetricUnits(name));
    }
    for (const auto& [name, value] : counters.Named()) {
      const std::int64_t v = value;
      H5::DataSet d = metrics_group.createDataSet(name, H5::PredType::STD_I64LE,
                                                  H5::DataSpace(H5S_SCALAR), compact);
      d.write(&v, H5::PredType::NATIVE_INT64);
      SetStringAttribute(d, "units", "1");
    }
    SetStringAttribute(g, "status", status.ok ? "ok" : "failed");
    SetStringAttribute(g, "message", status.ok ? "" : message);
    SetStringAttribute(g, "status_quantity", status.ok ? "" : status.quantity);
    SetScalarAttribute<double>(g, "status_time", H5::PredType::IEEE_F64LE,
                               H5::PredType::NATIVE_DOUBLE, status.time);
  });
  // The flush before closing the run's handles (see TraceFile::Impl).
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  const bool healthy = state_->file->CheckHealth();
  state_->finished = true;
  state_->Close();
  if (!healthy) {
    throw OutputError("cannot finish " + state_->Describe() + ": " + state_->file->broken);
  }
}

long RunWriter::rows() const {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  return static_cast<long>(state_->rows_written + state_->rows_buffered);
}

const std::string& RunWriter::group() const { return state_->name; }

// ---------------------------------------------------------------------------
// TraceReader.

struct TraceReader::Impl {
  std::string path;
  std::unique_ptr<H5::H5File> file;

  std::string Describe(const std::string& object) const {
    return Quote(Absolute(object)) + " of " + Quote(path);
  }
  // Calls f(H5::H5Object&) on the group or dataset at `object`.
  template <typename F>
  void WithObject(const std::string& object, F&& f) const {
    WithObjectAt(*file, Absolute(object), Describe(object), std::forward<F>(f));
  }
  H5::DataSet OpenDataSet(const std::string& object) const {
    const std::string abs = Absolute(object);
    if (!ObjectExists(*file, abs)) throw OutputError("no dataset " + Describe(object));
    if (file->childObjType(abs) != H5O_TYPE_DATASET) {
      throw OutputError(Describe(object) + " is not a dataset");
    }
    return file->openDataSet(abs);
  }
  H5::Attribute OpenAttribute(H5::H5Object& o, const std::string& object, const std::string& name) const {
    if (!o.attrExists(name)) {
      throw OutputError("no attribute " + Quote(name) + " on " + Describe(object));
    }
    return o.openAttribute(name);
  }
  void ListRuns(const std::string& group, std::vector<std::string>* runs) const {
    H5::Group g = file->openGroup(group.empty() ? "/" : group);
    const hsize_t n = g.getNumObjs();
    for (hsize_t i = 0; i < n; ++i) {
      const std::string name = g.getObjnameByIdx(i);
      if (g.childObjType(name) != H5O_TYPE_GROUP) continue;
      const std::string child = group + "/" + name;
      H5::Group c = g.openGroup(name);
      if (c.nameExists("t") && c.childObjType("t") == H5O_TYPE_DATASET) runs->push_back(child.substr(1));
      ListRuns(child, runs);
    }
  }
};

TraceReader::TraceReader(const std::string& path) : impl_(std::make_unique<Impl>()) {
  impl_->path = path;
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    throw OutputError("cannot open trace file " + Quote(path) + ": " + ErrnoText(errno));
  }
  Guarded("cannot open trace file " + Quote(path), [&] {
    if (!H5::H5File::isHdf5(path)) {
      throw OutputError("cannot open trace file " + Quote(path) + ": not an HDF5 file");
    }
    impl_->file = std::make_unique<H5::H5File>(path, H5F_ACC_RDONLY);
  });
}

TraceReader::~TraceReader() {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  CloseQuietly(impl_->file);
}

std::vector<std::string> TraceReader::ListRuns() const {
  return Guarded("cannot list the runs of " + Quote(impl_->path), [&] {
    std::vector<std::string> runs;
    impl_->ListRuns("", &runs);
    return runs;
  });
}

std::vector<std::string> TraceReader::ListChildren(const std::string& group,
                                                  bool creation_order) const {
  return Guarded("cannot list " + impl_->Describe(group), [&] {
    const std::string abs = Absolute(group);
    if (!ObjectExists(*impl_->file, abs) ||
        (abs != "/" && impl_->file->childObjType(abs) != H5O_TYPE_GROUP)) {
      throw OutputError("no group " + impl_->Describe(group));
    }
    H5::Group g = impl_->file->openGroup(abs);
    std::vector<std::string> names;
    unsigned tracked = 0;
    if (creation_order) {
      const hid_t gcpl = H5Gget_create_plist(g.getId());
      if (gcpl < 0 || H5Pget_link_creation_order(gcpl, &tracked) < 0) tracked = 0;
      if (gcpl >= 0) H5Pclose(gcpl);
    }
    for (hsize_t i = 0; i < g.getNumObjs(); ++i) {
      if ((tracked & H5P_CRT_ORDER_INDEXED) == 0) {
        names.push_back(g.getObjnameByIdx(i));
        continue;
      }
      const ssize_t size = H5Lget_name_by_idx(g.getId(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i,
                                              nullptr, 0, H5P_DEFAULT);
      std::vector<char> name(size > 0 ? static_cast<std::size_t>(size) + 1 : 1, '\0');
      if (size < 0 || H5Lget_name_by_idx(g.getId(), ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, i,
                                         name.data(), name.size(), H5P_DEFAULT) < 0) {
        throw H5::GroupIException("H5Lget_name_by_idx", "cannot list " + impl_->Describe(group));
      }
      names.emplace_back(name.data());
    }
    return names;
  });
}

bool TraceReader::Exists(const std::string& path) const {
  return Guarded("cannot look up " + impl_->Describe(path),
                 [&] { return ObjectExists(*impl_->file, Absolute(path)); });
}

bool TraceReader::IsDataset(const std::string& path) const {
  return Guarded("cannot look up " + impl_->Describe(path), [&] {
    const std::string abs = Absolute(path);
    return abs != "/" && ObjectExists(*impl_->file, abs) &&
           impl_->file->childObjType(abs) == H5O_TYPE_DATASET;
  });
}

bool TraceReader::HasAttribute(const std::string& object, const std::string& name) const {
  return Guarded("cannot read attribute " + Quote(name) + " of " + impl_->Describe(object), [&] {
    bool has = false;
    impl_->WithObject(object, [&](H5::H5Object& o) { has = o.attrExists(name); });
    return has;
  });
}

Eigen::MatrixXd TraceReader::ReadDataset(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    const H5T_class_t type_class = d.getTypeClass();
    if (type_class != H5T_FLOAT && type_class != H5T_INTEGER) {
      throw OutputError(impl_->Describe(path) + " is not numeric");
    }
    H5::DataSpace space = d.getSpace();
    const int rank = space.getSimpleExtentNdims();
    if (rank > 2) throw OutputError(impl_->Describe(path) + " has rank " + std::to_string(rank));
    hsize_t dims[2] = {1, 1};
    if (rank > 0) space.getSimpleExtentDims(dims);
    Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> m(dims[0], dims[1]);
    if (m.size() > 0) d.read(m.data(), H5::PredType::NATIVE_DOUBLE);
    return Eigen::MatrixXd(m);
  });
}

std::vector<std::uint64_t> TraceReader::ReadShape(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    H5::DataSpace space = d.getSpace();
    const int rank = space.getSimpleExtentNdims();
    std::vector<hsize_t> dims(static_cast<std::size_t>(rank));
    if (rank > 0) space.getSimpleExtentDims(dims.data());
    return std::vector<std::uint64_t>(dims.begin(), dims.end());
  });
}

std::string TraceReader::ReadUnits(const std::string& path) const {
  return ReadStringAttribute(path, "units");
}

double TraceReader::ReadScalar(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    const H5T_class_t type_class = d.getTypeClass();
    if ((type_class != H5T_FLOAT && type_class != H5T_INTEGER) ||
        d.getSpace().getSimpleExtentNpoints() != 1) {
      throw OutputError(impl_->Describe(path) + " is not a numeric scalar");
    }
    double value = 0;
    d.read(&value, H5::PredType::NATIVE_DOUBLE);
    return value;
  });
}

std::int64_t TraceReader::ReadInteger(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    if (d.getTypeClass() != H5T_INTEGER || d.getSpace().getSimpleExtentNpoints() != 1) {
      throw OutputError(impl_->Describe(path) + " is not an integer scalar");
    }
    std::int64_t value = 0;
    d.read(&value, H5::PredType::NATIVE_INT64);
    return value;
  });
}

std::string TraceReader::ReadString(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    if (d.getTypeClass() != H5T_STRING || d.getSpace().getSimpleExtentNpoints() != 1) {
      throw OutputError(impl_->Describe(path) + " is not a scalar string");
    }
    std::string value;
    d.read(value, d.getStrType());
    return value;
  });
}

std::string TraceReader::ReadStringAttribute(const std::string& object, const std::string& name) const {
  return Guarded("cannot read attribute " + Quote(name) + " of " + impl_->Describe(object), [&] {
    std::string value;
    impl_->WithObject(object, [&](H5::H5Object& o) {
      H5::Attribute a = impl_->OpenAttribute(o, object, name);
      if (a.getTypeClass() != H5T_STRING) {
        throw OutputError("attribute " + Quote(name) + " of " + impl_->Describe(object) +
                          " is not a string");
      }
      a.read(a.getStrType(), value);
    });
    return value;
  });
}

std::uint64_t TraceReader::ReadUint64Attribute(const std::string& object, const std::string& name) const {
  return Guarded("cannot read attribute " + Quote(name) + " of " + impl_->Describe(object), [&] {
    std::uint64_t value = 0;
    impl_->WithObject(object, [&](H5::H5Object& o) {
      H5::Attribute a = impl_->OpenAttribute(o, object, name);
      if (a.getTypeClass() != H5T_INTEGER || a.getSpace().getSimpleExtentNpoints() != 1) {
        throw OutputError("attribute " + Quote(name) + " of " + impl_->Describe(object) +
                          " is not an integer scalar");
      }
      a.read(H5::PredType::NATIVE_UINT64, &value);
    });
    return value;
  });
}

double TraceReader::ReadNumberAttribute(const std::string& object, const std::string& name) const {
  return Guarded("cannot read attribute " + Quote(name) + " of " + impl_->Describe(object), [&] {
    double value = 0;
    impl_->WithObject(object, [&](H5::H5Object& o) {
      H5::Attribute a = impl_->OpenAttribute(o, object, name);
      const H5T_class_t type_class = a.getTypeClass();
      if ((type_class != H5T_FLOAT && type_class != H5T_INTEGER) ||
          a.getSpace().getSimpleExtentNpoints() != 1) {
        throw OutputError("attribute " + Quote(name) + " of " + impl_->Describe(object) +
                          " is not a numeric scalar");
      }
      a.read(H5::PredType::NATIVE_DOUBLE, &value);
    });
    return value;
  });
}

SummaryTable TraceReader::ReadSummary(const std::string& path) const {
  return Guarded("cannot read " + impl_->Describe(path), [&] {
    H5::DataSet d = impl_->OpenDataSet(path);
    if (d.getTypeClass() != H5T_COMPOUND) throw OutputError(impl_->Describe(path) + " is not a table");
    const H5::CompType file_type = d.getCompType();
    const int members = file_type.getNmembers();
    // A memory layout: fixed-length strings as stored, floating-point
    // numbers as float64, integers as int64.
    enum Kind { kString, kNumber, kInteger };
    struct Member {
      std::string name;
      Kind kind;
      std::size_t offset, size;
    };
    std::vector<Member> layout;
    std::size_t row_size = 0;
    for (int i = 0; i < members; ++i) {
      const unsigned u = static_cast<unsigned>(i);
      const H5T_class_t member_class = file_type.getMemberClass(u);
      Member m{file_type.getMemberName(u), kNumber, row_size, sizeof(double)};
      if (member_class == H5T_STRING) {
        m.kind = kString;
        const H5::StrType s = file_type.getMemberStrType(u);
        if (s.isVariableStr()) {
          throw OutputError(impl_->Describe(path) + ": variable-length string column " +
                            Quote(m.name) + " is not supported");
        }
        m.size = s.getSize();
      } else if (member_class == H5T_INTEGER) {
        m.kind = kInteger;
      } else if (member_class != H5T_FLOAT) {
        throw OutputError(impl_->Describe(path) + ": column " + Quote(m.name) +
                          " is neither a string nor a number");
      }
      row_size += m.size;
      layout.push_back(m);
    }
    H5::CompType memory_type(std::max<std::size_t>(row_size, 1));
    for (const Member& m : layout) {
      if (m.kind == kString) {
        H5::StrType s(H5::PredType::C_S1, m.size);
        s.setStrpad(H5T_STR_NULLPAD);
        s.setCset(H5T_CSET_UTF8);
        memory_type.insertMember(m.name, m.offset, s);
      } else {
        memory_type.insertMember(m.name, m.offset,
                                 m.kind == kNumber ? H5::PredType::NATIVE_DOUBLE
                                                   : H5::PredType::NATIVE_INT64);
      }
    }
    const hssize_t rows = d.getSpace().getSimpleExtentNpoints();
    std::vector<char> buffer(static_cast<std::size_t>(rows) * row_size, '\0');
    if (rows > 0) d.read(buffer.data(), memory_type);
    SummaryTable table;
    for (const Member& m : layout) {
      (m.kind == kString ? table.string_columns
                         : m.kind == kNumber ? table.number_columns : table.integer_columns)
          .push_back(m.name);
      table.order.push_back(m.name);
    }
    for (hssize_t r = 0; r < rows; ++r) {
      const char* row = buffer.data() + static_cast<std::size_t>(r) * row_size;
      std::vector<std::string> strings;
      std::vector<double> numbers;
      std::vector<std::int64_t> integers;
      for (const Member& m : layout) {
        if (m.kind == kString) {
          const char* begin = row + m.offset;
          strings.emplace_back(begin, strnlen(begin, m.size));
        } else if (m.kind == kNumber) {
          double v = 0;
          std::memcpy(&v, row + m.offset, sizeof(double));
          numbers.push_back(v);
        } else {
          std::int64_t v = 0;
          std::memcpy(&v, row + m.offset, sizeof(v));
          integers.push_back(v);
        }
      }
      table.strings.push_back(std::move(strings));
      table.numbers.push_back(std::move(numbers));
      if (!table.integer_columns.empty()) table.integers.push_back(std::move(integers));
    }
    return table;
  });
}

}  // namespace stewart
