// stewart._stewart.ClosedLoop: one run's closed loop, stepped from Python,
// with the built-in controller or a Python function f(t, x_hat, chi_ref) -> u
// in its place (sim/closed_loop.h, ClosedLoop::set_control_law).
#include <cmath>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include "experiment.h"
#include "stewart/common/number_format.h"
#include "stewart/control/reference_feedforward.h"
#include "stewart/model/kinematics.h"
#include "stewart/model/platform_model.h"
#include "stewart/sim/closed_loop.h"
#include "stewart/sim/reference.h"
#include "trace_arrays.h"

namespace py = pybind11;

namespace stewart::python {
namespace {

std::string At(double t) { return "at t = " + FormatNumber(t, 12) + " s"; }

// A copy of `v` as a new 1-D float64 array.
template <typename V>
py::array_t<double> ToArray(const V& v) {
  py::array_t<double> a(v.size());
  for (Eigen::Index i = 0; i < v.size(); ++i) a.mutable_at(i) = v(i);
  return a;
}

class PyClosedLoop {
 public:
  PyClosedLoop(std::shared_ptr<Experiment> exp, const std::string& name, py::object controller)
      : exp_(std::move(exp)),
        run_(&exp_->Find(name)),
        model_(run_->config.platform),
        loop_(std::make_unique<ClosedLoop>(run_->config)),
        reference_(run_->config.reference, loop_->controller().chi_ref().head<6>()),
        metrics_(model_.home(), run_->config.steady_from),
        trace_(run_->output_every),
        sink_(&trace_, &metrics_),
        controller_(std::move(controller)) {
    if (!controller_.is_none()) {
      if (!PyCallable_Check(controller_.ptr())) {
        throw py::type_error("controller: expected a callable f(t, x_hat, chi_ref) -> u or None");
      }
      loop_->set_control_law([this](double t, const Vector18d& x_hat, const Vector12d& chi_ref) {
        return CallController(t, x_hat, chi_ref);
      });
    }
  }

  // One sample: a dict of its values, or None when the run stopped at it
  // (status and message say why).
  py::object Step() {
    RequireSteppable();
    if (!StepOnce()) return py::none();
    const Sample& s = loop_->sample();
    py::dict d;
    d["t"] = s.t;
    d["q"] = ToArray(s.chi.head<6>());
    d["qdot"] = ToArray(s.chi.tail<6>());
    d["x_hat"] = ToArray(s.x_hat);
    d["y"] = ToArray(s.y);
    d["u"] = ToArray(s.u);
    d["u_ff"] = ToArray(s.u_ff);
    d["f"] = ToArray(s.f);
    d["r"] = ToArray(s.r);
    d["q_ref"] = ToArray(s.q_ref);
    d["nis"] = s.nis;
    return std::move(d);
  }

  // The rest of the run; the result of the whole run (the samples step()
  // made included; also once the run stopped). The GIL is released when the
  // controller is built in.
  py::object Run() {
    if (!broken_.empty()) throw std::runtime_error(broken_);
    if (!finished_) {
      if (controller_.is_none()) {
        py::gil_scoped_release release;
        while (!loop_->done()) StepOnce();
      } else {
        while (!loop_->done()) StepOnce();
      }
      finished_ = true;
    }
    if (taken_) throw std::logic_error("ClosedLoop.run: the result was already returned");
    taken_ = true;
    RunData data(std::move(trace_));
    data.metrics = metrics_.Result().Named();
    data.counters = loop_->counters().Named();
    data.status = loop_->status();
    data.samples = loop_->samples();
    return MakeResult(data);
  }

  Vector6d Feedforward(const Vector18d& x_hat) const {
    Vector6d u_ff = Vector6d::Zero();
    const LinearController& c = loop_->controller();
    c.Compute(x_hat, c.chi_ref(), &u_ff, loop_->estimator().bias_force());
    return u_ff;
  }

  Vector6d ReferenceFeedforward(double t) const {
    if (reference_.holds() || !run_->config.controller.reference_feedforward) {
      return Vector6d::Zero();
    }
    const ReferencePoint ref = reference_.At(t);
    const LinearController& c = loop_->controller();
    return CalcReferenceFeedforward(c.model(), c.u0(), ref.q, ref.twist, ref.acceleration);
  }

  Matrix6d InputMatrix(const Vector6d& q) const {
    return CalcInputMatrix(loop_->controller().model(), q);
  }

  const ClosedLoop& loop() const { return *loop_; }
  bool broken() const { return !broken_.empty(); }

 private:
  void RequireSteppable() const {
    if (!broken_.empty()) throw std::runtime_error(broken_);
    if (loop_->done())
      throw std::runtime_error("ClosedLoop: the run is over (" + StatusMessageOrOk() + ")");
  }

