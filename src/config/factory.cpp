// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/factory.hpp"

#include <algorithm>
#include <set>

#include "feedback_error_learning/core/parallel_pid.hpp"

namespace fel {
namespace config {

namespace {

template <typename F>
std::map<std::string, F>& registry() {
  static std::map<std::string, F> r;
  return r;
}

// Names registered more than once (by two blocks in different files): a lookup of such a name
// fails loudly instead of silently using whichever registration ran last.
template <typename F>
std::set<std::string>& duplicates() {
  static std::set<std::string> d;
  return d;
}

template <typename F>
bool add(const std::string& name, F f) {
  if (registry<F>().count(name)) duplicates<F>().insert(name);
  registry<F>()[name] = std::move(f);
  return true;
}

template <typename F>
std::vector<std::string> names() {
  std::vector<std::string> v;
  for (const auto& kv : registry<F>()) v.push_back(kv.first);
  return v;
}

std::string join(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += (s.empty() ? "" : ", ") + x;
  return s;
}

template <typename F>
const F& lookup(const ConfigNode& type_node, const char* what) {
  const std::string t = type_node.asString();
  const auto& r = registry<F>();
  auto it = r.find(t);
  if (it == r.end())
    type_node.fail("unknown " + std::string(what) + " '" + t + "' (expected one of: " + join(names<F>()) + ")");
  if (duplicates<F>().count(t))
    type_node.fail(std::string(what) + " '" + t + "' is registered by two different blocks (a name clash in the build)");
  return it->second;
}

}  // namespace

bool registerPlant(const std::string& type, PlantFactory f) { return add(type, std::move(f)); }
bool registerController(const std::string& type, ControllerFactory f) { return add(type, std::move(f)); }
bool registerReference(const std::string& type, ReferenceFactory f) { return add(type, std::move(f)); }
bool registerLaw(const std::string& id, LawFactory f) { return add(id, std::move(f)); }
std::vector<std::string> plantTypes() { return names<PlantFactory>(); }
std::vector<std::string> controllerTypes() { return names<ControllerFactory>(); }
std::vector<std::string> referenceTypes() { return names<ReferenceFactory>(); }
std::vector<std::string> lawIds() { return names<LawFactory>(); }

// ---------------------------------------------------------------------------------------------
// Shared parsers
// ---------------------------------------------------------------------------------------------
TransferFunction parseTf(const ConfigNode& n) {
  if (n.isScalar()) return TransferFunction::gain(n.asDouble());
  n.allowKeys({"num", "den"});
  const Polynomial num = n["num"].asPolynomial();
  const Polynomial den = n["den"].asPolynomial();
  return n.wrap([&] { return TransferFunction(num, den); });
}

TfMatrix parseTfMatrix(const ConfigNode& n, int broadcast) {
  if (n.isMap() && n.has("diag")) {
    n.allowKeys({"diag"});
    const ConfigNode d = n["diag"];
    std::vector<TransferFunction> e;
    for (size_t i = 0; i < d.size(); ++i) e.push_back(parseTf(d.at(i)));
    if (e.size() == 1 && broadcast > 1) e.assign(static_cast<size_t>(broadcast), e[0]);
    return TfMatrix::diagonal(e);
  }
  if (n.isSequence()) {
    const size_t rows = n.size();
    if (rows == 0) n.fail("empty transfer matrix");
    if (!n.at(0).isSequence()) n.fail("expected a list of rows (each a list of transfer functions)");
    const size_t cols = n.at(0).size();
    TfMatrix m(static_cast<int>(rows), static_cast<int>(cols));
    for (size_t i = 0; i < rows; ++i) {
      const ConfigNode row = n.at(i);
      if (!row.isSequence() || row.size() != cols)
        row.fail("every row needs " + std::to_string(cols) + " entries");
      for (size_t j = 0; j < cols; ++j) m(static_cast<int>(i), static_cast<int>(j)) = parseTf(row.at(j));
    }
    return m;
  }
  const TransferFunction g = parseTf(n);
  if (broadcast > 1) return TfMatrix::diagonal(std::vector<TransferFunction>(static_cast<size_t>(broadcast), g));
  return TfMatrix(g);
}

StateSpace parseSs(const ConfigNode& n) {
  n.allowKeys({"A", "B", "C", "D"});
  StateSpace ss;
  ss.A = n["A"].asMatrix();
  ss.B = n["B"].asMatrix();
  ss.C = n["C"].asMatrix();
  if (ss.C.cols() == 1 && ss.A.rows() > 1) ss.C.transposeInPlace();  // a row given as a flat list
  ss.D = n.has("D") ? n["D"].asMatrix() : Mat::Zero(ss.C.rows(), ss.B.cols());
  n.wrap([&] { ss.validate(); return 0; });
  return ss;
}

Hold parseHold(const ConfigNode& n) {
  if (!n.defined()) return Hold::kZoh;
  return n.asEnum({"zoh", "foh"}) == "foh" ? Hold::kFoh : Hold::kZoh;
}

Integrator parseIntegrator(const ConfigNode& n) {
  if (!n.defined()) return Integrator::kZoh;
  return n.asEnum({"zoh", "rk4"}) == "rk4" ? Integrator::kRk4 : Integrator::kZoh;
}

// ---------------------------------------------------------------------------------------------
// Built-in blocks: the LTI plant, LTI controllers, sine/constant references, fb_only.
// ---------------------------------------------------------------------------------------------
namespace {

std::unique_ptr<Plant> makeLtiPlant(const ConfigNode& n) {
  n.allowKeys({"type", "tf", "ss", "x0", "integrator", "substeps", "disturbance"});
  LtiPlant::Params p;
  if (n.has("tf") == n.has("ss")) n.fail("give exactly one of 'tf' (transfer function) or 'ss' (state space)");
  if (n.has("tf")) {
    const TfMatrix g = parseTfMatrix(n["tf"]);
    if (!g.isStrictlyProper()) n["tf"].fail("the plant must be strictly proper");
    p.ss = g.realizeCompact();  // x0 refers to its states (README "Plants")
  } else {
    p.ss = parseSs(n["ss"]);
  }
  if (n.has("x0")) p.x0 = n["x0"].asVector();
  p.integrator = parseIntegrator(n.optional("integrator"));
  p.substeps = n.get("substeps", 1);
  return n.wrap([&] { return std::unique_ptr<Plant>(new LtiPlant(p)); });
}

std::unique_ptr<FeedbackController> makeTfController(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "K", "derivative_gain", "discretization"});
  LtiController::Params p;
  p.K = parseTfMatrix(n["K"], m);
  p.hold = parseHold(n.optional("discretization"));
  if (n.has("derivative_gain")) {
    const Mat kd = n["derivative_gain"].asMatrix();
    p.rate_gain = kd.size() == 1 ? Mat(Mat::Identity(p.K.rows(), p.K.cols()) * kd(0, 0)) : kd;
  }
  p.name = "tf";
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

std::unique_ptr<FeedbackController> makeStaticGain(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "K", "derivative_gain"});
  Mat K = n["K"].asMatrix();
  if (K.size() == 1 && m > 1) K = Mat::Identity(m, m) * K(0, 0);
  LtiController::Params p;
  p.K = TfMatrix::gain(K);
  if (n.has("derivative_gain")) {
    const Mat kd = n["derivative_gain"].asMatrix();
    p.rate_gain = kd.size() == 1 ? Mat(Mat::Identity(p.K.rows(), p.K.cols()) * kd(0, 0)) : kd;
  }
  p.name = "static_gain";
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

// PD with approximate derivative K_p + K_d s/(tau s + 1) = ((K_p tau + K_d) s + K_p)/(tau s + 1).
std::unique_ptr<FeedbackController> makePd(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Kd", "tau", "discretization"});
  const double kp = n["Kp"].asDouble(), kd = n["Kd"].asDouble(), tau = n.get("tau", 0.01);
  if (tau <= 0.0) n["tau"].fail("must be > 0 [s] (approximate derivative s/(tau s + 1))");
  const TransferFunction g(Polynomial({kp * tau + kd, kp}), Polynomial({tau, 1.0}));
  LtiController::Params p;
  p.K = TfMatrix::diagonal(std::vector<TransferFunction>(static_cast<size_t>(m), g));
  p.name = "pd";
  p.hold = parseHold(n.optional("discretization"));
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

// PI K_p + K_i / s.
std::unique_ptr<FeedbackController> makePi(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Ki", "discretization"});
  const double kp = n["Kp"].asDouble(), ki = n["Ki"].asDouble();
  const TransferFunction g(Polynomial({kp, ki}), Polynomial({1.0, 0.0}));
  LtiController::Params p;
  p.K = TfMatrix::diagonal(std::vector<TransferFunction>(static_cast<size_t>(m), g));
  p.name = "pi";
  p.hold = parseHold(n.optional("discretization"));
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

std::unique_ptr<ReferenceChannel> makeSine(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "frequency", "period", "phase", "offset"});
  SineReference::Params p;
  p.amplitude = n.get("amplitude", 1.0);
  if (n.has("frequency") && n.has("period")) n.fail("give 'frequency' [Hz] or 'period' [s], not both");
  if (n.has("period")) {
    const double T = n["period"].asDouble();
    if (T <= 0) n["period"].fail("must be > 0 [s]");
    p.frequency = 1.0 / T;
  } else {
    p.frequency = n.get("frequency", 1.0);
  }
  p.phase = n.get("phase", 0.0);
  p.offset = n.get("offset", 0.0);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new SineReference(p)); });
}

