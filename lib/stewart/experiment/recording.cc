#include "stewart/experiment/recording.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <stdexcept>

#include "stewart/common/user_error.h"
#include "stewart/io/message_text.h"
#include "stewart/io/trace_reader.h"

namespace stewart {
namespace {

constexpr const char* kYNames[9] = {"l1", "l2", "l3", "l4", "l5", "l6", "rx", "ry", "rz"};
constexpr const char* kUNames[6] = {"u1", "u2", "u3", "u4", "u5", "u6"};
// The export's ASCII names of q's and qdot's columns (ascii_header.h).
constexpr const char* kQNames[6] = {"q.x", "q.y", "q.z", "q.theta_x", "q.theta_y", "q.theta_z"};
constexpr const char* kQdotNames[6] = {"qdot.xdot",    "qdot.ydot",    "qdot.zdot",
                                       "qdot.omega_x", "qdot.omega_y", "qdot.omega_z"};

std::string Trim(const std::string& s) {
  const std::size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  return s.substr(a, s.find_last_not_of(" \t\r") - a + 1);
}

std::vector<std::string> Cells(const std::string& line) {
  std::vector<std::string> cells;
  std::stringstream in(line);
  std::string cell;
  while (std::getline(in, cell, ',')) cells.push_back(Trim(cell));
  if (!line.empty() && line.back() == ',') cells.push_back("");
  return cells;
}

// "y.l1 [m]" -> "y.l1"; the bare names and the export's dataset-prefixed ones.
std::string ColumnName(const std::string& header) {
  return Trim(header.substr(0, header.find('[')));
}

}  // namespace

bool IsHdf5File(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[8] = {};
  in.read(magic, sizeof magic);
  return in.gcount() == 8 && std::string(magic, 8) == std::string("\x89HDF\r\n\x1a\n", 8);
}

std::vector<std::string> RecordingGroups(const std::string& path) {
  return TraceReader(path).ListRuns();
}

Recording ReadHdf5Recording(const std::string& path, const std::string& group) {
  const TraceReader reader(path);
  Recording rec;
  rec.source = Quote(path) + " group " + Quote(group);
  for (const char* name : {"t", "y", "u"}) {
    if (!reader.IsDataset(group + "/" + name)) {
      throw UserError(rec.source + ": no dataset " + Quote(name) +
                      " (a recording needs t, y (N×9) and u (N×6))");
    }
  }
  if (reader.HasAttribute(group, "output_every")) {
    const double every = reader.ReadNumberAttribute(group, "output_every");
    if (every > 1) {
      const std::string n = std::to_string(static_cast<long>(every));
      throw UserError(rec.source + ": written with output.every = " + n +
                      ", which keeps one sample in " + n +
                      "; a replay needs every sample (output.every: 1)");
    }
  }
  const Eigen::MatrixXd t = reader.ReadDataset(group + "/t");
  if (t.cols() != 1) {
    throw UserError(rec.source + ": t: " + std::to_string(t.rows()) + "×" +
                    std::to_string(t.cols()) + " values, expected N");
  }
  rec.t = t.col(0);
  rec.y = reader.ReadDataset(group + "/y");
  rec.u = reader.ReadDataset(group + "/u");
  if (reader.IsDataset(group + "/q") && reader.IsDataset(group + "/qdot")) {
    const Eigen::MatrixXd q = reader.ReadDataset(group + "/q");
    const Eigen::MatrixXd qdot = reader.ReadDataset(group + "/qdot");
    if (q.rows() > 0 && q.cols() == 6 && qdot.rows() > 0 && qdot.cols() == 6) {
      Vector12d chi0;
      chi0 << q.row(0).transpose(), qdot.row(0).transpose();
      rec.initial_truth = chi0;
    }
  }
  return rec;
}

Recording ReadCsvRecording(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw UserError(Quote(path) + ": cannot open the recording");
  Recording rec;
  rec.source = Quote(path);
  rec.csv_columns = true;
  std::string line;
  if (!std::getline(in, line)) throw UserError(rec.source + ": empty file");
  const std::vector<std::string> header = Cells(line);
  std::map<std::string, std::size_t> index;
  for (std::size_t i = 0; i < header.size(); ++i) {
    std::string name = ColumnName(header[i]);
    index.emplace(name, i);
    // The export's y.l1 … and u.u1 … are l1 … and u1 ….
    if (name.rfind("y.", 0) == 0 || name.rfind("u.", 0) == 0) index.emplace(name.substr(2), i);
  }
  auto column = [&](const std::string& name, bool required) -> long {
    const auto it = index.find(name);
    if (it != index.end()) return static_cast<long>(it->second);
    if (!required) return -1;
    throw UserError(rec.source + ": no column " + Quote(name) +
                    " (a CSV recording needs t,l1,l2,l3,l4,l5,l6,rx,ry,rz,u1,u2,u3,"
                    "u4,u5,u6)");
  };
  std::vector<long> wanted{column("t", true)};
  for (const char* n : kYNames) wanted.push_back(column(n, true));
  for (const char* n : kUNames) wanted.push_back(column(n, true));
  bool truth = true;
  for (const char* n : kQNames) truth = truth && column(n, false) >= 0;
  for (const char* n : kQdotNames) truth = truth && column(n, false) >= 0;
  if (truth) {
    for (const char* n : kQNames) wanted.push_back(column(n, false));
    for (const char* n : kQdotNames) wanted.push_back(column(n, false));
  }
  std::vector<std::vector<double>> rows;
  for (long number = 2; std::getline(in, line); ++number) {
    if (Trim(line).empty()) continue;
    const std::vector<std::string> cells = Cells(line);
    if (cells.size() != header.size()) {
      throw UserError(rec.source + " line " + std::to_string(number) + ": " +
                      std::to_string(cells.size()) + " cells, expected " +
                      std::to_string(header.size()) + " (as the header)");
    }
    std::vector<double> row;
    for (long c : wanted) {
      const std::string& cell = cells[static_cast<std::size_t>(c)];
      if (cell.empty() || cell == "nan" || cell == "NaN") {
        row.push_back(std::numeric_limits<double>::quiet_NaN());
        continue;
      }
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(cell.c_str(), &end);
      if (end != cell.c_str() + cell.size() || errno == ERANGE) {
        throw UserError(rec.source + " line " + std::to_string(number) + ", column " +
                        Quote(ColumnName(header[static_cast<std::size_t>(c)])) + ": " +
                        Quote(cell) + " is not a number");
      }
      row.push_back(v);
    }
    rows.push_back(std::move(row));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(rows.size());
  rec.t.resize(n);
  rec.y.resize(n, 9);
  rec.u.resize(n, 6);
  for (Eigen::Index k = 0; k < n; ++k) {
    const std::vector<double>& r = rows[static_cast<std::size_t>(k)];
    rec.t[k] = r[0];
    for (int j = 0; j < 9; ++j) rec.y(k, j) = r[1 + j];
    for (int j = 0; j < 6; ++j) rec.u(k, j) = r[10 + j];
  }
  if (truth && n > 0) {
    Vector12d chi0;
    for (int j = 0; j < 12; ++j) chi0(j) = rows[0][16 + static_cast<std::size_t>(j)];
    rec.initial_truth = chi0;
  }
  return rec;
}

}  // namespace stewart
