#include "trace_arrays.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include <pybind11/numpy.h>

#include "stewart/common/number_format.h"

namespace py = pybind11;

namespace stewart::python {
namespace {

bool IsFilterColumn(const std::string& name) {
  for (const char* n : {"t", "x_hat", "P_diag", "y", "u", "nis", "mode_probability", "bias_hat"}) {
    if (name == n) return true;
  }
  return false;
}

}  // namespace

TraceArrays::TraceArrays(int every, bool filter_only) : every_(std::max(1, every)) {
  for (const io_detail::ColumnSpec& spec : io_detail::kColumns) {
    if (filter_only && !IsFilterColumn(spec.name)) continue;
    columns_.push_back({&spec, true, {}});
  }
}

void TraceArrays::OnSample(const Sample& s) {
  if (s.index % every_ != 0) return;
  const bool first = rows_ == 0;
  for (Column& c : columns_) {
    if (!c.enabled) continue;
    const std::size_t width = static_cast<std::size_t>(c.spec->width);
    c.values.resize(c.values.size() + width);
    double* row = c.values.data() + c.values.size() - width;
    c.spec->fill(s, row);
    if (first && c.spec->optional &&
        !std::all_of(row, row + width, [](double v) { return std::isfinite(v); })) {
      c.enabled = false;  // not this run's, as in the trace
      c.values.clear();
    }
  }
  ++rows_;
}

py::dict TraceArrays::TakeArrays() {
  py::dict arrays;
  for (Column& c : columns_) {
    if (!c.enabled) continue;
    auto* values = new std::vector<double>(std::move(c.values));
    py::capsule owner(values, [](void* p) { delete static_cast<std::vector<double>*>(p); });
    const py::ssize_t n = rows_;
    if (c.spec->rank1) {
      arrays[c.spec->name] = py::array_t<double>({n}, values->data(), owner);
    } else {
      arrays[c.spec->name] =
          py::array_t<double>({n, static_cast<py::ssize_t>(c.spec->width)}, values->data(), owner);
    }
  }
  return arrays;
}

std::string StatusText(const Status& status) { return status.ok() ? "ok" : "failed"; }

std::string StatusMessage(const Status& status) {
  if (status.ok()) return "";
  if (!status.message.empty()) return status.message;
  return std::string(StopReasonName(status.reason)) +
         " failed at t = " + FormatNumber(status.time, 6) + " s";
}

py::object MakeResult(RunData& data) {
  py::dict metrics;
  for (const auto& [name, value] : data.metrics) metrics[py::str(name)] = value;
  for (const auto& [name, value] : data.counters) metrics[py::str(name)] = value;
  py::object result_type = py::module_::import("stewart").attr("Result");
  return result_type(data.trace.TakeArrays(), metrics, StatusText(data.status),
                     StatusMessage(data.status), std::string(StopReasonName(data.status.reason)),
                     data.status.time);
}

}  // namespace stewart::python