std::unique_ptr<ReferenceChannel> makeConstant(const ConfigNode& n) {
  n.allowKeys({"type", "value"});
  return std::make_unique<ConstantReference>(n.get("value", 0.0));
}

std::unique_ptr<LearningLaw> makeFbOnly(const ConfigNode& n, const LawContext& c) {
  n.allowKeys({"use_prefilter"});
  return std::make_unique<FbOnlyLaw>(c.channels, c.inputs, n.get("use_prefilter", true));
}

const bool kRegistered = registerPlant("lti", makeLtiPlant) &&
                         registerController("tf", makeTfController) &&
                         registerController("static_gain", makeStaticGain) &&
                         registerController("pd", makePd) && registerController("pi", makePi) &&
                         registerReference("sine", makeSine) &&
                         registerReference("constant", makeConstant) &&
                         registerLaw("fb_only", makeFbOnly);

}  // namespace

// ---------------------------------------------------------------------------------------------
// Sections
// ---------------------------------------------------------------------------------------------
std::unique_ptr<Plant> makePlant(const ConfigNode& n) {
  (void)kRegistered;
  std::unique_ptr<Plant> plant = lookup<PlantFactory>(n["type"], "plant type")(n);
  // plant.disturbance: an additive input disturbance d(t), one reference channel per plant input
  // (the same forms as the reference section). A plant factory that parses its own disturbance
  // keeps it.
  if (n.has("disturbance") && !plant->hasInputDisturbance()) {
    const ConfigNode dn = n["disturbance"];
    const Reference d = makeReference(dn);
    if (d.size() != plant->numInputs())
      dn.fail("has " + std::to_string(d.size()) + " channels, the plant has " +
              std::to_string(plant->numInputs()) + " inputs (use channels: [...])");
    plant->setInputDisturbance([d](double t) { return d.sample(t).r; });
  }
  return plant;
}

