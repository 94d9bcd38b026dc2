#include "stewart/io/hdf5_error.h"

namespace stewart::io_detail {
namespace {

// Collects the outermost (API-level) and innermost (most specific) non-empty
// descriptions of an error stack walked downward, and the first that reports
// a failed system call (its errno's text).
struct ErrorEnds {
  std::string outermost, innermost, system;
};

bool IsSystemError(const std::string& desc) {
  return desc.find("error message = '") != std::string::npos;
}

herr_t CollectEnds(unsigned /*n*/, const H5E_error2_t* error, void* data) {
  auto* ends = static_cast<ErrorEnds*>(data);
  if (error != nullptr && error->desc != nullptr && error->desc[0] != '\0') {
    if (ends->outermost.empty()) ends->outermost = error->desc;
    ends->innermost = error->desc;
    if (ends->system.empty() && IsSystemError(error->desc)) ends->system = error->desc;
  }
  return 0;
}

// The innermost message of a failed system call lists buffers, offsets and
// times; keeps its head and the system's reason.
std::string ShortenSystemError(const std::string& inner) {
  const std::string marker = "error message = '";
  const std::size_t at = inner.find(marker);
  if (at == std::string::npos) return inner;
  const std::size_t end = inner.find('\'', at + marker.size());
  return inner.substr(0, inner.find(':')) + ": " +
         inner.substr(at + marker.size(),
                      end == std::string::npos ? std::string::npos : end - at - marker.size());
}

// The first HDF5 failure since the last ResetHdf5Error(). HDF5 hands the
// error stack to CaptureHdf5Error, installed in place of its printing
// handler, as each failing API call returns: the stack must be read there,
// because the next API call (e.g. closing a property list while an exception
// unwinds) clears it. Guarded by Hdf5Mutex().
std::string g_first_hdf5_error;

herr_t CaptureHdf5Error(hid_t stack, void* /*client_data*/) {
  if (!g_first_hdf5_error.empty()) return 0;
  ErrorEnds ends;
  H5Ewalk2(stack, H5E_WALK_DOWNWARD, &CollectEnds, &ends);
  if (ends.outermost.empty()) {
    g_first_hdf5_error = "unknown HDF5 error";
    return 0;
  }
  // The system's reason (a full disk, a quota, an I/O error) says more than
  // any internal error HDF5 reports beneath it.
  const std::string inner = ShortenSystemError(ends.system.empty() ? ends.innermost : ends.system);
  g_first_hdf5_error =
      OneLine(ends.outermost == inner ? inner : ends.outermost + " (" + inner + ")");
  return 0;
}

}  // namespace

std::mutex& Hdf5Mutex() {
  static std::mutex mutex;
  return mutex;
}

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

void SilenceHdf5() {
  // HDF5 built thread-safe (as Debian's is) keeps one error stack, and one
  // automatic handler, per thread: every thread that calls HDF5 installs it.
  thread_local bool silenced = false;
  if (!silenced) {
    H5Eset_auto2(H5E_DEFAULT, &CaptureHdf5Error, nullptr);
    silenced = true;
  }
}

void ResetHdf5Error() { g_first_hdf5_error.clear(); }

std::string Hdf5Error(const std::string& fallback) {
  return g_first_hdf5_error.empty() ? OneLine(fallback) : g_first_hdf5_error;
}

}  // namespace stewart::io_detail
