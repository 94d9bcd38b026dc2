// `stewart-run export FILE.h5 [--run R] --csv DIR`: the traces as CSV, for
// readers without HDF5 (MATLAB, Excel, pandas). Uses only TraceReader.
#pragma once

#include <string>
#include <vector>

namespace stewart {

/// Writes into the folder `dir` (created if missing) one CSV per run of the
/// trace `trace_path` (only `run` when it is not empty), named after the run
/// with '/' replaced by '_' ("sw/3" → "sw_3.csv"): a header naming every
/// column with its unit in ASCII ("t [s]", "q.theta_x [rad]", …; names from
/// each dataset's `columns` attribute, AsciiHeader), then one row per kept
/// sample with every dataset of the run whose first dimension is the sample
/// count, numbers with 17 significant digits (read back bit for bit). Also
/// `summary.csv`: the rows of `/summary` with its units when the file has
/// one, else one row per run in the file's (spec) order with its status and
/// every scalar of its `metrics` group. Returns the paths written. Unless
/// `overwrite`, refuses (OutputError, before writing anything) when one of
/// the files exists. Throws OutputError (io/hdf5_writer.h) when the trace
/// cannot be read or a file cannot be written, UserError for an unknown
/// run.
std::vector<std::string> ExportCsv(const std::string& trace_path, const std::string& run,
                                   const std::string& dir, bool overwrite = false);

}  // namespace stewart
