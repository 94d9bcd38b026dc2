// Shared by the module's files: an experiment as Python holds it, and one
// run simulated into arrays.
#pragma once

#include <memory>
#include <string>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include "stewart/experiment/spec.h"
#include "trace_arrays.h"

namespace stewart::python {

/// stewart.Experiment: a loaded spec, shared by the objects made from it.
struct Experiment {
  std::shared_ptr<const ExperimentSpec> spec;
  /// The run or sweep point `name`; throws KeyError naming the ones there are.
  const RunSpec& Find(const std::string& name) const;
};

/// The empty result of `run`, its trace's rows reserved. Made on the
/// calling thread (whose allocator arena gets back the memory Python frees
/// later and hands it out again to the next call), not on a worker's.
std::unique_ptr<RunData> NewRunData(const RunSpec& run);

/// Runs `run` to its end into `data` (from NewRunData(run)) as the CLI does
/// (its samples every output_every, its metrics); no GIL needed.
void Simulate(const RunSpec& run, RunData* data);

/// A NumPy array's shape as NumPy prints it: "(3,)", "(2, 6)".
std::string Shape(const pybind11::array& a);

/// Defines stewart._stewart.ClosedLoop (closed_loop_binding.cc).
void BindClosedLoop(pybind11::module_& m);

}  // namespace stewart::python
