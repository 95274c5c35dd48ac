// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/experiment.hpp"

#include <cstdio>

#include "feedback_error_learning/config/guard.hpp"
#include "feedback_error_learning/config/io/run_size.hpp"
#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/core/controllers/parallel_pid.hpp"
#include "feedback_error_learning/core/controllers/disturbance_observer.hpp"
#include "feedback_error_learning/core/plants/measurement_noise.hpp"
#include "feedback_error_learning/core/sim/continuous_loop.hpp"

namespace fel {
namespace config {

std::unique_ptr<Plant> makePlant(const ConfigNode& n) {
  std::unique_ptr<Plant> plant = plantFactory(n["type"])(n);
  // plant.disturbance: an additive input disturbance d(t), one reference channel per plant input
  // (the same forms as the reference section). A plant factory that parses its own disturbance
  // keeps it.
  if (n.has("disturbance") && !plant->hasInputDisturbance()) {
    const ConfigNode dn = n["disturbance"];
    const Reference d = makeReference(dn);
    if (d.size() != plant->numInputs())
      dn.fail("has " + std::to_string(d.size()) + " channels, the plant has " +
              std::to_string(plant->numInputs()) + " inputs (use channels: [...])");
    plant->setInputDisturbance([d, s = ReferenceSample()](double t, Vec& v) mutable {
      d.sampleInto(t, s);
      v = s.r;
    });
  }
  // plant.measurement_noise: {std: number or one per output, seed}: white Gaussian sensor noise
  // on y (measurement_noise.hpp), in the plant itself so that the ROS graph and fel_sim agree.
  if (n.has("measurement_noise")) {
    const ConfigNode mn = n["measurement_noise"];
    mn.allowKeys({"std", "seed"});
    if (!mn.has("std")) mn.fail("needs 'std' (one number, or one per plant output)");
    MeasurementNoiseParams p;
    const int m = plant->numOutputs();
    const ConfigNode sn = mn["std"];
    p.std = sn.isSequence() ? sn.asVector() : Vec(Vec::Constant(m, sn.asDouble()));
    const int seed = mn.get("seed", 1);
    if (seed < 0) mn["seed"].fail("must be >= 0");
    p.seed = static_cast<std::uint64_t>(seed);
    mn.wrap([&] { p.validate(m); return 0; });
    plant = std::make_unique<NoisyOutputPlant>(std::move(plant), p);
  }
  return plant;
}

std::unique_ptr<FeedbackController> makeController(const ConfigNode& n, double Ts, int channels) {
  if (!n.has("disturbance_observer"))
    return controllerFactory(n["type"])(n, Ts, channels);
  // feedback_controller.disturbance_observer wraps the controller described by the other keys.
  const ConfigNode dn = n["disturbance_observer"];
  dn.allowKeys({"nominal", "cutoff", "order"});
  YAML::Node inner_yaml = YAML::Clone(n.yaml());
  inner_yaml.remove("disturbance_observer");
  const ConfigNode inner(inner_yaml, n.path());
  std::unique_ptr<FeedbackController> c = controllerFactory(inner["type"])(inner, Ts, channels);
  DisturbanceObserver::Params p;
  const TfMatrix nominal = parseTfMatrix(dn["nominal"]);
  if (nominal.rows() != nominal.cols()) dn["nominal"].fail("expected one transfer function or {diag: [...]}");
  for (int i = 0; i < nominal.rows(); ++i) {
    for (int j = 0; j < nominal.cols(); ++j)
      if (i != j && !nominal(i, j).num().isZero()) dn["nominal"].fail("must be diagonal (one SISO nominal model per channel)");
    p.nominal.push_back(nominal(i, i));
  }
  p.cutoff = dn["cutoff"].asDouble();
  p.order = dn.get("order", p.order);
  return dn.wrap([&] { return std::unique_ptr<FeedbackController>(new DisturbanceObserver(p, std::move(c), Ts)); });
}

std::unique_ptr<FeedbackController> makeControllerFor(const ConfigNode& n, double Ts, const Plant& plant) {
  const int m = plant.numOutputs(), inputs = plant.numInputs();
  auto c = makeController(n, Ts, m);
  if (c->numInputs() != m || c->numOutputs() != inputs)
    n.fail("is " + std::to_string(c->numOutputs()) + "x" + std::to_string(c->numInputs()) +
           ", the plant needs " + std::to_string(inputs) + "x" + std::to_string(m));
  return c;
}

int parseDecimation(const ConfigNode& sim) {
  const int d = sim.get("decimation", 1);
  if (d < 1) sim["decimation"].fail("must be >= 1");
  return d;
}

void checkEvents(const ConfigNode& simn, const SimulationParams& sim, const Plant& plant,
                 const Compensator* compensator, const FeedbackController* controller) {
  for (size_t i = 0; i < sim.events.size(); ++i) {
    const auto& e = sim.events[i];
    const ConfigNode en = simn["events"].at(i);
    if (e.kind == ScheduledEvent::Kind::kPlantParameter) {
      en.wrap([&] { auto p = plant.clone(); p->setParameter(e.name, e.value); return 0; });
    } else if (e.kind == ScheduledEvent::Kind::kLawParameter && compensator != nullptr) {
      const ConfigNode ln = en["law_parameter"];
      if (!compensator->hasLaw(e.law)) ln["law"].fail("law '" + e.law + "' is not configured under compensator.laws");
      ln.wrap([&] {  // on a copy: the law's own rules, keyed by the gain's name
        auto l = compensator->law(e.law).clone();
        l->setGain(e.name, e.value);
        return 0;
      });
    } else if (e.kind == ScheduledEvent::Kind::kControllerParameter && controller != nullptr) {
      en.wrap([&] { auto c = controller->clone(); c->setGain(e.name, e.value); return 0; });
    } else if (compensator != nullptr &&
               (e.kind == ScheduledEvent::Kind::kSwitchLaw || e.kind == ScheduledEvent::Kind::kResetLaw) &&
               !compensator->hasLaw(e.name)) {
      en.fail("law '" + e.name + "' is not configured under compensator.laws");
    }
  }
}

YAML::Node eventYaml(const ScheduledEvent& e, const std::string& source) {
  auto num = [](double v) {
    char b[40];
    std::snprintf(b, sizeof b, "%.17g", v);
    return YAML::Node(std::string(b));
  };
  auto str = [](const std::string& v) {
    YAML::Node n(v);
    n.SetTag("!");  // stays a string in summary.json
    return n;
  };
  YAML::Node y(YAML::NodeType::Map);
  y["t"] = num(e.t);
  switch (e.kind) {
    case ScheduledEvent::Kind::kPlantParameter:
      y["plant_parameter"] = str(e.name);
      y["value"] = num(e.value);
      break;
    case ScheduledEvent::Kind::kControllerParameter:
      y["controller_parameter"] = str(e.name);
      y["value"] = num(e.value);
      break;
    case ScheduledEvent::Kind::kLawParameter: {
      YAML::Node lp(YAML::NodeType::Map);
      lp["law"] = str(e.law);
      lp["name"] = str(e.name);
      lp["value"] = num(e.value);
      y["law_parameter"] = lp;
      break;
    }
    case ScheduledEvent::Kind::kSwitchLaw:
      y["law"] = str(e.name);
      y["reset"] = YAML::Node(e.reset ? "true" : "false");
      break;
    case ScheduledEvent::Kind::kLearningEnabled:
      y["learning_enabled"] = YAML::Node(e.value != 0.0 ? "true" : "false");
      break;
    case ScheduledEvent::Kind::kResetLaw:
      y["reset_law"] = str(e.name);
      break;
  }
  if (!source.empty()) y["source"] = str(source);
  return y;
}

Reference makeReference(const ConfigNode& n) {
  std::vector<std::unique_ptr<ReferenceChannel>> ch;
  if (n.has("channels")) {
    n.allowKeys({"channels"});
    const ConfigNode c = n["channels"];
    if (!c.isSequence() || c.size() == 0) c.fail("expected a non-empty list of channels");
    for (size_t i = 0; i < c.size(); ++i) {
      const ConfigNode ci = c.at(i);
      ch.push_back(referenceFactory(ci["type"])(ci));
    }
  } else {
    ch.push_back(referenceFactory(n["type"])(n));
  }
  return Reference(std::move(ch));
}

Compensator makeCompensator(const ConfigNode& n, const LawContext& ctx_in) {
  n.allowKeys({"prefilter", "law", "learning_enabled", "laws", "guard", "parameter_dir", "status_decimation",
               "checkpoint"});
  Prefilter::Params pp;
  if (n.has("prefilter")) {
    const ConfigNode pf = n["prefilter"];
    if (pf.isSequence() && pf.size() > 0 && pf.at(0).isSequence()) {
      for (size_t i = 0; i < pf.size(); ++i) pp.L.push_back(pf.at(i).asPolynomial());
    } else {
      pp.L.assign(static_cast<size_t>(ctx_in.channels), pf.asPolynomial());
    }
    if (static_cast<int>(pp.L.size()) != ctx_in.channels)
      pf.fail("has " + std::to_string(pp.L.size()) + " channels, the plant has " +
              std::to_string(ctx_in.channels) + " outputs");
  } else {
    pp.L.assign(static_cast<size_t>(ctx_in.channels), Polynomial::constant(1.0));
  }
  Prefilter pre = n.optional("prefilter").wrap([&] { return Prefilter(pp, ctx_in.Ts); });
  Compensator comp(pre, ctx_in.inputs);
  LawContext ctx = ctx_in;
  ctx.prefilter = &comp.prefilter();
  const ConfigNode laws = n.optional("laws");
  bool has_fb_only = false;
  if (laws.defined()) {
    if (!laws.isMap()) laws.fail("expected a map from law id to its parameters");
    for (const auto& id : laws.keys()) {
      const ConfigNode ln = laws.optional(id);
      const auto& f = lawFactory(ConfigNode(YAML::Node(id), laws.path() + "." + id));
      comp.addLaw(ln.wrap([&] { return f(ConfigNode(ln.defined() ? ln.yaml() : YAML::Node(YAML::NodeType::Map), ln.path()), ctx); }));
      has_fb_only = has_fb_only || id == "fb_only";
    }
  }
  if (!has_fb_only) comp.addLaw(lawFactory(ConfigNode(YAML::Node("fb_only"), "compensator.laws"))(ConfigNode(YAML::Node(YAML::NodeType::Map), "compensator.laws.fb_only"), ctx));
  const std::string law = n.get("law", "fb_only");
  if (!comp.hasLaw(law))
    n["law"].fail("law '" + law + "' is not configured under compensator.laws (configured: " + joinNames(comp.lawIds()) + ")");
  comp.activate(law);
  comp.setLearningEnabled(n.get("learning_enabled", true));
  comp.setGuard(parseGuard(n.optional("guard")));
  return comp;
}

SimulationParams makeSimulationParams(const ConfigNode& n) {
  n.allowKeys({"Ts", "horizon", "mode", "decimation", "divergence_bound", "events", "metrics",
               "realtime", "lockstep", "description", "thesis", "save_parameters", "record_history",
               "integrator", "continuous", "clock_decimation"});
  SimulationParams p;
  if (n.has("integrator"))
    p.integrator = n.wrap([&] { return SimulationParams::parseIntegrator(n["integrator"].asString()); });
  const ConfigNode cn = n.optional("continuous");
  if (cn.defined()) {
    cn.allowKeys({"stepper", "rel_tol", "abs_tol", "stiff_above", "max_step", "max_steps_per_sample"});
    ContinuousParams& c = p.continuous;
    if (cn.has("stepper")) c.stepper = cn.wrap([&] { return ContinuousParams::parseStepper(cn["stepper"].asString()); });
    c.rel_tol = cn.get("rel_tol", c.rel_tol);
    c.abs_tol = cn.get("abs_tol", c.abs_tol);
    c.stiff_above = cn.get("stiff_above", c.stiff_above);
    c.max_step = cn.get("max_step", c.max_step);
    c.max_steps_per_sample = cn.get("max_steps_per_sample", c.max_steps_per_sample);
    cn.wrap([&] { c.validate(); return 0; });
  }
  p.Ts = n.get("Ts", p.Ts);
  p.horizon = n["horizon"].asDouble();
  p.divergence_bound = n.get("divergence_bound", p.divergence_bound);
  p.record_history = n.get("record_history", p.record_history);
  const ConfigNode ev = n.optional("events");
  if (ev.defined()) {
    if (!ev.isSequence()) ev.fail("expected a list of events");
    for (size_t i = 0; i < ev.size(); ++i) {
      const ConfigNode e = ev.at(i);
      e.allowKeys({"t", "plant_parameter", "value", "law", "reset", "learning_enabled", "reset_law",
                   "law_parameter", "controller_parameter", "source"});
      ScheduledEvent s;
      s.t = e["t"].asDouble();
      const int kinds = e.has("plant_parameter") + e.has("law") + e.has("learning_enabled") + e.has("reset_law") +
                        e.has("law_parameter") + e.has("controller_parameter");
      if (kinds != 1)
        e.fail("give exactly one of plant_parameter (with value), law, learning_enabled, reset_law, "
               "law_parameter ({law, name, value}), controller_parameter (with value)");
      if (e.has("law_parameter")) {
        const ConfigNode lp = e["law_parameter"];
        lp.allowKeys({"law", "name", "value"});
        s.kind = ScheduledEvent::Kind::kLawParameter;
        s.law = lp["law"].asString();
        s.name = lp["name"].asString();
        s.value = lp["value"].asDouble();
      } else if (e.has("controller_parameter")) {
        s.kind = ScheduledEvent::Kind::kControllerParameter;
        s.name = e["controller_parameter"].asString();
        s.value = e["value"].asDouble();
      } else if (e.has("plant_parameter")) {
        s.kind = ScheduledEvent::Kind::kPlantParameter;
        s.name = e["plant_parameter"].asString();
        s.value = e["value"].asDouble();
      } else if (e.has("law")) {
        s.kind = ScheduledEvent::Kind::kSwitchLaw;
        s.name = e["law"].asString();
        s.reset = e.get("reset", s.reset);
      } else if (e.has("learning_enabled")) {
        s.kind = ScheduledEvent::Kind::kLearningEnabled;
        s.value = e["learning_enabled"].asBool() ? 1.0 : 0.0;
      } else {
        s.kind = ScheduledEvent::Kind::kResetLaw;
        s.name = e["reset_law"].asString();
      }
      p.events.push_back(s);
    }
  }
  const ConfigNode ms = n.optional("metrics");
  if (ms.defined()) {
    if (!ms.isSequence()) ms.fail("expected a list of metrics");
    for (size_t i = 0; i < ms.size(); ++i) {
      const ConfigNode m = ms.at(i);
      m.allowKeys({"name", "kind", "signal", "channel", "from", "to", "band", "scale"});
      MetricSpec s;
      s.name = m["name"].asString();
      s.kind = m["kind"].wrap([&] { return MetricSpec::parseKind(m["kind"].asString()); });
      s.signal = m.get("signal", s.signal.c_str());
      s.channel = m.get("channel", s.channel);
      s.from = m.get("from", s.from);
      s.to = m.get("to", s.to);
      s.band = m.get("band", s.band);
      s.scale = m.get("scale", s.scale);
      p.metrics.push_back(s);
    }
  } else if (p.record_history) {
    // Defaults: Noguchi's ||e||_{L2,[0,T]}, the RMS over the last 10 % and the max |e|.
    p.metrics.push_back({"l2_e", MetricSpec::Kind::kL2, "e", -1, 0.0, -1.0, 0.0});
    p.metrics.push_back({"rms_e_last10pct", MetricSpec::Kind::kRms, "e", -1, 0.9 * p.horizon, -1.0, 0.0});
    p.metrics.push_back({"max_abs_e", MetricSpec::Kind::kMaxAbs, "e", -1, 0.0, -1.0, 0.0});
  }
  try {
    p.validate();
  } catch (const fel::Error& e) {
    // The core names its key as "simulation.<key>: ..." (it is also used without the config
    // layer); keep that key as the error's path.
    const std::string w = e.what();
    const auto colon = w.find(": ");
    if (w.rfind("simulation.", 0) == 0 && colon != std::string::npos)
      throw ConfigError(w.substr(0, colon), w.substr(colon + 2));
    n.fail(w);
  }
  return p;
}

Simulation Experiment::makeSimulation() const {
  return Simulation(sim, plant->clone(), reference, controller->clone(), compensator);
}

Experiment loadExperiment(const YAML::Node& root_yaml, const std::string& name) {
  const ConfigNode root(root_yaml, "");
  if (!root.isMap()) root.fail("an experiment file must be a map with keys simulation, plant, reference, feedback_controller, compensator");
  root.allowKeys({"simulation", "plant", "reference", "feedback_controller", "compensator",
                  "recorder", "visualizer", "description", "thesis", "claim"});
  Experiment ex;
  ex.name = name;
  ex.yaml = YAML::Clone(root_yaml);
  const ConfigNode sim = root["simulation"];
  ex.sim = makeSimulationParams(sim);
  ex.mode = sim.has("mode") ? sim["mode"].asEnum({"lockstep", "realtime"}) : "lockstep";
  ex.decimation = parseDecimation(sim);
  ex.plant = makePlant(root["plant"]);
  {  // the histories are reserved when the simulation is made: refuse them before
    RunSize rs;
    rs.steps = ex.sim.numSteps();
    rs.channels = ex.plant->numOutputs();
    rs.inputs = ex.plant->numInputs();
    rs.history = ex.sim.record_history;
    rs.trace = false;
    checkRunSize(rs, "");
  }
  ex.reference = makeReference(root["reference"]);
  const int m = ex.plant->numOutputs();
  if (ex.reference.size() != m)
    root["reference"].fail("has " + std::to_string(ex.reference.size()) + " channels, the plant has " +
                           std::to_string(m) + " outputs");
  ex.controller = makeControllerFor(root["feedback_controller"], ex.sim.Ts, *ex.plant);
  LawContext ctx;
  ctx.Ts = ex.sim.Ts;
  ctx.channels = m;
  ctx.inputs = ex.plant->numInputs();
  ctx.plant = ex.plant.get();
  ctx.controller = ex.controller.get();
  ctx.reference = &ex.reference;
  ex.compensator = makeCompensator(root.has("compensator") ? root["compensator"] : ConfigNode(YAML::Node(YAML::NodeType::Map), "compensator"), ctx);
  checkEvents(sim, ex.sim, *ex.plant, &ex.compensator, ex.controller.get());
  if (ex.sim.integrator == SimulationParams::Integrator::kContinuous)
    sim.wrap([&] {
      ContinuousLoop::checkSupport(*ex.plant, *ex.controller, ex.compensator, ex.sim.events);
      return 0;
    });
  return ex;
}

}  // namespace config
}  // namespace fel