std::unique_ptr<FeedbackController> makeController(const ConfigNode& n, double Ts, int channels) {
  if (!n.has("disturbance_observer"))
    return lookup<ControllerFactory>(n["type"], "controller type")(n, Ts, channels);
  // feedback_controller.disturbance_observer wraps the controller described by the other keys.
  const ConfigNode dn = n["disturbance_observer"];
  dn.allowKeys({"nominal", "cutoff", "order"});
  YAML::Node inner_yaml = YAML::Clone(n.yaml());
  inner_yaml.remove("disturbance_observer");
  const ConfigNode inner(inner_yaml, n.path());
  std::unique_ptr<FeedbackController> c = lookup<ControllerFactory>(inner["type"], "controller type")(inner, Ts, channels);
  DisturbanceObserver::Params p;
  const TfMatrix nominal = parseTfMatrix(dn["nominal"]);
  if (nominal.rows() != nominal.cols()) dn["nominal"].fail("expected one transfer function or {diag: [...]}");
  for (int i = 0; i < nominal.rows(); ++i) {
    for (int j = 0; j < nominal.cols(); ++j)
      if (i != j && !nominal(i, j).num().isZero()) dn["nominal"].fail("must be diagonal (one SISO nominal model per channel)");
    p.nominal.push_back(nominal(i, i));
  }
  p.cutoff = dn["cutoff"].asDouble();
  p.order = dn.get("order", 0);
  return dn.wrap([&] { return std::unique_ptr<FeedbackController>(new DisturbanceObserver(p, std::move(c), Ts)); });
}

