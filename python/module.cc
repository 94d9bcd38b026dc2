// The Python module stewart._stewart (doc/python.md): experiments loaded from
// YAML, runs and sweep points simulated into NumPy arrays (the GIL released),
// the filter replayed on recordings. The closed loop with a Python
// controller is in closed_loop_binding.cc; stewart/__init__.py wraps both.
#include <algorithm>
#include <atomic>
#include <exception>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "experiment.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/replay.h"
#include "trace_arrays.h"

namespace py = pybind11;

namespace stewart::python {

const RunSpec& Experiment::Find(const std::string& name) const {
  for (const RunSpec& run : spec->runs) {
    if (run.name == name) return run;
  }
  std::string names;
  for (const RunSpec& run : spec->runs) names += (names.empty() ? "" : ", ") + run.name;
  throw py::key_error("no run or sweep point '" + name + "' in " + spec->source + " (it has " +
                      names + ")");
}

std::string Shape(const py::array& a) {
  std::string s = "(";
  for (py::ssize_t i = 0; i < a.ndim(); ++i) {
    s += std::to_string(a.shape(i)) + (a.ndim() == 1 || i + 1 < a.ndim() ? "," : "");
    if (i + 1 < a.ndim()) s += " ";
  }
  return s + ")";
}

std::unique_ptr<RunData> NewRunData(const RunSpec& run) {
  auto data = std::make_unique<RunData>(TraceArrays(run.output_every));
  data->trace.Reserve(CountSamples(run.config));
  return data;
}

void Simulate(const RunSpec& run, RunData* data) {
  const PlatformModel model(run.config.platform);
  MetricsAccumulator metrics(model.home(), run.config.steady_from);
  TeeSink sink(&data->trace, &metrics);
  const ClosedLoopResult result = RunClosedLoop(run.config, &sink);
  data->metrics = metrics.Result().Named();
  data->counters = result.counters.Named();
  data->status = result.status;
  data->samples = result.samples;
}

namespace {

py::object Run(const Experiment& exp, const std::string& name) {
  const RunSpec& run = exp.Find(name);
  std::unique_ptr<RunData> data = NewRunData(run);
  {
    py::gil_scoped_release release;
    Simulate(run, data.get());
  }
  return MakeResult(*data);
}

py::dict RunAll(const Experiment& exp, int jobs) {
  const std::vector<RunSpec>& runs = exp.spec->runs;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::max(1, std::min(jobs > 0 ? jobs : cores, static_cast<int>(runs.size())));
  std::vector<std::unique_ptr<RunData>> data;
  data.reserve(runs.size());
  for (const RunSpec& run : runs) data.push_back(NewRunData(run));
  std::exception_ptr error;
  {
    py::gil_scoped_release release;
    std::atomic<std::size_t> next{0};
    std::mutex error_mutex;
    auto work = [&] {
      try {
        for (std::size_t i = next++; i < runs.size(); i = next++) Simulate(runs[i], data[i].get());
      } catch (...) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (!error) error = std::current_exception();
        next = runs.size();
      }
    };
    if (jobs == 1) {
      work();
    } else {
      std::vector<std::thread> threads;
      for (int i = 0; i < jobs; ++i) threads.emplace_back(work);
      for (std::thread& t : threads) t.join();
    }
  }
  if (error) std::rethrow_exception(error);
  py::dict results;
  for (std::size_t i = 0; i < runs.size(); ++i)
    results[py::str(runs[i].name)] = MakeResult(*data[i]);
  return results;
}

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

Eigen::MatrixXd Matrix(const Array& a, const char* name, py::ssize_t width) {
  if (a.ndim() != 2) {
    throw py::value_error(std::string(name) + ": an array of shape " + Shape(a) +
                          ", expected (N, " + std::to_string(width) + ")");
  }
  Eigen::MatrixXd m(a.shape(0), a.shape(1));
  for (py::ssize_t i = 0; i < a.shape(0); ++i) {
    for (py::ssize_t j = 0; j < a.shape(1); ++j) m(i, j) = a.at(i, j);
  }
  return m;
}

py::object Estimate(const Experiment& exp, const std::string& name, const Array& t, const Array& y,
                    const Array& u, const std::optional<Array>& q,
                    const std::optional<Array>& qdot) {
  const RunSpec& run = exp.Find(name);
  Recording rec;
  if (t.ndim() != 1) {
    throw py::value_error("t: an array of shape " + Shape(t) + ", expected (N,)");
  }
  rec.t = Eigen::Map<const Eigen::VectorXd>(t.data(), t.shape(0));
  rec.y = Matrix(y, "y", 9);
  rec.u = Matrix(u, "u", 6);
  if (q.has_value() != qdot.has_value()) {
    throw py::value_error("q and qdot: give both (the true initial state) or neither");
  }
  if (q) {
    const Eigen::MatrixXd q_m = Matrix(*q, "q", 6), qdot_m = Matrix(*qdot, "qdot", 6);
    if (q_m.rows() < 1 || q_m.cols() != 6 || qdot_m.rows() < 1 || qdot_m.cols() != 6) {
      throw py::value_error("q and qdot: shapes " + Shape(*q) + " and " + Shape(*qdot) +
                            ", expected (N, 6) each");
    }
    Vector12d chi0;
    chi0 << q_m.row(0).transpose(), qdot_m.row(0).transpose();
    rec.initial_truth = chi0;
  }
  auto data = std::make_unique<RunData>(TraceArrays(1, /*filter_only=*/true));
  {
    py::gil_scoped_release release;
    const ReplayResult result = ReplayFilter(run.config, rec, &data->trace);
    data->status = result.status;
    data->samples = result.samples;
  }
  return MakeResult(*data);
}

std::shared_ptr<Experiment> Wrap(ExperimentSpec spec) {
  auto exp = std::make_shared<Experiment>();
  exp->spec = std::make_shared<const ExperimentSpec>(std::move(spec));
  return exp;
}

}  // namespace
}  // namespace stewart::python

