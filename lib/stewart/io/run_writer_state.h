// Internal to lib/stewart/io/: the state of a RunWriter, shared with its
// TraceFile (which flushes and closes the live runs at Commit and Abort).
#pragma once

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <H5Cpp.h>

#include "stewart/io/chunk_compressor.h"
#include "stewart/io/run_writer.h"
#include "stewart/io/trace_columns.h"
#include "stewart/io/trace_file_impl.h"

namespace stewart {
namespace io_detail {
struct NewObjectTypes;  // hdf5_objects.h
}  // namespace io_detail

struct RunWriter::State {
  struct Column {
    const io_detail::ColumnSpec* spec = nullptr;
    std::vector<double> buffer;             // row-major, the buffered rows × width
                                            // (a chunk reserved)
    std::vector<unsigned char> compressed;  // the buffered rows as one filtered chunk
    std::unique_ptr<H5::DataSet> dataset;
    bool enabled = true;  // false: an optional column this run does not write
  };

  // A run `name` (normalised: `group_path`) of `file` keeping every
  // `every`-th sample.
  State(std::shared_ptr<TraceFile::Impl> file, std::string group_path, std::string name, int every);

  std::shared_ptr<TraceFile::Impl> file;
  std::string group_path;  // normalised, "/a/b"
  std::string name;        // as given to BeginRun
  int every = 1;
  std::unique_ptr<H5::Group> group;
  Column columns[io_detail::kNumColumns];
  hsize_t rows_written = 0;
  hsize_t rows_buffered = 0;
  hsize_t chunk_rows = 0;   // fixed by the first flush (0 until then)
  bool compressed = false;  // the columns' `compressed` hold the buffered rows
  std::unique_ptr<io_detail::ChunkCompressor> compressor;  // created by the first Compress()
  bool finished = false;
  bool closed = false;
  std::string write_error;  // set when writing the rows failed: the run refuses more

  std::string Describe() const;
  // Buffers the row of `s` (no lock: only the run's thread touches buffers).
  void Append(const Sample& s);
  // Fixes the chunk size if needed and compresses the buffered rows into one
  // chunk per column. Needs no lock either.
  void Compress();
  // The members below must be called with Hdf5Mutex() held.
  // Throws OutputError unless samples can still be written.
  void RequireWritable(const std::string& action) const;
  // Writes the attributes of the run's new group: `spec`, `seed`, `version`,
  // `output_every` and the status of a run that has not finished.
  void WriteStartAttributes(const std::string& resolved_yaml, std::uint64_t seed);
  // Writes the buffered rows (creating the datasets on the first call),
  // compressing them first unless Compress() was called. Throws
  // H5::Exception.
  void Flush();
  // Flush(), turning a failure into write_error (recorded in the group's
  // `message` when the file is still healthy) and an OutputError.
  void FlushOrFail();
  // Writes the `metrics` subgroup and the status attributes of a finished run.
  void WriteResults(const Metrics& metrics, const IntegratorCounters& counters,
                    const Status& status);
  // Releases every handle of the run (the file must have been flushed, see
  // trace_file_impl.h). Never throws.
  void Close() noexcept;

 private:
  // Creates the empty extendible dataset of `c`, with its attributes.
  void CreateDataset(Column& c, const io_detail::NewObjectTypes& types);
};

}  // namespace stewart