Reference makeReference(const ConfigNode& n) {
  std::vector<std::unique_ptr<ReferenceChannel>> ch;
  if (n.has("channels")) {
    n.allowKeys({"channels"});
    const ConfigNode c = n["channels"];
    if (!c.isSequence() || c.size() == 0) c.fail("expected a non-empty list of channels");
    for (size_t i = 0; i < c.size(); ++i) {
      const ConfigNode ci = c.at(i);
      ch.push_back(lookup<ReferenceFactory>(ci["type"], "reference type")(ci));
    }
  } else {
    ch.push_back(lookup<ReferenceFactory>(n["type"], "reference type")(n));
  }
  return Reference(std::move(ch));
}

Compensator makeCompensator(const ConfigNode& n, const LawContext& ctx_in) {
  n.allowKeys({"prefilter", "law", "learning_enabled", "laws", "parameter_dir", "status_decimation"});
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
      const auto& f = lookup<LawFactory>(ConfigNode(YAML::Node(id), laws.path() + "." + id), "law");
      comp.addLaw(ln.wrap([&] { return f(ConfigNode(ln.defined() ? ln.yaml() : YAML::Node(YAML::NodeType::Map), ln.path()), ctx); }));
      has_fb_only = has_fb_only || id == "fb_only";
    }
  }
  if (!has_fb_only) comp.addLaw(registry<LawFactory>().at("fb_only")(ConfigNode(YAML::Node(YAML::NodeType::Map), "compensator.laws.fb_only"), ctx));
  const std::string law = n.get("law", "fb_only");
  if (!comp.hasLaw(law))
    n["law"].fail("law '" + law + "' is not configured under compensator.laws (configured: " + join(comp.lawIds()) + ")");
  comp.activate(law);
  comp.setLearningEnabled(n.get("learning_enabled", true));
  return comp;
}

