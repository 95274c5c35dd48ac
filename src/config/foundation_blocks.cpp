// SPDX-License-Identifier: BSD-3-Clause
// YAML for the foundation blocks: plants model_car, coupled_carts, two_inertia, two_link;
// controller parallel_pid; references step, sum_of_sines (the same signal as `multisine`),
// m_sequence. (`pid` is Morita's discrete PID, `square` the Noguchi square wave.) Keys: README.md
// ("Experiment YAML"). The disturbance observer and plant.disturbance are generic and live in
// factory.cpp (makeController / makePlant).
#include "feedback_error_learning/config/factory.hpp"
#include "feedback_error_learning/core/laws/fel_references.hpp"
#include "feedback_error_learning/core/parallel_pid.hpp"
#include "feedback_error_learning/core/plant_models.hpp"
#include "feedback_error_learning/core/reference_signals.hpp"

namespace fel {
namespace config {
namespace {

Vec optionalState(const ConfigNode& n) { return n.has("x0") ? n["x0"].asVector() : Vec(); }

Integrator plantIntegrator(const ConfigNode& n) { return parseIntegrator(n.optional("integrator")); }

std::unique_ptr<Plant> makeModelCar(const ConfigNode& n) {
  n.allowKeys({"type", "v", "l", "model", "x0", "substeps", "disturbance"});
  ModelCarPlant::Params p;
  p.v = n.get("v", p.v);
  p.l = n.get("l", p.l);
  p.linear = n.has("model") && n["model"].asEnum({"nonlinear", "linear"}) == "linear";
  p.x0 = optionalState(n);
  p.substeps = n.get("substeps", 1);
  return n.wrap([&] { return std::unique_ptr<Plant>(new ModelCarPlant(p)); });
}

std::unique_ptr<Plant> makeCoupledCarts(const ConfigNode& n) {
  n.allowKeys({"type", "m1", "m2", "k", "d", "x0", "integrator", "substeps", "disturbance"});
  CoupledCartsPlant::Params p;
  p.m1 = n.get("m1", p.m1);
  p.m2 = n.get("m2", p.m2);
  p.k = n.get("k", p.k);
  p.d = n.get("d", p.d);
  p.x0 = optionalState(n);
  p.integrator = plantIntegrator(n);
  p.substeps = n.get("substeps", 1);
  return n.wrap([&] { return std::unique_ptr<Plant>(new CoupledCartsPlant(p)); });
}

std::unique_ptr<Plant> makeTwoInertia(const ConfigNode& n) {
  n.allowKeys({"type", "m1", "m2", "k", "d", "output", "x0", "integrator", "substeps", "disturbance"});
  TwoInertiaPlant::Params p;
  p.m1 = n.get("m1", p.m1);
  p.m2 = n.get("m2", p.m2);
  p.k = n.get("k", p.k);
  p.d = n.get("d", p.d);
  p.load_side = n.has("output") && n["output"].asEnum({"motor", "load"}) == "load";
  p.x0 = optionalState(n);
  p.integrator = plantIntegrator(n);
  p.substeps = n.get("substeps", 1);
  return n.wrap([&] { return std::unique_ptr<Plant>(new TwoInertiaPlant(p)); });
}

std::unique_ptr<Plant> makeTwoLink(const ConfigNode& n) {
  n.allowKeys({"type", "m1", "m2", "l", "J_m1", "J_m2", "x0", "substeps", "disturbance"});
  TwoLinkPlant::Params p;
  p.m1 = n.get("m1", p.m1);
  p.m2 = n.get("m2", p.m2);
  p.l = n.get("l", p.l);
  p.J_m1 = n.get("J_m1", p.J_m1);
  p.J_m2 = n.get("J_m2", p.J_m2);
  p.x0 = optionalState(n);
  p.substeps = n.get("substeps", 1);
  return n.wrap([&] { return std::unique_ptr<Plant>(new TwoLinkPlant(p)); });
}

// A number (broadcast to m channels) or a list of m numbers.
Vec perChannel(const ConfigNode& n, int m) {
  const Vec v = n.asVector();
  if (v.size() == 1) return Vec::Constant(m, v(0));
  if (v.size() != m)
    n.fail("has " + std::to_string(v.size()) + " entries, the loop has " + std::to_string(m) +
           " channels (give one number or one per channel)");
  return v;
}

std::unique_ptr<FeedbackController> makeParallelPid(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Ki", "Kd", "tau", "u_min", "u_max", "anti_windup", "anti_windup_gain",
               "discretization"});
  ParallelPid::Params p;
  p.Kp = perChannel(n["Kp"], m);
  p.Ki = n.has("Ki") ? perChannel(n["Ki"], m) : Vec(Vec::Zero(m));
  p.Kd = n.has("Kd") ? perChannel(n["Kd"], m) : Vec(Vec::Zero(m));
  p.tau = n.get("tau", p.tau);
  p.hold = parseHold(n.optional("discretization"));
  if (n.has("u_min")) p.u_min = perChannel(n["u_min"], m);
  if (n.has("u_max")) p.u_max = perChannel(n["u_max"], m);
  if (n.has("anti_windup")) {
    const std::string a = n["anti_windup"].asEnum({"none", "back_calculation", "clamping"});
    p.anti_windup = a == "back_calculation" ? ParallelPid::AntiWindup::kBackCalculation
                    : a == "clamping"       ? ParallelPid::AntiWindup::kClamping
                                            : ParallelPid::AntiWindup::kNone;
  }
  if (n.has("anti_windup_gain")) {
    if (p.anti_windup != ParallelPid::AntiWindup::kBackCalculation)
      n["anti_windup_gain"].fail("only used with anti_windup: back_calculation");
    p.Kb = n["anti_windup_gain"].asDouble();
    if (p.Kb <= 0.0) n["anti_windup_gain"].fail("must be > 0 [1/s]");
  }
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new ParallelPid(p, Ts)); });
}

