// Internal to lib/stewart/io/: the `/summary` table (SummaryTable) as an
// HDF5 compound dataset, one member per column: fixed-length UTF-8 strings,
// float64 numbers, int64 integers. Call the HDF5 functions with Hdf5Mutex()
// held.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include <H5Cpp.h>

#include "stewart/io/summary_table.h"

namespace stewart::io_detail {

enum class SummaryKind { kString, kNumber, kInteger };

/// One column of the table: its member of the compound type.
struct SummaryColumn {
  std::string name;
  SummaryKind kind;
  std::size_t index = 0;   // within its kind (SummaryTable::strings[r][index], ...)
  std::size_t offset = 0;  // bytes from the start of a row
  std::size_t size = 0;    // bytes
};

/// The columns in file order and the bytes of a row.
struct SummaryLayout {
  std::vector<SummaryColumn> columns;
  std::size_t row_size = 0;
};

/// The layout of `table` (strings as wide as their longest cell, at least 1
/// byte). Throws std::invalid_argument when a column name is empty or
/// repeated, `order` does not name every column once, a row's sizes do not
/// match the columns, or `units` is neither empty nor one per column
/// (without ", ").
SummaryLayout LayoutOf(const SummaryTable& table);

/// The rows of `table` packed as `layout` says (strings null-padded).
std::vector<char> PackRows(const SummaryTable& table, const SummaryLayout& layout);

/// Creates the one-dimensional compound dataset `path` of `where` holding
/// the `rows` packed rows `packed`, with the attribute `units` (one per
/// column, ", "-separated) unless `units` is empty. Throws H5::Exception.
void WriteSummaryDataset(const H5::H5Location& where, const std::string& path,
                         const SummaryLayout& layout, const std::vector<char>& packed,
                         std::size_t rows, const std::vector<std::string>& units);

/// Reads the compound dataset `d` back (floating-point members as float64,
/// integers as int64, its `units` attribute if any); `describe` names it in
/// errors. Throws OutputError if a member is a variable-length string or
/// neither a string nor a number or the units do not match the columns,
/// H5::Exception.
SummaryTable ReadSummaryDataset(const H5::DataSet& d, const std::string& describe);

}  // namespace stewart::io_detail
