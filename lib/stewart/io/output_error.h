// The one exception type of the trace file's input and output.
#pragma once

#include "stewart/common/user_error.h"

namespace stewart {

/// A failure to check, write, commit or read an output file: one line naming
/// the path (and, for HDF5 failures, the innermost HDF5 error message). A
/// UserError (common/user_error.h): the output path is the user's input.
class OutputError : public UserError {
 public:
  using UserError::UserError;
};

}  // namespace stewart
