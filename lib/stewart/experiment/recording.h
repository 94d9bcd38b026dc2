// Recordings for `stewart-run estimate` (sim/replay.h): the measurements and
// leg forces of every sample, from a trace-like HDF5 group or a CSV file.
#pragma once

#include <string>
#include <vector>

#include "stewart/sim/replay.h"

namespace stewart {

/// True if `path` starts with HDF5's signature (else it is read as CSV).
bool IsHdf5File(const std::string& path);

/// The groups of the HDF5 file `path` that hold a `t` dataset (its runs).
std::vector<std::string> RecordingGroups(const std::string& path);

/// Reads `t` (N), `y` (N×9) and `u` (N×6) of group `group` of the HDF5 file
/// `path` (a stewart-run trace is one), and the true initial state from `q`
/// and `qdot` (N×6) when the group has both. Throws std::invalid_argument,
/// one line naming the file, group and dataset, for a missing dataset or a
/// group written with output.every > 1, OutputError when the file cannot be
/// read. The shapes are checked by CheckRecording.
Recording ReadHdf5Recording(const std::string& path, const std::string& group);

/// Reads a CSV with a header row naming the columns t, l1..l6, rx, ry, rz,
/// u1..u6, in any order, among others (ignored); the per-run CSV of
/// `stewart-run export` is one (its "y.l1 [m]", "u.u1 [N]", …: a
/// dataset prefix and a unit in brackets are allowed), and its q and qdot
/// columns, when present, give the true initial state. An empty cell or
/// "nan" is NaN. Throws std::invalid_argument, one line naming the file, the
/// line and the column, for a missing column, a row with another number of
/// cells or a cell that is not a number.
Recording ReadCsvRecording(const std::string& path);

}  // namespace stewart
