// The sink that streams one run's samples into its group of a trace file
// (TraceFile::BeginRun makes it; the layout is in hdf5_writer.h).
#pragma once

#include <memory>
#include <string>

#include "stewart/common/status.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/cvode_plant.h"
#include "stewart/sim/metrics.h"

namespace stewart {

class TraceFile;

/// Streams the samples of one run into its group (see TraceFile::BeginRun).
/// Destroying a writer without Finish() flushes its buffered rows (errors
/// ignored) and leaves the status "failed"/"incomplete".
class RunWriter : public SampleSink {
 public:
  ~RunWriter() override;
  RunWriter(const RunWriter&) = delete;
  RunWriter& operator=(const RunWriter&) = delete;

  /// Keeps `s` if s.index % every == 0. Throws OutputError if writing fails
  /// (then the run refuses further samples, and its `message` says why when
  /// the file is still writable) or the file is closed, std::logic_error
  /// after Finish().
  void OnSample(const Sample& s) override;

  /// Writes no dataset `name` (one of io/trace_columns.h's) for this run:
  /// a trace without the plant's datasets (`stewart-run estimate`). Throws
  /// std::logic_error for an unknown name or once a sample was kept.
  void OmitDataset(const std::string& name);

  /// Flushes the buffered rows and writes the `metrics` subgroup (metrics and
  /// integrator counters), `status`, `message`, `status_quantity` and
  /// `status_time`. A failed status with an empty message gets the message
  /// "<quantity> failed at t = <time> s". Throws OutputError, or
  /// std::logic_error when called twice.
  void Finish(const Metrics& metrics, const IntegratorCounters& counters, const Status& status);

  /// Samples kept so far (written or buffered).
  long rows() const;
  /// The run's group path, as given to BeginRun.
  const std::string& group() const;

  struct State;  // run_writer_state.h

 private:
  friend class TraceFile;
  explicit RunWriter(std::shared_ptr<State> state);
  std::shared_ptr<State> state_;
};

}  // namespace stewart
