// The HDF5 trace file of an experiment (doc/trace-layout.md):
// TraceFile writes it (trace_file.h), RunWriter streams a run into it
// (run_writer.h), TraceReader reads it back (trace_reader.h). HDF5 and zlib
// stay behind pImpls: only the .cc files and the internal headers of
// lib/stewart/io/ include them, so users of these headers depend on Eigen and
// the sim headers alone.
//
// Layout written here (a contract: scripts and plots depend on these names):
//   /                 attributes `version`, `spec_name` (the runner adds
//                     `spec_hash` and, in a shard, the shard marks: see
//                     experiment/runner.h)
//   /<run>            one group per run ('/' in a run name nests groups);
//                     attributes `spec` (resolved YAML), `seed` (uint64),
//                     `version`, `status` ("ok" | "failed"), `message`,
//                     and also `output_every` (int64), `status_quantity`
//                     (string), `status_time` (float64, s). A run stopped
//                     by a numerical failure keeps its samples up to the
//                     failure, with status "failed".
//     t (N), q, qdot (N×6), x_hat, P_diag (N×18), y (N×9), u, u_ff (N×6),
//     f, r (N×3), nis (N), q_ref (N×6), nees (N): float64, chunked,
//     shuffled and deflated (chunk_compressor.h: kTraceChunks), rows = kept
//     samples, each with a string attribute `units` and, the N×k ones,
//     `columns` (one name per column, ", "-separated; trace_columns.cc).
//     Every group tracks and indexes the creation order of its links (runs
//     and datasets are listed in the order written: spec order).
//     mode_probability (N×2, mh-ekf runs only): the hypothesis
//     probabilities, columns "no_force, force".
//     metrics/        one scalar float64 dataset per Metrics::Named() entry
//                     and one scalar int64 dataset per integrator counter,
//                     each with `units`.
//   /summary          optional compound table, one row per sweep point
//                     (string, float64 and int64 columns: SummaryTable).
//
// Write failures (a full disk, an I/O error) throw OutputError and never
// crash or print. A failure that leaves the file unable to flush makes it
// "broken": its temporary is removed at once, every later write and Commit()
// throw OutputError naming the first failure, and only Abort() (or the
// destructor) remains. (This also works around HDF5 1.10 crashing at exit
// after a close whose flush failed: see trace_file_impl.h.)
//
// Thread-safety: HDF5's C++ API is not thread-safe (and a C library built
// without thread safety would not be either), so every HDF5 call made
// through these headers (TraceFile, RunWriter, TraceReader, in any number of
// objects) is serialised by one process-wide mutex; the C library's error
// handling, per thread when it is built thread-safe, is silenced on every
// thread that calls it. Each object may therefore be used from any thread, and
// several RunWriters of one TraceFile may be fed concurrently, each by one
// thread (the run it records: a RunWriter's OnSample/Finish/destructor must
// not race with each other). Commit() and Abort() close every live
// RunWriter: call them once the runs' threads are done with their writers.
#pragma once

#include "stewart/io/output_error.h"
#include "stewart/io/run_writer.h"
#include "stewart/io/summary_table.h"
#include "stewart/io/trace_file.h"
#include "stewart/io/trace_reader.h"
