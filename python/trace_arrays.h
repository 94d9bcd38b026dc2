// The datasets of a run's trace group (io/trace_columns.h, the layout of
// doc/trace-layout.md), gathered in memory instead of written to HDF5, and
// handed to Python as NumPy arrays: the same rows and values as the CLI's
// file, bit for bit.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include <pybind11/pybind11.h>

#include "stewart/common/status.h"
#include "stewart/io/trace_columns.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/metrics.h"

namespace stewart::python {

/// Keeps the samples whose index is a multiple of `every` (output.every), as
/// RunWriter does: every dataset of kColumns, the optional ones only when
/// the first kept sample has them finite; with `filter_only`, only the
/// datasets of a replayed filter (t, x_hat, P_diag, y, u, nis and the
/// optional mode_probability, bias_hat).
class TraceArrays : public SampleSink {
 public:
  explicit TraceArrays(int every = 1, bool filter_only = false);
  /// Reserves the rows of a run of `samples` samples, so that the columns
  /// are allocated once (no reallocation, no copy, each page faulted in
  /// once) rather than grown sample by sample.
  void Reserve(long samples);
  void OnSample(const Sample& s) override;
  long rows() const { return rows_; }
  /// name -> ndarray (N or N×width, float64); the buffers move into the
  /// arrays. Needs the GIL.
  pybind11::dict TakeArrays();

 private:
  struct Column {
    const io_detail::ColumnSpec* spec;
    bool enabled = true;
    std::vector<double> values;
  };
  int every_;
  long rows_ = 0;
  std::vector<Column> columns_;
};

/// Forwards each sample to two sinks.
class TeeSink : public SampleSink {
 public:
  TeeSink(SampleSink* a, SampleSink* b) : a_(a), b_(b) {}
  void OnSample(const Sample& s) override {
    a_->OnSample(s);
    b_->OnSample(s);
  }

 private:
  SampleSink* a_;
  SampleSink* b_;
};

/// A finished run as C++ values, made without the GIL.
struct RunData {
  TraceArrays trace;
  std::vector<std::pair<std::string, double>> metrics;
  std::vector<std::pair<std::string, long>> counters;
  Status status;
  long samples = 0;
  explicit RunData(TraceArrays t) : trace(std::move(t)) {}
};

/// The trace group's `status` ("ok"/"failed") and `message` attributes of
/// `status`, as RunWriter::Finish writes them.
std::string StatusText(const Status& status);
std::string StatusMessage(const Status& status);

/// The Python stewart.Result of `data`: datasets, metrics (the metrics and
/// the integrator counters, as the trace's `metrics` group), status,
/// message, status_quantity, status_time. Needs the GIL.
pybind11::object MakeResult(RunData& data);

}  // namespace stewart::python
