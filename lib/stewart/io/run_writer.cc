#include "stewart/io/run_writer.h"

#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <utility>

#include "stewart/common/number_format.h"
#include "stewart/io/hdf5_objects.h"
#include "stewart/io/message_text.h"
#include "stewart/io/run_writer_state.h"
#include "stewart/sim/metric_units.h"

namespace stewart {

using namespace io_detail;

// ---------------------------------------------------------------------------
// RunWriter::State.

RunWriter::State::State(std::shared_ptr<TraceFile::Impl> file_in, std::string group_path_in,
                        std::string name_in, int every_in)
    : file(std::move(file_in)),
      group_path(std::move(group_path_in)),
      name(std::move(name_in)),
      every(every_in) {
  for (int i = 0; i < kNumColumns; ++i) {
    columns[i].spec = &kColumns[i];
    // Reserved, not sized: only the rows a run writes are touched (a short
    // run's pages of a chunk's buffer are never faulted in or zeroed).
    columns[i].buffer.reserve(kTraceChunks.chunk_rows *
                              static_cast<std::size_t>(kColumns[i].width));
  }
}

std::string RunWriter::State::Describe() const {
  return "run " + Quote(name) + " of " + file->Describe();
}

void RunWriter::State::RequireWritable(const std::string& action) const {
  if (closed) {
    throw OutputError("cannot " + action + ": " + Describe() +
                      " is closed (the file was committed or aborted)");
  }
  if (!write_error.empty()) throw OutputError("cannot " + action + ": " + write_error);
  file->RequireWritable(action + " for run " + Quote(name));
}

void RunWriter::State::WriteStartAttributes(const std::string& resolved_yaml, std::uint64_t seed) {
  H5::Group& g = *group;
  SetStringAttribute(g, "spec", resolved_yaml);
  SetScalarAttribute<std::uint64_t>(g, "seed", H5::PredType::STD_U64LE, H5::PredType::NATIVE_UINT64,
                                    seed);
  SetStringAttribute(g, "version", file->version);
  SetScalarAttribute<std::int64_t>(g, "output_every", H5::PredType::STD_I64LE,
                                   H5::PredType::NATIVE_INT64, every);
  SetStringAttribute(g, "status", "failed");
  SetStringAttribute(g, "message", "incomplete: the run did not finish");
  SetStringAttribute(g, "status_quantity", "incomplete");
  SetScalarAttribute<double>(g, "status_time", H5::PredType::IEEE_F64LE,
                             H5::PredType::NATIVE_DOUBLE, 0.0);
}

void RunWriter::State::Append(const Sample& s) {
  if (rows_buffered >= kTraceChunks.chunk_rows) {  // OnSample flushes at a chunk's rows
    throw std::logic_error("RunWriter: a chunk's rows buffered and not flushed for " + Describe());
  }
  const bool first = rows_written == 0 && rows_buffered == 0;
  for (Column& c : columns) {
    if (!c.enabled) continue;
    const std::size_t width = static_cast<std::size_t>(c.spec->width);
    c.buffer.resize(c.buffer.size() + width);  // within the reserved chunk
    double* row = c.buffer.data() + static_cast<std::size_t>(rows_buffered) * width;
    c.spec->fill(s, row);
    if (first && c.spec->optional &&
        !std::all_of(row, row + width, [](double v) { return std::isfinite(v); })) {
      c.enabled = false;  // not this run's: never written
      c.buffer.clear();
      c.buffer.shrink_to_fit();
    }
  }
  ++rows_buffered;
}

void RunWriter::State::Compress() {
  if (compressed || rows_buffered == 0) return;
  // Chunks of kTraceChunks.chunk_rows rows, fewer when the whole run is
  // shorter. Every flush but the last writes exactly one whole chunk
  // (OnSample flushes at a chunk's rows), so each flush starts on a chunk
  // boundary; the last chunk is padded with zeros past the dataset's extent,
  // where HDF5 would put its fill value (0), unreadable either way.
  if (chunk_rows == 0) chunk_rows = std::min<hsize_t>(kTraceChunks.chunk_rows, rows_buffered);
  if (!compressor) compressor = std::make_unique<ChunkCompressor>(kTraceChunks);
  for (Column& c : columns) {
    if (!c.enabled) continue;
    const std::size_t width = static_cast<std::size_t>(c.spec->width);
    const std::size_t values = static_cast<std::size_t>(chunk_rows) * width;
    const std::size_t filled =
        static_cast<std::size_t>(std::min(rows_buffered, chunk_rows)) * width;
    c.buffer.resize(values);  // the padding past the buffered rows: zeros
    compressor->Compress(c.buffer.data(), values, filled, &c.compressed);
  }
  compressed = true;
}

void RunWriter::State::CreateDataset(Column& c, const NewObjectTypes& types) {
  const hsize_t width = static_cast<hsize_t>(c.spec->width);
  const int rank = c.spec->rank1 ? 1 : 2;
  const hsize_t dims[2] = {0, width};
  const hsize_t max_dims[2] = {H5S_UNLIMITED, width};
  const hsize_t chunk[2] = {std::max<hsize_t>(1, chunk_rows), width};
  H5::DataSpace space(rank, dims, max_dims);
  H5::DSetCreatPropList dcpl;
  dcpl.setChunk(rank, chunk);
  // The filters HDF5 reads the chunks back with (ChunkCompressor applied them).
  if (kTraceChunks.shuffle) dcpl.setShuffle();
  dcpl.setDeflate(kTraceChunks.deflate_level);
  c.dataset = std::make_unique<H5::DataSet>(
      CreateDataSet(*group, c.spec->name, H5::PredType::IEEE_F64LE, space, dcpl.getId()));
  AddStringAttribute(*c.dataset, "units", c.spec->units, types);
  if (!c.spec->rank1 && c.spec->columns != nullptr) {
    AddStringAttribute(*c.dataset, "columns", c.spec->columns, types);
  }
}

void RunWriter::State::Flush() {
  if (columns[0].dataset && rows_buffered == 0) return;
  Compress();
  std::optional<NewObjectTypes> types;  // made when datasets are to be created (the first flush)
  for (const Column& c : columns) {
    if (c.enabled && !c.dataset && !types) types.emplace();
  }
  for (Column& c : columns) {
    if (!c.enabled) continue;
    if (!c.dataset) CreateDataset(c, *types);
    if (rows_buffered == 0) continue;
    const hsize_t new_dims[2] = {rows_written + rows_buffered, static_cast<hsize_t>(c.spec->width)};
    c.dataset->extend(new_dims);
    const hsize_t offset[2] = {rows_written, 0};
    if (H5Dwrite_chunk(c.dataset->getId(), H5P_DEFAULT, /*filters: all applied*/ 0, offset,
                       c.compressed.size(), c.compressed.data()) < 0) {
      throw H5::DataSetIException("H5Dwrite_chunk",
                                  "cannot write a chunk of " + std::string(c.spec->name));
    }
  }
  for (Column& c : columns) c.buffer.clear();  // keeps the reserved chunk
  rows_written += rows_buffered;
  rows_buffered = 0;
  compressed = false;
}

void RunWriter::State::FlushOrFail() {
  try {
    Flush();
  } catch (const H5::Exception& e) {
    write_error = "cannot write the samples of " + Describe() + ": " + Hdf5Error(e.getDetailMsg());
    if (file->CheckHealth()) {
      try {
        SetStringAttribute(*group, "message", write_error);
      } catch (const H5::Exception&) {
        // The status stays "failed" with its "incomplete" message.
      }
    }
    throw OutputError(write_error);
  }
}

void RunWriter::State::WriteResults(const Metrics& metrics, const IntegratorCounters& counters,
                                    const Status& status) {
  H5::Group& g = *group;
  CreateTrackedGroup(g, "metrics");
  const H5::Group metrics_group = g.openGroup("metrics");
  const NewObjectTypes types;
  for (const auto& [metric, value] : metrics.Named()) {
    WriteScalarAt(metrics_group, metric, H5::PredType::IEEE_F64LE, H5::PredType::NATIVE_DOUBLE,
                  &value, MetricUnit(metric), types);
  }
  for (const auto& [counter, value] : counters.Named()) {
    const std::int64_t v = value;
    WriteScalarAt(metrics_group, counter, H5::PredType::STD_I64LE, H5::PredType::NATIVE_INT64, &v,
                  kCounterUnit, types);
  }
  std::string message = status.message;
  if (!status.ok() && message.empty()) {
    message = std::string(StopReasonName(status.reason)) +
              " failed at t = " + FormatNumber(status.time, 6) + " s";
  }
  SetStringAttribute(g, "status", status.ok() ? "ok" : "failed");
  SetStringAttribute(g, "message", status.ok() ? "" : message);
  SetStringAttribute(g, "status_quantity", std::string(StopReasonName(status.reason)));
  SetScalarAttribute<double>(g, "status_time", H5::PredType::IEEE_F64LE,
                             H5::PredType::NATIVE_DOUBLE, status.time);
}

void RunWriter::State::Close() noexcept {
  for (Column& c : columns) {
    CloseQuietly(c.dataset);
    c.buffer.clear();
    c.buffer.shrink_to_fit();
  }
  CloseQuietly(group);
  closed = true;
}

// ---------------------------------------------------------------------------
// RunWriter.

RunWriter::RunWriter(std::shared_ptr<State> state) : state_(std::move(state)) {}

RunWriter::~RunWriter() {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  SilenceHdf5();
  if (state_->closed) return;
  if (state_->write_error.empty() && state_->file->broken.empty()) {
    try {
      state_->Flush();  // best effort: the status says "incomplete" anyway
    } catch (const H5::Exception&) {
      H5Eclear2(H5E_DEFAULT);
    }
  }
  state_->file->CheckHealth();  // the flush before any close
  state_->Close();
}

void RunWriter::OnSample(const Sample& s) {
  if (s.index % state_->every != 0) return;
  State& state = *state_;
  if (state.finished) {
    throw std::logic_error("RunWriter::OnSample after Finish for " + state.Describe());
  }
  // Rows are buffered and compressed without the HDF5 mutex (the buffers are
  // this run's alone); the lock is taken once per chunk, to write it, or
  // when the file may no longer take samples, to say why.
  if (state.closed || !state.write_error.empty() || !state.file->accepting.load()) {
    GuardedWrite(*state.file, "cannot write samples of " + state.Describe(),
                 [&] { state.RequireWritable("write samples"); });
  }
  state.Append(s);
  if (state.rows_buffered < kTraceChunks.chunk_rows) return;
  state.Compress();
  GuardedWrite(*state.file, "cannot write samples of " + state.Describe(), [&] {
    state.RequireWritable("write samples");
    state.FlushOrFail();
  });
}

void RunWriter::Finish(const Metrics& metrics, const IntegratorCounters& counters,
                       const Status& status) {
  if (state_->finished) {
    throw std::logic_error("RunWriter::Finish called twice for " + state_->Describe());
  }
  // The last rows are compressed before the lock is taken (see OnSample).
  if (!state_->closed && state_->write_error.empty()) state_->Compress();
  GuardedWrite(*state_->file, "cannot finish " + state_->Describe(), [&] {
    state_->RequireWritable("finish");
    state_->FlushOrFail();
    state_->WriteResults(metrics, counters, status);
  });
  // The flush before closing the run's handles (see trace_file_impl.h).
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  const bool healthy = state_->file->CheckHealth();
  state_->finished = true;
  state_->Close();
  if (!healthy) {
    throw OutputError("cannot finish " + state_->Describe() + ": " + state_->file->broken);
  }
}

void RunWriter::OmitDataset(const std::string& name) {
  State& st = *state_;
  if (st.rows_written + st.rows_buffered > 0) {
    throw std::logic_error("RunWriter::OmitDataset after the first sample of " + st.Describe());
  }
  for (auto& c : st.columns) {
    if (name != c.spec->name) continue;
    c.enabled = false;
    c.buffer.clear();
    c.buffer.shrink_to_fit();
    return;
  }
  throw std::logic_error("RunWriter::OmitDataset: no dataset " + Quote(name));
}

long RunWriter::rows() const {
  std::lock_guard<std::mutex> lock(Hdf5Mutex());
  return static_cast<long>(state_->rows_written + state_->rows_buffered);
}

const std::string& RunWriter::group() const { return state_->name; }

}  // namespace stewart
