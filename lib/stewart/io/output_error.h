// The one exception type of the trace file's input and output.
#pragma once

#include <stdexcept>

namespace stewart {

/// A failure to check, write, commit or read an output file: one line naming
/// the path (and, for HDF5 failures, the innermost HDF5 error message).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace stewart
