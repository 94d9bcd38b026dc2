#include "stewart/io/summary_layout.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <stdexcept>

#include "stewart/io/hdf5_objects.h"
#include "stewart/io/message_text.h"
#include "stewart/io/object_path.h"
#include "stewart/io/output_error.h"

namespace stewart::io_detail {
namespace {

// The columns of `table`, in the order of `order` or, when it is empty,
// strings, integers, numbers; checks their names.
std::vector<SummaryColumn> ColumnsOf(const SummaryTable& table) {
  std::vector<SummaryColumn> columns;
  for (std::size_t c = 0; c < table.string_columns.size(); ++c)
    columns.push_back({table.string_columns[c], SummaryKind::kString, c});
  for (std::size_t c = 0; c < table.integer_columns.size(); ++c)
    columns.push_back({table.integer_columns[c], SummaryKind::kInteger, c});
  for (std::size_t c = 0; c < table.number_columns.size(); ++c)
    columns.push_back({table.number_columns[c], SummaryKind::kNumber, c});
  if (columns.empty()) throw std::invalid_argument("summary table has no columns");
  for (std::size_t i = 0; i < columns.size(); ++i) {
    if (columns[i].name.empty()) throw std::invalid_argument("summary table: empty column name");
    for (std::size_t j = 0; j < i; ++j) {
      if (columns[i].name == columns[j].name) {
        throw std::invalid_argument("summary table: repeated column " + Quote(columns[i].name));
      }
    }
  }
  if (table.order.empty()) return columns;
  std::vector<SummaryColumn> ordered;
  for (const std::string& name : table.order) {
    const auto it = std::find_if(columns.begin(), columns.end(),
                                 [&](const SummaryColumn& c) { return c.name == name; });
    if (it == columns.end()) {
      throw std::invalid_argument("summary table: order names an unknown column " + Quote(name));
    }
    ordered.push_back(*it);
  }
  if (ordered.size() != columns.size()) {
    throw std::invalid_argument("summary table: order does not name every column once");
  }
  return ordered;
}

// Throws std::invalid_argument unless every row has a cell per column.
void CheckRows(const SummaryTable& table) {
  const std::size_t n_strings = table.string_columns.size();
  const std::size_t n_numbers = table.number_columns.size();
  const std::size_t n_integers = table.integer_columns.size();
  const std::string rows_of_strings =
      std::to_string(table.strings.size()) + " rows of strings but ";
  if (table.numbers.size() != table.strings.size()) {
    throw std::invalid_argument("summary table: " + rows_of_strings +
                                std::to_string(table.numbers.size()) + " rows of numbers");
  }
  if (n_integers > 0 && table.integers.size() != table.strings.size()) {
    throw std::invalid_argument("summary table: " + rows_of_strings +
                                std::to_string(table.integers.size()) + " rows of integers");
  }
  for (std::size_t r = 0; r < table.rows(); ++r) {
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
}

// The compound type of `layout`, in memory and in the file.
H5::CompType CompoundType(const SummaryLayout& layout) {
  H5::CompType type(std::max<std::size_t>(layout.row_size, 1));
  for (const SummaryColumn& c : layout.columns) {
    if (c.kind == SummaryKind::kString) {
      type.insertMember(c.name, c.offset, FixedString(c.size));
    } else {
      type.insertMember(c.name, c.offset,
                        c.kind == SummaryKind::kNumber ? H5::PredType::NATIVE_DOUBLE
                                                       : H5::PredType::NATIVE_INT64);
    }
  }
  return type;
}

// The layout of the compound type of a file, members in its order.
SummaryLayout LayoutOf(const H5::CompType& file_type, const std::string& describe) {
  SummaryLayout layout;
  const int members = file_type.getNmembers();
  for (int i = 0; i < members; ++i) {
    const unsigned u = static_cast<unsigned>(i);
    const H5T_class_t member_class = file_type.getMemberClass(u);
    SummaryColumn m{file_type.getMemberName(u), SummaryKind::kNumber, 0, layout.row_size,
                    sizeof(double)};
    if (member_class == H5T_STRING) {
      m.kind = SummaryKind::kString;
      const H5::StrType s = file_type.getMemberStrType(u);
      if (s.isVariableStr()) {
        throw OutputError(describe + ": variable-length string column " + Quote(m.name) +
                          " is not supported");
      }
      m.size = s.getSize();
    } else if (member_class == H5T_INTEGER) {
      m.kind = SummaryKind::kInteger;
    } else if (member_class != H5T_FLOAT) {
      throw OutputError(describe + ": column " + Quote(m.name) +
                        " is neither a string nor a number");
    }
    layout.row_size += m.size;
    layout.columns.push_back(m);
  }
  return layout;
}

// The rows of `buffer` (`rows` rows packed as `layout`) as a table.
SummaryTable UnpackRows(const SummaryLayout& layout, const std::vector<char>& buffer,
                        std::size_t rows) {
  SummaryTable table;
  for (const SummaryColumn& m : layout.columns) {
    (m.kind == SummaryKind::kString   ? table.string_columns
     : m.kind == SummaryKind::kNumber ? table.number_columns
                                      : table.integer_columns)
        .push_back(m.name);
    table.order.push_back(m.name);
  }
  for (std::size_t r = 0; r < rows; ++r) {
    const char* row = buffer.data() + r * layout.row_size;
    std::vector<std::string> strings;
    std::vector<double> numbers;
    std::vector<std::int64_t> integers;
    for (const SummaryColumn& m : layout.columns) {
      if (m.kind == SummaryKind::kString) {
        const char* begin = row + m.offset;
        strings.emplace_back(begin, strnlen(begin, m.size));
      } else if (m.kind == SummaryKind::kNumber) {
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
}

}  // namespace

SummaryLayout LayoutOf(const SummaryTable& table) {
  SummaryLayout layout;
  layout.columns = ColumnsOf(table);
  CheckRows(table);
  if (!table.units.empty() && table.units.size() != layout.columns.size()) {
    throw std::invalid_argument("summary table: " + std::to_string(table.units.size()) +
                                " units for " + std::to_string(layout.columns.size()) + " columns");
  }
  for (const std::string& unit : table.units) {
    if (unit.find(", ") != std::string::npos) {
      throw std::invalid_argument("summary table: unit " + Quote(unit) + " holds the separator");
    }
  }
  for (SummaryColumn& c : layout.columns) {
    if (c.kind == SummaryKind::kString) {
      c.size = 1;  // bytes of the fixed-length string
      for (const auto& row : table.strings) c.size = std::max(c.size, row[c.index].size());
    } else {
      c.size = 8;
    }
    c.offset = layout.row_size;
    layout.row_size += c.size;
  }
  return layout;
}

std::vector<char> PackRows(const SummaryTable& table, const SummaryLayout& layout) {
  std::vector<char> buffer(table.rows() * layout.row_size, '\0');
  for (std::size_t r = 0; r < table.rows(); ++r) {
    char* row = buffer.data() + r * layout.row_size;
    for (const SummaryColumn& c : layout.columns) {
      if (c.kind == SummaryKind::kString) {
        const std::string& cell = table.strings[r][c.index];
        std::memcpy(row + c.offset, cell.data(), cell.size());
      } else if (c.kind == SummaryKind::kNumber) {
        std::memcpy(row + c.offset, &table.numbers[r][c.index], sizeof(double));
      } else {
        std::memcpy(row + c.offset, &table.integers[r][c.index], sizeof(std::int64_t));
      }
    }
  }
  return buffer;
}

void WriteSummaryDataset(const H5::H5Location& where, const std::string& path,
                         const SummaryLayout& layout, const std::vector<char>& packed,
                         std::size_t rows, const std::vector<std::string>& units) {
  const H5::CompType type = CompoundType(layout);
  const hsize_t dims[1] = {rows};
  H5::DataSet dataset = where.createDataSet(path, type, H5::DataSpace(1, dims));
  if (rows > 0) dataset.write(packed.data(), type);
  if (units.empty()) return;
  std::string joined;
  for (std::size_t i = 0; i < units.size(); ++i) joined += (i ? ", " : "") + units[i];
  SetStringAttribute(dataset, "units", joined);
}

SummaryTable ReadSummaryDataset(const H5::DataSet& d, const std::string& describe) {
  const SummaryLayout layout = LayoutOf(d.getCompType(), describe);
  const H5::CompType memory_type = CompoundType(layout);
  const std::size_t rows = static_cast<std::size_t>(d.getSpace().getSimpleExtentNpoints());
  std::vector<char> buffer(rows * layout.row_size, '\0');
  if (rows > 0) d.read(buffer.data(), memory_type);
  SummaryTable table = UnpackRows(layout, buffer, rows);
  if (d.attrExists("units")) {
    const H5::Attribute a = d.openAttribute("units");
    std::string joined;
    a.read(a.getStrType(), joined);
    for (std::size_t start = 0; start <= joined.size();) {
      std::size_t end = joined.find(", ", start);
      if (end == std::string::npos) end = joined.size();
      table.units.push_back(joined.substr(start, end - start));
      start = end + 2;
    }
    if (table.units.size() != layout.columns.size()) {
      throw OutputError(describe + ": its units attribute names " +
                        std::to_string(table.units.size()) + " units for " +
                        std::to_string(layout.columns.size()) + " columns");
    }
  }
  return table;
}

}  // namespace stewart::io_detail