  std::string StatusMessageOrOk() const {
    return loop_->status().ok() ? "ok" : StatusMessage(loop_->status());
  }

  // Steps once; an exception (the controller's) marks the loop as broken.
  bool StepOnce() {
    const double t = static_cast<double>(loop_->samples()) * run_->config.sample_period;
    try {
      if (!loop_->Step().ok()) return false;
    } catch (const py::error_already_set& e) {  // the controller's, with the GIL held
      Break(t, std::string(py::str(e.type().attr("__name__"))) + ": " +
                   std::string(py::str(e.value())));
      throw;
    } catch (const std::exception& e) {
      Break(t, e.what());
      throw;
    }
    sink_.OnSample(loop_->sample());
    return true;
  }

  void Break(double t, const std::string& why) {
    broken_ = "ClosedLoop: stopped by an exception " + At(t) + " (" + why +
              "); this loop cannot step further: make a new ClosedLoop";
  }

  Vector6d CallController(double t, const Vector18d& x_hat, const Vector12d& chi_ref) {
    py::gil_scoped_acquire gil;
    py::object out = controller_(t, ToArray(x_hat), ToArray(chi_ref));
    py::array a = py::array::ensure(out);
    if (!a) {
      throw py::value_error("controller returned " + std::string(py::str(py::type::of(out))) + " " +
                            At(t) + ": expected leg forces u of shape (6,)");
    }
    auto u = py::array_t<double, py::array::forcecast>::ensure(a);
    if (!u || u.ndim() != 1 || u.shape(0) != 6) {
      throw py::value_error("controller returned an array of shape " + Shape(a) + " " + At(t) +
                            ": expected leg forces u of shape (6,)");
    }
    Vector6d v;
    for (int i = 0; i < 6; ++i) v(i) = u.at(i);
    if (!v.allFinite()) {
      throw py::value_error("controller returned non-finite leg forces " + At(t) +
                            ": u = " + std::string(py::str(u)));
    }
    return v;
  }

  std::shared_ptr<Experiment> exp_;  // keeps *run_ alive
  const RunSpec* run_;
  const PlatformModel model_;
  std::unique_ptr<ClosedLoop> loop_;
  const ReferenceTrajectory reference_;
  MetricsAccumulator metrics_;
  TraceArrays trace_;
  TeeSink sink_;
  py::object controller_;
  std::string broken_;  // why the loop refuses to step, after an exception
  bool finished_ = false;
  bool taken_ = false;
};

}  // namespace

void BindClosedLoop(py::module_& m) {
  py::class_<PyClosedLoop>(m, "ClosedLoop")
      .def(py::init<std::shared_ptr<Experiment>, const std::string&, py::object>(), py::arg("exp"),
           py::arg("name"), py::arg("controller") = py::none())
      .def("step", &PyClosedLoop::Step,
           "Makes one sample: a dict (t, q, qdot, x_hat, y, u, u_ff, f, r, q_ref, nis), or None "
           "if the run stopped at it.")
      .def("run", &PyClosedLoop::Run, "Runs to the end: the Result of the whole run.")
      .def("feedforward", &PyClosedLoop::Feedforward, py::arg("x_hat"),
           "The built-in load feedforward u_ff for x_hat (zero with controller.feedforward off).")
      .def("reference_feedforward", &PyClosedLoop::ReferenceFeedforward, py::arg("t"),
           "The built-in reference feedforward at t (zero unless "
           "controller.reference_feedforward and a moving reference).")
      .def("input_matrix", &PyClosedLoop::InputMatrix, py::arg("q"),
           "B(q) (6x6) of the design model: wrench = B(q) u.")
      .def_property_readonly("u0", [](const PyClosedLoop& l) { return l.loop().controller().u0(); })
      .def_property_readonly("K",
                             [](const PyClosedLoop& l) {
                               return Eigen::Matrix<double, 6, 12>(l.loop().controller().K());
                             })
      .def_property_readonly(
          "K_integral", [](const PyClosedLoop& l) { return l.loop().controller().K_integral(); })
      .def_property_readonly("chi_ref",
                             [](const PyClosedLoop& l) { return l.loop().controller().chi_ref(); })
      .def_property_readonly("sample_period",
                             [](const PyClosedLoop& l) { return l.loop().config().sample_period; })
      .def_property_readonly("samples", [](const PyClosedLoop& l) { return l.loop().samples(); })
      .def_property_readonly("done",
                             [](const PyClosedLoop& l) { return l.loop().done() || l.broken(); })
      .def_property_readonly("status",
                             [](const PyClosedLoop& l) { return StatusText(l.loop().status()); })
      .def_property_readonly(
          "message", [](const PyClosedLoop& l) { return StatusMessage(l.loop().status()); });
}

}  // namespace stewart::python
