// The `/summary` table of a sweep, as written (TraceFile::WriteSummary) and
// read back (TraceReader::ReadSummary).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

namespace stewart {

/// The `/summary` table: one row per sweep point. String cells (the run
/// name, swept values that are not numbers) become fixed-length UTF-8
/// strings, numbers float64, integers (sweep_index, status_ok, counters)
/// int64; h5py reads the table as a structured array. Columns are written in
/// the order `order` (every column name once) or, when it is empty, string,
/// then integer, then number columns.
struct SummaryTable {
  std::vector<std::string> string_columns;
  std::vector<std::string> number_columns;
  std::vector<std::string> integer_columns;
  std::vector<std::vector<std::string>> strings;    // [row][string column]
  std::vector<std::vector<double>> numbers;         // [row][number column]
  std::vector<std::vector<std::int64_t>> integers;  // [row][integer column]; may be empty
                                                    // when there are no integer columns
  std::vector<std::string> order;                   // file order of the columns; empty: see above
  /// The unit of each column in file order (the dataset's `units`
  /// attribute, ", "-separated): "1" for counts, "" for names; empty: no
  /// attribute.
  std::vector<std::string> units;

  /// Number of rows (strings.size(), which must equal numbers.size()).
  std::size_t rows() const { return strings.size(); }
};

}  // namespace stewart
