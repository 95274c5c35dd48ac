// SPDX-License-Identifier: BSD-3-Clause
// YAML of the plants (`plant.type`): lti, model_car, coupled_carts, two_inertia, two_link,
// dc_servo. Keys and defaults: doc/configuration.md ("plant"). The generic additive input
// disturbance `plant.disturbance` is applied by makePlant (experiment.cpp) for every plant that
// does not parse its own (dc_servo does: Morita's sine disturbance).
#include <cmath>

#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/plants/dc_servo.hpp"
#include "feedback_error_learning/core/plants/coupled_carts.hpp"
#include "feedback_error_learning/core/plants/lti_plant.hpp"
#include "feedback_error_learning/core/plants/model_car.hpp"
#include "feedback_error_learning/core/plants/two_inertia.hpp"
#include "feedback_error_learning/core/plants/two_link.hpp"

namespace fel {
namespace config {
namespace {

constexpr double kPi = 3.14159265358979323846;

Vec optionalState(const ConfigNode& n) { return n.has("x0") ? n["x0"].asVector() : Vec(); }

std::unique_ptr<Plant> makeLtiPlant(const ConfigNode& n) {
  n.allowKeys({"type", "tf", "ss", "x0", "integrator", "substeps", "disturbance", "measurement_noise"});
  LtiPlant::Params p;
  if (n.has("tf") == n.has("ss")) n.fail("give exactly one of 'tf' (transfer function) or 'ss' (state space)");
  if (n.has("tf")) {
    const TfMatrix g = parseTfMatrix(n["tf"]);
    if (!g.isStrictlyProper()) n["tf"].fail("the plant must be strictly proper");
    p.ss = g.realizeCompact();  // x0 refers to its states (doc/configuration.md, "lti")
  } else {
    p.ss = parseSs(n["ss"]);
  }
  p.x0 = optionalState(n);
  p.integrator = parseIntegrator(n.optional("integrator"));
  p.substeps = n.get("substeps", p.substeps);
  return n.wrap([&] { return std::unique_ptr<Plant>(new LtiPlant(p)); });
}

std::unique_ptr<Plant> makeModelCar(const ConfigNode& n) {
  n.allowKeys({"type", "v", "l", "model", "x0", "substeps", "disturbance", "measurement_noise"});
  ModelCarPlant::Params p;
  p.v = n.get("v", p.v);
  p.l = n.get("l", p.l);
  p.linear = n.has("model") && n["model"].asEnum({"nonlinear", "linear"}) == "linear";
  p.x0 = optionalState(n);
  p.substeps = n.get("substeps", p.substeps);
  return n.wrap([&] { return std::unique_ptr<Plant>(new ModelCarPlant(p)); });
}

std::unique_ptr<Plant> makeCoupledCarts(const ConfigNode& n) {
  n.allowKeys({"type", "m1", "m2", "k", "d", "x0", "integrator", "substeps", "disturbance", "measurement_noise"});
  CoupledCartsPlant::Params p;
  p.m1 = n.get("m1", p.m1);
  p.m2 = n.get("m2", p.m2);
  p.k = n.get("k", p.k);
  p.d = n.get("d", p.d);
  p.x0 = optionalState(n);
  p.integrator = parseIntegrator(n.optional("integrator"));
  p.substeps = n.get("substeps", p.substeps);
  return n.wrap([&] { return std::unique_ptr<Plant>(new CoupledCartsPlant(p)); });
}

std::unique_ptr<Plant> makeTwoInertia(const ConfigNode& n) {
  n.allowKeys({"type", "m1", "m2", "k", "d", "output", "x0", "integrator", "substeps", "disturbance", "measurement_noise"});
  TwoInertiaPlant::Params p;
  p.m1 = n.get("m1", p.m1);
  p.m2 = n.get("m2", p.m2);
  p.k = n.get("k", p.k);
  p.d = n.get("d", p.d);
  p.load_side = n.has("output") && n["output"].asEnum({"motor", "load"}) == "load";
  p.x0 = optionalState(n);
  p.integrator = parseIntegrator(n.optional("integrator"));
  p.substeps = n.get("substeps", p.substeps);
  return n.wrap([&] { return std::unique_ptr<Plant>(new TwoInertiaPlant(p)); });
}

std::unique_ptr<Plant> makeTwoLink(const ConfigNode& n) {
  n.allowKeys({"type", "m1", "m2", "l", "J_m1", "J_m2", "x0", "substeps", "disturbance", "measurement_noise"});
  TwoLinkPlant::Params p;
  p.m1 = n.get("m1", p.m1);
  p.m2 = n.get("m2", p.m2);
  p.l = n.get("l", p.l);
  p.J_m1 = n.get("J_m1", p.J_m1);
  p.J_m2 = n.get("J_m2", p.J_m2);
  p.x0 = optionalState(n);
  p.substeps = n.get("substeps", p.substeps);
  return n.wrap([&] { return std::unique_ptr<Plant>(new TwoLinkPlant(p)); });
}

// Morita's disturbance: D(t) = offset + amplitude sin(omega t + phase) for t >= start (0 before).
InputDisturbanceInto parseSineDisturbance(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "omega", "frequency", "phase", "offset", "start"});
  if (n.has("type") && n["type"].asEnum({"sine"}) != "sine") n["type"].fail("expected sine");
  const double a = n.get("amplitude", 0.0);
  if (n.has("omega") == n.has("frequency")) n.fail("give exactly one of 'omega' [rad/s] or 'frequency' [Hz]");
  const double w = n.has("omega") ? n["omega"].asDouble() : 2.0 * kPi * n["frequency"].asDouble();
  const double ph = n.get("phase", 0.0), off = n.get("offset", 0.0), t0 = n.get("start", 0.0);
  if (!std::isfinite(a) || !std::isfinite(w)) n.fail("amplitude and omega must be finite");
  return [a, w, ph, off, t0](double t, Vec& d) {
    d.resize(1);
    d(0) = t >= t0 ? off + a * std::sin(w * t + ph) : 0.0;
  };
}

std::unique_ptr<Plant> makeDcServo(const ConfigNode& n) {
  n.allowKeys({"type", "K_t", "R25", "J_M", "J_L", "J_L_ratio", "alpha_cu", "tau_h",
               "ambient_temperature", "target_temperature", "amplifier_gain", "voltage_limit",
               "theta0", "omega0", "substeps", "disturbance", "measurement_noise"});
  DcServoPlant::Params p;
  p.K_t = n.get("K_t", p.K_t);
  p.R25 = n.get("R25", p.R25);
  p.J_M = n.get("J_M", p.J_M);
  if (n.has("J_L") && n.has("J_L_ratio")) n.fail("give 'J_L' [kg m^2] or 'J_L_ratio' (J_L / J_M), not both");
  // Absent both, J_L = J_M (the thesis's nominal load), also when J_M is given.
  p.J_L = n.has("J_L_ratio") ? n["J_L_ratio"].asDouble() * p.J_M : n.get("J_L", p.J_M);
  p.alpha_cu = n.get("alpha_cu", p.alpha_cu);
  p.tau_h = n.get("tau_h", p.tau_h);
  p.ambient_temperature = n.get("ambient_temperature", p.ambient_temperature);
  // Absent, the target is the ambient temperature: no drift.
  p.target_temperature = n.get("target_temperature", p.ambient_temperature);
  p.amplifier_gain = n.get("amplifier_gain", p.amplifier_gain);
  p.voltage_limit = n.get("voltage_limit", p.voltage_limit);
  p.theta0 = n.get("theta0", p.theta0);
  p.omega0 = n.get("omega0", p.omega0);
  p.substeps = n.get("substeps", p.substeps);
  auto plant = n.wrap([&] { return std::make_unique<DcServoPlant>(p); });
  if (n.has("disturbance")) plant->setInputDisturbance(parseSineDisturbance(n["disturbance"]));
  return plant;
}

const bool kRegistered =
    registerPlant("lti", makeLtiPlant) && registerPlant("model_car", makeModelCar) &&
    registerPlant("coupled_carts", makeCoupledCarts) && registerPlant("two_inertia", makeTwoInertia) &&
    registerPlant("two_link", makeTwoLink) && registerPlant("dc_servo", makeDcServo);

}  // namespace
}  // namespace config
}  // namespace fel
