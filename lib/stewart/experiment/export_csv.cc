#include "stewart/experiment/export_csv.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "stewart/common/number_format.h"
#include "stewart/experiment/ascii_header.h"
#include "stewart/io/hdf5_writer.h"

namespace stewart {
namespace {

// "a, b, c" → {"a", "b", "c"}.
std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> items;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find(", ", start);
    if (end == std::string::npos) end = text.size();
    items.push_back(text.substr(start, end - start));
    start = end + 2;
  }
  return items;
}

// A CSV cell: quoted when it holds a comma, a quote or a newline.
std::string Cell(const std::string& text) {
  if (text.find_first_of(",\"\n") == std::string::npos) return text;
  std::string quoted = "\"";
  for (char c : text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
  return quoted + "\"";
}

class CsvFile {
 public:
  explicit CsvFile(const std::string& path) : path_(path), out_(path) {
    if (!out_) throw OutputError("cannot write '" + path + "'");
  }
  void Row(const std::vector<std::string>& cells) {
    for (std::size_t i = 0; i < cells.size(); ++i) out_ << (i ? "," : "") << Cell(cells[i]);
    out_ << "\n";
  }
  void Close() {
    out_.close();
    if (!out_) throw OutputError("cannot write '" + path_ + "'");
  }

 private:
  std::string path_;
  std::ofstream out_;
};

void ExportRun(const TraceReader& reader, const std::string& run, const std::string& path) {
  const long rows = static_cast<long>(reader.ReadShape(run + "/t").at(0));
  const std::vector<std::string> names = reader.ListChildren(run, /*creation_order=*/true);
  std::vector<std::string> header;
  std::vector<Eigen::MatrixXd> data;
  for (const std::string& name : names) {
    const std::string object = run + "/" + name;
    if (!reader.IsDataset(object)) continue;
    const std::vector<std::uint64_t> shape = reader.ReadShape(object);
    if (shape.empty() || shape.size() > 2 || static_cast<long>(shape[0]) != rows) continue;
    data.push_back(reader.ReadDataset(object));
    const long width = static_cast<long>(data.back().cols());
    std::vector<std::string> units = SplitList(reader.ReadUnits(object));
    std::vector<std::string> columns;
    if (reader.HasAttribute(object, "columns")) {
      columns = SplitList(reader.ReadStringAttribute(object, "columns"));
    }
    for (long c = 0; c < width; ++c) {
      const std::string unit = static_cast<long>(units.size()) == width ? units[c] : units[0];
      std::string column = name;
      if (shape.size() == 2) {
        column +=
            "." + (static_cast<long>(columns.size()) == width ? columns[c] : std::to_string(c));
      }
      header.push_back(CsvHeaderCell(column, unit, /*numeric=*/true));
    }
  }
  CsvFile csv(path);
  csv.Row(header);
  for (long r = 0; r < rows; ++r) {
    std::vector<std::string> cells;
    for (const Eigen::MatrixXd& m : data) {
      for (Eigen::Index c = 0; c < m.cols(); ++c) cells.push_back(FormatNumber(m(r, c)));
    }
    csv.Row(cells);
  }
  csv.Close();
}

void ExportSummary(const TraceReader& reader, const std::vector<std::string>& runs,
                   const std::string& path) {
  CsvFile csv(path);
  if (reader.Exists("summary")) {
    const SummaryTable t = reader.ReadSummary();
    std::vector<std::string> header;
    for (std::size_t c = 0; c < t.order.size(); ++c) {
      const std::string& name = t.order[c];
      const bool text = std::find(t.string_columns.begin(), t.string_columns.end(), name) !=
                        t.string_columns.end();
      header.push_back(CsvHeaderCell(name, t.units.empty() ? "" : t.units[c], !text));
    }
    csv.Row(header);
    for (std::size_t r = 0; r < t.rows(); ++r) {
      std::vector<std::string> cells;
      for (const std::string& name : t.order) {
        auto at = [&](const std::vector<std::string>& cols) {
          return static_cast<std::size_t>(std::find(cols.begin(), cols.end(), name) - cols.begin());
        };
        if (std::size_t i = at(t.string_columns); i < t.string_columns.size()) {
          cells.push_back(t.strings[r][i]);
        } else if (std::size_t j = at(t.integer_columns); j < t.integer_columns.size()) {
          cells.push_back(std::to_string(t.integers[r][j]));
        } else {
          cells.push_back(FormatNumber(t.numbers[r][at(t.number_columns)]));
        }
      }
      csv.Row(cells);
    }
  } else {
    std::vector<std::string> metrics;
    if (!runs.empty()) metrics = reader.ListChildren(runs.front() + "/metrics", true);
    std::vector<std::string> header = {CsvHeaderCell("run", "", false),
                                       CsvHeaderCell("status", "", false)};
    for (const std::string& m : metrics) {
      header.push_back(CsvHeaderCell(m, reader.ReadUnits(runs.front() + "/metrics/" + m), true));
    }
    csv.Row(header);
    for (const std::string& run : runs) {
      std::vector<std::string> cells = {run, reader.ReadStringAttribute(run, "status")};
      for (const std::string& m : metrics) {
        const std::string object = run + "/metrics/" + m;
        if (!reader.Exists(object)) {
          cells.push_back("");
          continue;
        }
        const double v = reader.ReadScalar(object);
        cells.push_back(FormatNumber(v));  // integers print as integers ("7")
      }
      csv.Row(cells);
    }
  }
  csv.Close();
}

// The runs under `group` (groups holding a `t` dataset), depth first in
// creation order: the spec's order for a file stewart-run wrote (a sweep's
// points 0, 1, 2, …, 10, not 0, 1, 10, 2).
void ListRunsInCreationOrder(const TraceReader& reader, const std::string& group,
                             std::vector<std::string>* runs) {
  for (const std::string& name : reader.ListChildren(group.empty() ? "/" : group, true)) {
    const std::string child = group.empty() ? name : group + "/" + name;
    if (reader.IsDataset(child)) continue;
    if (reader.IsDataset(child + "/t")) runs->push_back(child);
    ListRunsInCreationOrder(reader, child, runs);
  }
}

}  // namespace

