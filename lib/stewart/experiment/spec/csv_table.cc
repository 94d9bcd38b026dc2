#include "stewart/experiment/spec/csv_table.h"

#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "stewart/common/number_format.h"

namespace stewart {
namespace {

std::string Location(const std::string& file, int line, int column) {
  return file + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ";
}

struct Field {
  std::string text;
  int column;  // 1-based column of its first non-space character
};

std::vector<Field> SplitLine(const std::string& line) {
  std::vector<Field> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t comma = line.find(',', start);
    const std::size_t end = comma == std::string::npos ? line.size() : comma;
    std::size_t first = start, last = end;
    while (first < last && (line[first] == ' ' || line[first] == '\t')) ++first;
    while (last > first && (line[last - 1] == ' ' || line[last - 1] == '\t')) --last;
    fields.push_back({line.substr(first, last - first), static_cast<int>(first) + 1});
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

}  // namespace

CsvError::CsvError(std::string file, int line, int column, std::string column_name,
                   const std::string& message)
    : UserError(Location(file, line, column) +
                (column_name.empty() ? "" : "column " + column_name + ": ") + message),
      file_(std::move(file)),
      line_(line),
      column_(column),
      column_name_(std::move(column_name)),
      reason_(message) {}

namespace {

/// The header `fields`: for each, its position in `names` (every name once).
std::vector<int> ReadHeader(const std::vector<Field>& fields, const std::vector<std::string>& names,
                            const std::string& file, int line_number) {
  std::vector<int> index_of;
  for (const Field& f : fields) {
    int found = -1;
    for (std::size_t j = 0; j < names.size(); ++j) {
      if (names[j] == f.text) found = static_cast<int>(j);
    }
    if (found < 0) {
      throw CsvError(file, line_number, f.column, "",
                     "unknown column '" + f.text + "' in the header");
    }
    for (int seen : index_of) {
      if (seen == found) {
        throw CsvError(file, line_number, f.column, f.text, "given twice in the header");
      }
    }
    index_of.push_back(found);
  }
  for (std::size_t j = 0; j < names.size(); ++j) {
    bool present = false;
    for (int seen : index_of) present = present || seen == static_cast<int>(j);
    if (!present) {
      throw CsvError(file, line_number, 1, names[j], "missing from the header");
    }
  }
  return index_of;
}

/// A data row: finite numbers, in the order of `names`.
std::vector<double> ReadRow(const std::vector<Field>& fields, const std::vector<int>& index_of,
                            const std::vector<std::string>& names, const std::string& file,
                            int line_number) {
  if (fields.size() != index_of.size()) {
    throw CsvError(file, line_number, 1, "",
                   "expected " + std::to_string(index_of.size()) + " fields, got " +
                       std::to_string(fields.size()));
  }
  std::vector<double> row(names.size());
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const Field& f = fields[i];
    const std::string& name = names[index_of[i]];
    double v = 0;
    const char* first = f.text.data() + (!f.text.empty() && f.text[0] == '+' ? 1 : 0);
    const char* last = f.text.data() + f.text.size();
    const auto res = std::from_chars(first, last, v);
    if (f.text.empty() || res.ec != std::errc() || res.ptr != last) {
      throw CsvError(file, line_number, f.column, name, "expected a number, got '" + f.text + "'");
    }
    if (!std::isfinite(v)) {
      throw CsvError(file, line_number, f.column, name, "must be finite, got " + f.text);
    }
    row[index_of[i]] = v;
  }
  return row;
}

}  // namespace

CsvTable ParseNumericCsv(const std::string& text, const std::string& file,
                         const std::vector<std::string>& names) {
  CsvTable table;
  table.names = names;
  table.content = text;
  std::vector<int> index_of;  // header position → position in `names`
  std::istringstream in(text);
  std::string line;
  int line_number = 0;
  int header_line = 0;  // 0: no header yet
  while (std::getline(in, line)) {
    ++line_number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    const std::vector<Field> fields = SplitLine(line);
    if (header_line == 0) {
      header_line = line_number;
      index_of = ReadHeader(fields, names, file, line_number);
      continue;
    }
    std::vector<double> row = ReadRow(fields, index_of, names, file, line_number);
    if (!table.rows.empty() && !(row[0] > table.rows.back()[0])) {
      int column = 1;
      for (std::size_t i = 0; i < fields.size(); ++i) {
        if (index_of[i] == 0) column = fields[i].column;
      }
      throw CsvError(file, line_number, column, names[0],
                     "must increase strictly from row to row (previous " +
                         FormatNumber(table.rows.back()[0]) + ")");
    }
    table.rows.push_back(std::move(row));
  }
  if (header_line == 0) throw CsvError(file, 1, 1, "", "empty file: expected a header line");
  if (table.rows.size() < 2) {
    throw CsvError(file, header_line, 1, "",
                   "expected at least two data rows, got " + std::to_string(table.rows.size()));
  }
  return table;
}

CsvTable ReadNumericCsv(const std::string& path, const std::vector<std::string>& names) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec)) {
    throw CsvError(path, 0, 0, "", "cannot read: it is a directory");
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw CsvError(path, 0, 0, "", std::string("cannot read: ") + std::strerror(errno));
  // Not a device or a pipe (/dev/zero would never end), and not huge.
  constexpr std::uintmax_t kMaxBytes = std::uintmax_t{1} << 30;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw CsvError(path, 0, 0, "", "cannot read: not a regular file");
  }
  if (std::filesystem::file_size(path, ec) > kMaxBytes) {
    throw CsvError(path, 0, 0, "", "cannot read: larger than 1 GiB");
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw CsvError(path, 0, 0, "", "cannot read: read error");
  return ParseNumericCsv(text.str(), path, names);
}

}  // namespace stewart
