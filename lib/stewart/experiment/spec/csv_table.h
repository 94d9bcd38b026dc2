// A small reader of numeric CSV files with a header line (the force and
// reference profiles of doc/model.md "Force profiles, initial state,
// reference trajectories"): every field a finite number, the columns named
// exactly, the first column strictly increasing.
#pragma once

#include <string>
#include <vector>

#include "stewart/common/user_error.h"

namespace stewart {

/// Bad CSV input: the file, the line and column (1-based; 0 when unknown)
/// and the column's name from the header (empty when it is not one column's).
/// A UserError (common/user_error.h).
class CsvError : public UserError {
 public:
  CsvError(std::string file, int line, int column, std::string column_name,
           const std::string& message);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  int column() const { return column_; }
  const std::string& column_name() const { return column_name_; }
  /// The message without the location.
  const std::string& reason() const { return reason_; }

 private:
  std::string file_;
  int line_, column_;
  std::string column_name_, reason_;
};

/// A numeric table: rows[i][j] is column `names[j]` of data row i.
struct CsvTable {
  std::vector<std::string> names;  // the requested column order
  std::vector<std::vector<double>> rows;
  std::string content;  // the file's bytes (for hashing)
};

/// Reads `path`: a header naming exactly the columns `names` (any order,
/// surrounding spaces ignored), then at least two data rows of finite numbers
/// with the first of `names` strictly increasing. Empty lines and lines
/// starting with '#' are skipped; CR-LF line ends are accepted. Returns the
/// columns in the order of `names`. Throws CsvError (line 0 for an unreadable
/// file, a directory, a device or pipe, or a file over 1 GiB).
CsvTable ReadNumericCsv(const std::string& path, const std::vector<std::string>& names);

/// The same from text; `file` names it in errors.
CsvTable ParseNumericCsv(const std::string& text, const std::string& file,
                         const std::vector<std::string>& names);

}  // namespace stewart