SimulationParams makeSimulationParams(const ConfigNode& n) {
  n.allowKeys({"Ts", "horizon", "mode", "decimation", "divergence_bound", "events", "metrics",
               "realtime", "lockstep", "description", "thesis", "save_parameters", "record_history"});
  SimulationParams p;
  p.Ts = n.get("Ts", 1e-3);
  p.horizon = n["horizon"].asDouble();
  p.divergence_bound = n.get("divergence_bound", 1e8);
  p.record_history = n.get("record_history", true);
  const ConfigNode ev = n.optional("events");
  if (ev.defined()) {
    if (!ev.isSequence()) ev.fail("expected a list of events");
    for (size_t i = 0; i < ev.size(); ++i) {
      const ConfigNode e = ev.at(i);
      e.allowKeys({"t", "plant_parameter", "value", "law", "reset", "learning_enabled", "reset_law"});
      ScheduledEvent s;
      s.t = e["t"].asDouble();
      const int kinds = e.has("plant_parameter") + e.has("law") + e.has("learning_enabled") + e.has("reset_law");
      if (kinds != 1) e.fail("give exactly one of plant_parameter (with value), law, learning_enabled, reset_law");
      if (e.has("plant_parameter")) {
        s.kind = ScheduledEvent::Kind::kPlantParameter;
        s.name = e["plant_parameter"].asString();
        s.value = e["value"].asDouble();
      } else if (e.has("law")) {
        s.kind = ScheduledEvent::Kind::kSwitchLaw;
        s.name = e["law"].asString();
        s.reset = e.get("reset", false);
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
      s.signal = m.get("signal", "e");
      s.channel = m.get("channel", -1);
      s.from = m.get("from", 0.0);
      s.to = m.get("to", -1.0);
      s.band = m.get("band", 0.0);
      s.scale = m.get("scale", 1.0);
      p.metrics.push_back(s);
    }
  } else if (p.record_history) {
    // Defaults: Noguchi's ||e||_{L2,[0,T]}, the RMS over the last 10 % and the max |e|.
    p.metrics.push_back({"l2_e", MetricSpec::Kind::kL2, "e", -1, 0.0, -1.0, 0.0});
    p.metrics.push_back({"rms_e_last10pct", MetricSpec::Kind::kRms, "e", -1, 0.9 * p.horizon, -1.0, 0.0});
    p.metrics.push_back({"max_abs_e", MetricSpec::Kind::kMaxAbs, "e", -1, 0.0, -1.0, 0.0});
  }
  n.wrap([&] { p.validate(); return 0; });
  return p;
}

Simulation Experiment::makeSimulation() const {
  return Simulation(sim, plant->clone(), reference, controller->clone(), compensator);
}

Experiment loadExperiment(const YAML::Node& root_yaml, const std::string& name) {
  const ConfigNode root(root_yaml, "");
  if (!root.isMap()) root.fail("an experiment file must be a map with keys simulation, plant, reference, feedback_controller, compensator");
  root.allowKeys({"simulation", "plant", "reference", "feedback_controller", "compensator",
                  "recorder", "description", "thesis", "claim"});
  Experiment ex;
  ex.name = name;
  ex.yaml = YAML::Clone(root_yaml);
  const ConfigNode sim = root["simulation"];
  ex.sim = makeSimulationParams(sim);
  ex.mode = sim.has("mode") ? sim["mode"].asEnum({"lockstep", "realtime"}) : "lockstep";
  ex.decimation = sim.get("decimation", 1);
  if (ex.decimation < 1) sim["decimation"].fail("must be >= 1");
  ex.plant = makePlant(root["plant"]);
  ex.reference = makeReference(root["reference"]);
  const int m = ex.plant->numOutputs();
  if (ex.reference.size() != m)
    root["reference"].fail("has " + std::to_string(ex.reference.size()) + " channels, the plant has " +
                           std::to_string(m) + " outputs");
  ex.controller = makeController(root["feedback_controller"], ex.sim.Ts, m);
  if (ex.controller->numInputs() != m || ex.controller->numOutputs() != ex.plant->numInputs())
    root["feedback_controller"].fail(
        "is " + std::to_string(ex.controller->numOutputs()) + "x" + std::to_string(ex.controller->numInputs()) +
        ", the plant needs " + std::to_string(ex.plant->numInputs()) + "x" + std::to_string(m));
  LawContext ctx;
  ctx.Ts = ex.sim.Ts;
  ctx.channels = m;
  ctx.inputs = ex.plant->numInputs();
  ctx.plant = ex.plant.get();
  ctx.controller = ex.controller.get();
  ctx.reference = &ex.reference;
  ctx.plant_cfg = root["plant"];
  ctx.controller_cfg = root["feedback_controller"];
  ctx.reference_cfg = root["reference"];
  ex.compensator = makeCompensator(root.has("compensator") ? root["compensator"] : ConfigNode(YAML::Node(YAML::NodeType::Map), "compensator"), ctx);
  // Events must name things that exist: check them now, not at t.
  for (size_t i = 0; i < ex.sim.events.size(); ++i) {
    const auto& e = ex.sim.events[i];
    const ConfigNode en = sim["events"].at(i);
    if (e.kind == ScheduledEvent::Kind::kPlantParameter) {
      en.wrap([&] { auto p = ex.plant->clone(); p->setParameter(e.name, e.value); return 0; });
    } else if ((e.kind == ScheduledEvent::Kind::kSwitchLaw || e.kind == ScheduledEvent::Kind::kResetLaw) &&
               !ex.compensator.hasLaw(e.name)) {
      en.fail("law '" + e.name + "' is not configured under compensator.laws");
    }
  }
  return ex;
}

}  // namespace config
}  // namespace fel
