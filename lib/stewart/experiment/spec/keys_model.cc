// The keys of the run, the platform and its design model, the plant and the
// controller (key_groups.h).
#include "stewart/experiment/spec/key_groups.h"

namespace stewart::spec_detail {

void AddRunKeys(Keys& t) {
  {
    KeySpec k = Key("name", Kind::kText, "",
                    "experiment name: the output results/<name>.h5 and, without runs:, the run's "
                    "name (non-empty, no '/'); default: the spec file's name without extension");
    k.text = [](Resolved& r) { return &r.name; };
    t.push_back(k);
  }
  {
    KeySpec k = Key("seed", Kind::kUnsigned, "",
                    "seed of the measurement-noise generator (non-negative integer)");
    k.unsigned_value = [](Resolved& r) { return &r.config.seed; };
    t.push_back(k);
  }
  t.push_back(
      Real("duration", "s", "simulated time", [](Resolved& r) { return &r.config.duration; }));
  t.push_back(Real("sample_period", "s",
                   "sample period of sensors, estimator and controller (zero-order hold)",
                   [](Resolved& r) { return &r.config.sample_period; }));
}

void AddPlatformKeys(Keys& t) {
  t.push_back(Real("platform.base_radius", "m", "radius of the circle of base joints (plane z = 0)",
                   [](Resolved& r) { return &r.config.platform.base_radius; }));
  t.push_back(Real("platform.platform_radius", "m", "radius of the circle of platform joints",
                   [](Resolved& r) { return &r.config.platform.platform_radius; }));
  t.push_back(Reals("platform.base_angles_deg", 6, "deg", "angles of the six base joints",
                    [](Resolved& r) { return r.config.platform.base_angles_deg.data(); }));
  t.push_back(Reals("platform.platform_angles_deg", 6, "deg", "angles of the six platform joints",
                    [](Resolved& r) { return r.config.platform.platform_angles_deg.data(); }));
  t.push_back(Reals("platform.home", 6, "m, rad",
                    "home pose [x, y, z, θx, θy, θz]: initial pose and reference of the controller",
                    [](Resolved& r) { return r.config.platform.home.data(); }));
  t.push_back(Real("platform.mass", "kg", "mass of the platform",
                   [](Resolved& r) { return &r.config.platform.mass; }));
  t.push_back(Reals("platform.inertia", 3, "kg·m²",
                    "principal moments of inertia about the centre of mass, platform axes",
                    [](Resolved& r) { return r.config.platform.inertia.data(); }));
  t.push_back(Real("platform.gravity", "m/s²", "gravitational acceleration, along −z",
                   [](Resolved& r) { return &r.config.platform.gravity; }));
}

// design.*: the same keys for the model of the controller and the filter.
void AddDesignKeys(Keys& t) {
  for (std::size_t i = 0, n = t.size(); i < n; ++i) {
    if (t[i].key.rfind("platform.", 0) != 0) continue;
    KeySpec k = t[i];
    k.key = "design." + k.key.substr(9);
    k.meaning =
        "design model (controller and filter): " + k.meaning + "; missing: the run's " + t[i].key;
    k.design = true;
    t.push_back(k);
  }
}

void AddPlantKeys(Keys& t) {
  t.push_back(Choice(
      "plant.method",
      "CVODE method: bdf (BDF, Newton, dense Jacobian) or adams (Adams–Moulton, fixed point)",
      {"bdf", "adams"},  // in the order of PlantOptions::Method
      [](const Resolved& r) { return static_cast<int>(r.config.plant.method); },
      [](Resolved& r, int v) { r.config.plant.method = static_cast<PlantOptions::Method>(v); }));
  t.push_back(Choice(
      "plant.initial_step",
      "first CVODE step of each piece: small (1e-7 of it, grown by CVODE's limits) or auto "
      "(CVODE's estimate)",
      {"auto", "small"},  // in the order of PlantOptions::InitialStep
      [](const Resolved& r) { return static_cast<int>(r.config.plant.initial_step); },
      [](Resolved& r, int v) {
        r.config.plant.initial_step = static_cast<PlantOptions::InitialStep>(v);
      }));
  t.push_back(Real("plant.rtol", "", "CVODE relative tolerance",
                   [](Resolved& r) { return &r.config.plant.rtol; }));
  t.push_back(Real("plant.atol", "state units", "CVODE absolute tolerance",
                   [](Resolved& r) { return &r.config.plant.atol; }));
  t.push_back(Int("plant.max_steps", "", "maximum CVODE steps within one integration piece",
                  [](Resolved& r) { return &r.config.plant.max_steps; }));
}

void AddControllerKeys(Keys& t) {
  t.push_back(Reals("controller.poles", 2, "1/s",
                    "closed-loop poles (λ₁, λ₂) of every axis, both negative",
                    [](Resolved& r) { return r.config.controller.poles.data(); }));
  t.push_back(Bool("controller.feedforward", "cancel the estimated external wrench (true or false)",
                   [](Resolved& r) { return &r.config.controller.feedforward; }));
  t.push_back(Choice(
      "controller.kind",
      "state feedback: pole-placement (controller.poles) or lqr (controller.lqr.*, K = −R⁻¹DᵀP)",
      {"pole-placement", "lqr"},  // in the order of ControllerOptions::Kind
      [](const Resolved& r) { return static_cast<int>(r.config.controller.kind); },
      [](Resolved& r, int v) {
        r.config.controller.kind = static_cast<ControllerOptions::Kind>(v);
      }));
  t.push_back(Reals("controller.lqr.state_weights", 12, "1/(state unit)²",
                    "(lqr) diagonal of Q, order t, θ, ṫ, ω; pose weights > 0, velocity weights ≥ 0",
                    [](Resolved& r) { return r.config.controller.lqr.state_weights.data(); }));
  t.push_back(Reals("controller.lqr.input_weights", 6, "1/N²",
                    "(lqr) diagonal of R, legs 1…6, each > 0",
                    [](Resolved& r) { return r.config.controller.lqr.input_weights.data(); }));
  t.push_back(Reals("controller.lqr.integral_weights", 6, "1/(m·s)², 1/(rad·s)²",
                    "(lqr with controller.integral) Q's entries of the integrator states, order "
                    "x, y, z, θx, θy, θz, each > 0 (LQI)",
                    [](Resolved& r) { return r.config.controller.lqr.integral_weights.data(); }));
  t.push_back(Bool("controller.integral",
                   "integral action: add ξ̇ = q_ref − q̂ and K_integral ξ to u, with "
                   "conditional integration while a leg saturates (true or false)",
                   [](Resolved& r) { return &r.config.controller.integral; }));
  t.push_back(Real("controller.integral_pole", "1/s",
                   "(controller.integral) third pole of every axis, negative, at least 1 % away "
                   "from both controller.poles; default the middle of the paper's pair: no mode "
                   "faster or slower than the paper's",
                   [](Resolved& r) { return &r.config.controller.integral_pole; }));
  t.push_back(Bool("controller.anti_windup",
                   "(controller.integral) hold the integrator while its step would drive a "
                   "saturated leg further (conditional integration); false lets it wind up",
                   [](Resolved& r) { return &r.config.controller.anti_windup; }));
  t.push_back(Bool("controller.reference_feedforward",
                   "add the leg forces the reference motion needs, B(q_ref)⁻¹ w_ref − u₀ "
                   "(true or false)",
                   [](Resolved& r) { return &r.config.controller.reference_feedforward; }));
}

}  // namespace stewart::spec_detail
