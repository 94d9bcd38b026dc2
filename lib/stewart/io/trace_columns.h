// Internal to lib/stewart/io/: the datasets of a run's group (the layout of
// hdf5_writer.h) and how each is filled from a Sample (the metrics' units:
// sim/metric_units.h). No HDF5.
#pragma once

#include <string>

#include "stewart/sim/closed_loop.h"

namespace stewart::io_detail {

/// One dataset of a run: its name, width, rank, units and the names of its
/// columns (the `columns` attribute), and how a sample fills its row.
struct ColumnSpec {
  const char* name;
  int width;  // columns; 1 with rank1 → an N dataset
  bool rank1;
  const char* units;    // one unit, or one per column (", "-separated)
  const char* columns;  // one name per column, ", "-separated
  // Optional columns are written only when the run's first sample has them
  // finite (mode_probability: mh-ekf only; bias_hat: with estimator.bias).
  bool optional;
  // Writes the `width` values of `s` to row[0 … width): straight into the
  // chunk buffer, so that no sample grows or allocates a vector.
  void (*fill)(const Sample& s, double* row);
};

/// Every dataset of a run, in the order written (a dataset added later adds
/// a row at the end).
constexpr int kNumColumns = 15;
extern const ColumnSpec kColumns[kNumColumns];

}  // namespace stewart::io_detail
