// Internal to lib/stewart/io/: the process-wide HDF5 lock and the capture of
// HDF5's error stack as one line of text (never printed).
#pragma once

#include <mutex>
#include <string>
#include <utility>

#include <H5Cpp.h>

#include "stewart/io/output_error.h"

namespace stewart::io_detail {

/// Serialises every HDF5 call of the process (the C++ API and the objects
/// shared between threads are not thread-safe, whatever the C library's
/// build).
std::mutex& Hdf5Mutex();

/// `text` on one line: newlines and tabs become spaces, runs of spaces
/// collapse, trailing spaces go.
std::string OneLine(const std::string& text);

/// Call with Hdf5Mutex() held: from now on HDF5 errors of the calling thread
/// are captured (see Hdf5Error), never printed. A thread-safe HDF5 keeps the
/// setting per thread, so every thread calls this before its first HDF5 call.
void SilenceHdf5();
/// Forgets the captured error. Call with Hdf5Mutex() held.
void ResetHdf5Error();
/// "<outermost> (<innermost>)" of the first HDF5 failure since the last
/// ResetHdf5Error(), the innermost being the failed system call and its
/// reason (strerror: "No space left on device") when the stack holds one;
/// OneLine(fallback) when none was captured. Call with Hdf5Mutex() held.
std::string Hdf5Error(const std::string& fallback);

/// Runs `body` with the HDF5 mutex held, converting H5::Exception to
/// OutputError("<what>: <HDF5 message>") after calling `on_failure()` (still
/// under the lock). Every HDF5 object that `body` creates is destroyed
/// before the lock is released.
template <typename F, typename OnFailure>
auto Guarded(const std::string& what, F&& body, OnFailure&& on_failure) -> decltype(body()) {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  ResetHdf5Error();
  try {
    return std::forward<F>(body)();
  } catch (const H5::Exception& e) {
    const std::string message = OneLine(what) + ": " + Hdf5Error(e.getDetailMsg());
    std::forward<OnFailure>(on_failure)();
    throw OutputError(message);
  }
}

/// The same with nothing to do on a failure.
template <typename F>
auto Guarded(const std::string& what, F&& body) -> decltype(body()) {
  return Guarded(what, std::forward<F>(body), [] {});
}

}  // namespace stewart::io_detail
