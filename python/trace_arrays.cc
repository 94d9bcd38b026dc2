#include "trace_arrays.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <mutex>

#include <pybind11/numpy.h>

#include "stewart/common/number_format.h"

namespace py = pybind11;

namespace stewart::python {
namespace {

// The columns of the arrays Python has freed, kept for the next runs: a
// fresh column's pages are faulted in (and zeroed by the kernel) as its
// rows are written, which costs as much as a short run's samples, and the
// C library would give the memory of a run_all's worker threads back to the
// system each time. Bounded by kPoolBytes; any thread (the lock).
class ColumnPool {
 public:
  // A column of at least `values` values' capacity, empty: the smallest
  // kept one that holds them, or a new one.
  std::vector<double> Take(std::size_t values) {
    std::lock_guard<std::mutex> lock(mutex_);
    std::size_t best = kept_.size();
    for (std::size_t i = 0; i < kept_.size(); ++i) {
      const std::size_t capacity = kept_[i].capacity();
      if (capacity >= values && (best == kept_.size() || capacity < kept_[best].capacity())) {
        best = i;
      }
    }
    if (best == kept_.size()) {
      std::vector<double> fresh;
      fresh.reserve(values);
      return fresh;
    }
    std::vector<double> column = std::move(kept_[best]);
    kept_[best] = std::move(kept_.back());
    kept_.pop_back();
    bytes_ -= column.capacity() * sizeof(double);
    return column;
  }
  // Keeps `column` (its values dropped) unless the pool is full.
  void Give(std::vector<double>&& column) {
    const std::size_t bytes = column.capacity() * sizeof(double);
    std::lock_guard<std::mutex> lock(mutex_);
    if (bytes == 0 || bytes_ + bytes > kPoolBytes) return;  // the caller frees it
    column.clear();
    bytes_ += bytes;
    kept_.push_back(std::move(column));
  }

 private:
  static constexpr std::size_t kPoolBytes = std::size_t{64} << 20;
  std::mutex mutex_;
  std::vector<std::vector<double>> kept_;
  std::size_t bytes_ = 0;
};

ColumnPool& Pool() {
  static ColumnPool* pool = new ColumnPool;  // never destroyed: capsules may outlive exit
  return *pool;
}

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

void TraceArrays::Reserve(long samples) {
  const std::size_t rows = static_cast<std::size_t>((std::max(0L, samples) + every_ - 1) / every_);
  for (Column& c : columns_) {
    const std::size_t values = rows * static_cast<std::size_t>(c.spec->width);
    if (c.values.capacity() < values) c.values = Pool().Take(values);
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
      Pool().Give(std::move(c.values));
      c.values = {};
    }
  }
  ++rows_;
}

py::dict TraceArrays::TakeArrays() {
  py::dict arrays;
  for (Column& c : columns_) {
    if (!c.enabled) continue;
    auto* values = new std::vector<double>(std::move(c.values));
    py::capsule owner(values, [](void* p) {
      auto* column = static_cast<std::vector<double>*>(p);
      Pool().Give(std::move(*column));
      delete column;
    });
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