std::vector<std::string> ExportCsv(const std::string& trace_path, const std::string& run,
                                   const std::string& dir, bool overwrite) {
  const TraceReader reader(trace_path);
  std::vector<std::string> runs;
  ListRunsInCreationOrder(reader, "", &runs);
  if (!run.empty()) {
    if (std::find(runs.begin(), runs.end(), run) == runs.end()) {
      std::string known;
      for (const std::string& r : runs) known += (known.empty() ? "'" : ", '") + r + "'";
      throw UserError("--run: no run '" + run + "' in '" + trace_path + "' (runs: " + known + ")");
    }
    runs = {run};
  }
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (!std::filesystem::is_directory(dir)) {
    throw OutputError("cannot create the folder '" + dir + "'" +
                      (ec ? " (" + ec.message() + ")" : ""));
  }
  std::vector<std::string> written;
  for (const std::string& r : runs) {
    std::string file = r;
    std::replace(file.begin(), file.end(), '/', '_');
    written.push_back(dir + "/" + file + ".csv");
  }
  written.push_back(dir + "/summary.csv");
  if (!overwrite) {  // every file checked before any is written
    std::vector<std::string> existing;
    for (const std::string& path : written) {
      if (std::filesystem::exists(path, ec)) existing.push_back(path);
    }
    if (!existing.empty()) {
      throw OutputError("'" + existing.front() + "' already exists" +
                        (existing.size() > 1 ? " (and " + std::to_string(existing.size() - 1) +
                                                   " more of the files to write)"
                                             : "") +
                        "; not replacing CSV files without --force");
    }
  }
  for (std::size_t i = 0; i < runs.size(); ++i) ExportRun(reader, runs[i], written[i]);
  ExportSummary(reader, runs, written.back());
  return written;
}

}  // namespace stewart