PYBIND11_MODULE(_stewart, m) {
  using namespace stewart::python;
  m.doc() = "stewart's core: experiments, runs, the closed loop and the filter replay";
  py::register_exception<stewart::SpecError>(m, "SpecError", PyExc_ValueError);

  py::class_<Experiment, std::shared_ptr<Experiment>>(m, "Experiment")
      .def_property_readonly("name", [](const Experiment& e) { return e.spec->name; })
      .def_property_readonly("source", [](const Experiment& e) { return e.spec->source; })
      .def_property_readonly("is_sweep", [](const Experiment& e) { return e.spec->is_sweep; })
      .def_property_readonly("warnings", [](const Experiment& e) { return e.spec->warnings; })
      .def_property_readonly("names",
                             [](const Experiment& e) {
                               std::vector<std::string> names;
                               for (const auto& run : e.spec->runs) names.push_back(run.name);
                               return names;
                             })
      .def("resolved_yaml",
           [](const Experiment& e, const std::string& name) { return e.Find(name).resolved_yaml; })
      .def("output_every",
           [](const Experiment& e, const std::string& name) { return e.Find(name).output_every; })
      .def("__repr__", [](const Experiment& e) {
        return "<stewart.Experiment '" + e.spec->name + "' from " + e.spec->source + ", " +
               std::to_string(e.spec->runs.size()) + " runs>";
      });

  m.def(
      "_load",
      [](const std::string& path, const std::vector<std::string>& overrides) {
        return Wrap(stewart::LoadExperimentSpec(path, overrides));
      },
      py::arg("path"), py::arg("overrides"));
  m.def(
      "_parse",
      [](const std::string& text, const std::string& source,
         const std::vector<std::string>& overrides) {
        return Wrap(stewart::ParseExperimentSpec(text, source, overrides));
      },
      py::arg("text"), py::arg("source"), py::arg("overrides"));
  m.def("run", &Run, py::arg("exp"), py::arg("name"),
        "Simulates one run or sweep point: a Result with the trace's datasets.");
  m.def("run_all", &RunAll, py::arg("exp"), py::arg("jobs") = 0,
        "Simulates every run and sweep point on `jobs` threads (0: every core), the GIL "
        "released: a dict name -> Result.");
  m.def("estimate", &Estimate, py::arg("exp"), py::arg("name"), py::kw_only(), py::arg("t"),
        py::arg("y"), py::arg("u"), py::arg("q") = py::none(), py::arg("qdot") = py::none(),
        "The run's filter alone on recorded t (N), y (N×9) and u (N×6).");
  BindClosedLoop(m);
}
