// Bad input and the exit codes of the command line: one base class for every
// error that the user's input causes (a spec, a command-line argument, an
// output path or file, the shards of a merge), and the one function that
// turns an exception into the exit code of stewart-run.
#pragma once

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>

namespace stewart {

/// The exit codes of stewart-run: 0 success; 2 bad input (a spec, the
/// command line, an output path or file); 3 a numerical failure (a run
/// stopped by its Status, which is never thrown); 1 anything else. A signal
/// exits with 128 + its number.
enum ExitCode : int { kExitOk = 0, kExitOther = 1, kExitBadInput = 2, kExitNumerical = 3 };

/// Bad input: what the user gave cannot be used. One line, the message.
/// SpecError, CsvError, OutputError, MergeError, InvalidParameter and every
/// other error of the user's input derive from it, so that ExitCodeFor
/// decides their exit code in one place. An std::invalid_argument (what
/// InvalidParameter has always been), not an std::runtime_error: the
/// catches of std::runtime_error that turn a failed design or a singular
/// estimate into a message or a status do not take bad input for one.
class UserError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// A parameter out of its range: the field (a dotted spec key such as
/// "estimator.process_std.force"), what was expected and what was given;
/// what() is "FIELD: MESSAGE".
class InvalidParameter : public UserError {
 public:
  InvalidParameter(std::string field, const std::string& message)
      : UserError(field + ": " + message), field_(std::move(field)) {}
  const std::string& field() const { return field_; }

 private:
  std::string field_;
};

/// kExitBadInput for a UserError, kExitOther for any other exception.
int ExitCodeFor(const std::exception& error);

}  // namespace stewart