std::unique_ptr<ReferenceChannel> makeStep(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "time", "offset"});
  StepReference::Params p;
  p.amplitude = n.get("amplitude", 1.0);
  p.time = n.get("time", 0.0);
  p.offset = n.get("offset", 0.0);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new StepReference(p)); });
}

double frequencyOf(const ConfigNode& c) {
  if (c.has("frequency") && c.has("period")) c.fail("give 'frequency' [Hz] or 'period' [s], not both");
  if (c.has("period")) {
    const double T = c["period"].asDouble();
    if (T <= 0) c["period"].fail("must be > 0 [s]");
    return 1.0 / T;
  }
  const double f = c["frequency"].asDouble();
  if (f <= 0) c["frequency"].fail("must be > 0 [Hz]");
  return f;
}

std::unique_ptr<ReferenceChannel> makeSumOfSines(const ConfigNode& n) {
  n.allowKeys({"type", "components", "offset"});
  MultisineReference::Params p;
  const ConfigNode cs = n["components"];
  if (!cs.isSequence() || cs.size() == 0) cs.fail("expected a non-empty list of {amplitude, frequency|period, phase}");
  for (size_t i = 0; i < cs.size(); ++i) {
    const ConfigNode c = cs.at(i);
    c.allowKeys({"amplitude", "frequency", "period", "phase"});
    MultisineReference::Component k;
    k.amplitude = c.get("amplitude", 1.0);
    k.frequency = frequencyOf(c);
    k.phase = c.get("phase", 0.0);
    p.components.push_back(k);
  }
  p.offset = n.get("offset", 0.0);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new MultisineReference(p)); });
}

std::unique_ptr<ReferenceChannel> makeMSequence(const ConfigNode& n) {
  n.allowKeys({"type", "bits", "taps", "hold", "amplitude", "offset", "seed"});
  MSequenceReference::Params p;
  p.bits = n.get("bits", 7);
  if (p.bits < 2 || p.bits > 24) n["bits"].fail("must be in [2, 24]");
  p.taps = n.has("taps") ? n["taps"].asInt() : n.wrap([&] { return MSequenceReference::defaultTaps(p.bits); });
  p.hold = n["hold"].asDouble();
  p.amplitude = n.get("amplitude", 1.0);
  p.offset = n.get("offset", 0.0);
  if (n.has("seed")) {
    const int s = n["seed"].asInt();
    if (s < 1) n["seed"].fail("must be in [1, 2^bits - 1]");
    p.seed = static_cast<std::uint32_t>(s);
  }
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new MSequenceReference(p)); });
}

const bool kRegistered =
    registerPlant("model_car", makeModelCar) && registerPlant("coupled_carts", makeCoupledCarts) &&
    registerPlant("two_inertia", makeTwoInertia) && registerPlant("two_link", makeTwoLink) &&
    registerController("parallel_pid", makeParallelPid) && registerReference("step", makeStep) &&
    registerReference("sum_of_sines", makeSumOfSines) &&
    registerReference("m_sequence", makeMSequence);

}  // namespace
}  // namespace config
}  // namespace fel
