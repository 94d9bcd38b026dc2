// How a subcommand of stewart-run ends on an exception: one line on stderr
// and the exit code stewart::ExitCodeFor decides.
#pragma once

#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "stewart/common/user_error.h"
#include "stewart/io/output_error.h"

namespace stewart_app {

// Runs `body`, turning an exception into one line on stderr and the exit
// code of stewart::ExitCodeFor. An InvalidParameter names a field of the
// spec, not the spec: its line is prefixed by `spec_path`.
template <typename F>
inline int WithExitCodes(const std::string& spec_path, F&& body) {
  try {
    return body();
  } catch (const std::exception& e) {
    const bool names_a_field = dynamic_cast<const stewart::InvalidParameter*>(&e) != nullptr;
    std::cerr << "stewart-run: " << (names_a_field ? spec_path + ": " : "") << e.what() << "\n";
    const int code = stewart::ExitCodeFor(e);
    if (dynamic_cast<const stewart::OutputError*>(&e) != nullptr) {
      // The trace file is closed and its temporary removed by now. After a
      // failed write (a full disk) HDF5 1.10.8 crashes in its own exit-time
      // clean-up (H5F__close_cb); skip it so that the exit code stays.
      std::cout.flush();
      std::cerr.flush();
      std::_Exit(code);
    }
    return code;
  }
}

}  // namespace stewart_app
