// SPDX-License-Identifier: BSD-3-Clause
// YAML for the blocks of Morita (2022): plant `dc_servo`, controllers `pole_placement_pid` and
// `pid`, laws `nn_online`, `nn_offline`, `nn_integrated`, `nn_cascade`. Keys: README.md
// ("Morita servo").
#include <cmath>

#include "feedback_error_learning/config/factory.hpp"
#include "feedback_error_learning/config/outputs.hpp"
#include "feedback_error_learning/core/dc_servo.hpp"
#include "feedback_error_learning/core/nn_laws.hpp"
#include "feedback_error_learning/core/pid.hpp"

namespace fel {
namespace config {
namespace {

constexpr double kPi = 3.14159265358979323846;

// D(t) = offset + amplitude sin(omega t + phase) for t >= start (0 before).
InputDisturbance parseSineDisturbance(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "omega", "frequency", "phase", "offset", "start"});
  if (n.has("type") && n["type"].asEnum({"sine"}) != "sine") n["type"].fail("expected sine");
  const double a = n.get("amplitude", 0.0);
  if (n.has("omega") == n.has("frequency")) n.fail("give exactly one of 'omega' [rad/s] or 'frequency' [Hz]");
  const double w = n.has("omega") ? n["omega"].asDouble() : 2.0 * kPi * n["frequency"].asDouble();
  const double ph = n.get("phase", 0.0), off = n.get("offset", 0.0), t0 = n.get("start", 0.0);
  if (!std::isfinite(a) || !std::isfinite(w)) n.fail("amplitude and omega must be finite");
  return [a, w, ph, off, t0](double t) {
    Vec d(1);
    d(0) = t >= t0 ? off + a * std::sin(w * t + ph) : 0.0;
    return d;
  };
}

std::unique_ptr<Plant> makeDcServo(const ConfigNode& n) {
  n.allowKeys({"type", "K_t", "R25", "J_M", "J_L", "J_L_ratio", "alpha_cu", "tau_h",
               "ambient_temperature", "target_temperature", "amplifier_gain", "voltage_limit",
               "theta0", "omega0", "substeps", "disturbance"});
  DcServoPlant::Params p;
  p.K_t = n.get("K_t", p.K_t);
  p.R25 = n.get("R25", p.R25);
  p.J_M = n.get("J_M", p.J_M);
  if (n.has("J_L") && n.has("J_L_ratio")) n.fail("give 'J_L' [kg m^2] or 'J_L_ratio' (J_L / J_M), not both");
  p.J_L = n.has("J_L_ratio") ? n["J_L_ratio"].asDouble() * p.J_M : n.get("J_L", p.J_M);
  p.alpha_cu = n.get("alpha_cu", p.alpha_cu);
  p.tau_h = n.get("tau_h", p.tau_h);
  p.ambient_temperature = n.get("ambient_temperature", p.ambient_temperature);
  p.target_temperature = n.get("target_temperature", p.ambient_temperature);
  p.amplifier_gain = n.get("amplifier_gain", p.amplifier_gain);
  p.voltage_limit = n.get("voltage_limit", p.voltage_limit);
  p.theta0 = n.get("theta0", 0.0);
  p.omega0 = n.get("omega0", 0.0);
  p.substeps = n.get("substeps", 1);
  auto plant = n.wrap([&] { return std::make_unique<DcServoPlant>(p); });
  if (n.has("disturbance")) plant->setInputDisturbance(parseSineDisturbance(n["disturbance"]));
  return plant;
}

PidController::Params pidOptions(const ConfigNode& n) {
  PidController::Params p;
  const std::string integ = n.has("integral") ? n["integral"].asEnum({"forward", "backward", "trapezoidal"}) : "forward";
  p.integral = integ == "backward" ? PidController::Integral::kBackward
               : integ == "trapezoidal" ? PidController::Integral::kTrapezoidal
                                        : PidController::Integral::kForward;
  const std::string der = n.has("derivative") ? n["derivative"].asEnum({"backward", "filtered", "rate"}) : "backward";
  p.derivative = der == "filtered" ? PidController::Derivative::kFiltered
                 : der == "rate"   ? PidController::Derivative::kRate
                                   : PidController::Derivative::kBackward;
  p.tau = n.get("tau", 0.0);
  return p;
}

std::unique_ptr<FeedbackController> makePid(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Ki", "Kd", "integral", "derivative", "tau"});
  if (m != 1) n.fail("pid is single-channel, the plant has " + std::to_string(m) + " outputs");
  PidController::Params p = pidOptions(n);
  p.gains.Kp = n["Kp"].asDouble();
  p.gains.Ki = n.get("Ki", 0.0);
  p.gains.Kd = n.get("Kd", 0.0);
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new PidController(p, Ts)); });
}

// Morita (2.56)-(2.58) for P = A/(s(Bs+1)); A, B given or from K_t, R, J (A = 1/K_t, B = JR/K_t^2).
std::unique_ptr<FeedbackController> makePolePlacementPid(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "A", "B", "K_t", "R", "J", "alpha", "zeta", "omega_n", "integral",
               "derivative", "tau"});
  if (m != 1) n.fail("pole_placement_pid is single-channel, the plant has " + std::to_string(m) + " outputs");
  double A, B;
  if (n.has("A") || n.has("B")) {
    if (n.has("K_t") || n.has("R") || n.has("J")) n.fail("give either A, B or K_t, R, J, not both");
    A = n["A"].asDouble();
    B = n["B"].asDouble();
  } else {
    const double kt = n["K_t"].asDouble(), R = n["R"].asDouble(), J = n["J"].asDouble();
    if (!(kt > 0)) n["K_t"].fail("must be > 0 [N m/A]");
    if (!(R > 0)) n["R"].fail("must be > 0 [Ohm]");
    if (!(J > 0)) n["J"].fail("must be > 0 [kg m^2]");
    A = 1.0 / kt;
    B = J * R / (kt * kt);
  }
  PidController::Params p = pidOptions(n);
  p.gains = n.wrap([&] {
    return polePlacementPid(A, B, n["alpha"].asDouble(), n["zeta"].asDouble(), n["omega_n"].asDouble());
  });
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new PidController(p, Ts)); });
}

// ----------------------------------------------------------------------------------------------
// Networks and laws
// ----------------------------------------------------------------------------------------------
const std::initializer_list<const char*> kNetKeys = {
    "hidden", "hidden_bias", "output_bias", "seed", "init_dw_scale", "init_dw_offset", "init_w_scale"};

BipolarNetwork::Params parseNet(const ConfigNode& n, int inputs) {
  BipolarNetwork::Params p;
  p.inputs = inputs;
  p.hidden = n.get("hidden", 10);
  p.hidden_bias = n.get("hidden_bias", false);
  p.output_bias = n.get("output_bias", false);
  const int seed = n.get("seed", 1);
  if (seed < 0) n["seed"].fail("must be >= 0");
  p.seed = static_cast<std::uint64_t>(seed);
  p.init_dw_scale = n.get("init_dw_scale", 700.0);
  p.init_dw_offset = n.get("init_dw_offset", 0.0);
  p.init_w_scale = n.get("init_w_scale", 0.0);
  n.wrap([&] { p.validate(); return 0; });
  return p;
}

NnLearningParams parseLearning(const ConfigNode& n) {
  NnLearningParams l;
  l.eta = n.get("eta", l.eta);
  l.alpha = n.get("alpha", l.alpha);
  if (n.has("epsilon") && n.has("epsilon_deg")) n.fail("give 'epsilon' [rad] or 'epsilon_deg' [deg], not both");
  if (n.has("epsilon")) l.epsilon = n["epsilon"].asDouble();
  if (n.has("epsilon_deg")) l.epsilon = n["epsilon_deg"].asDouble() * kPi / 180.0;
  l.n_epsilon = n.get("n_epsilon", l.n_epsilon);
  n.wrap([&] { l.validate(); return 0; });
  return l;
}

// input_scaling: none | normalised | [s_r, s_r', s_r'']. "normalised" divides by the reference's
// peaks (amplitude a, a 2 pi f, a (2 pi f)^2), with a and f overridable by normalise_amplitude
// [rad] and normalise_frequency [Hz] (keep the training run's values when loading its weights).
Vec parseInputScale(const ConfigNode& n, const LawContext& c) {
  if (!n.has("input_scaling")) {
    if (n.has("normalise_amplitude") || n.has("normalise_frequency"))
      n.fail("normalise_amplitude / normalise_frequency need input_scaling: normalised");
    return Vec();
  }
  const ConfigNode s = n["input_scaling"];
  if (s.isSequence()) {
    const Vec v = s.asVector();
    if (v.size() != 3) s.fail("needs 3 entries (r, r', r'')");
    return v;
  }
  const std::string kind = s.asEnum({"none", "normalised"});
  if (kind == "none") return Vec();
  double pr = 0, pd = 0, pdd = 0;
  if (c.reference && c.reference->size() == 1) c.reference->channel(0).peaks(pr, pd, pdd);
  if (n.has("normalise_amplitude") || n.has("normalise_frequency")) {
    const double a = n.has("normalise_amplitude") ? n["normalise_amplitude"].asDouble() : pr;
    double w;
    if (n.has("normalise_frequency")) {
      w = 2.0 * kPi * n["normalise_frequency"].asDouble();
    } else {
      if (!(pr > 0)) n.fail("normalise_frequency is needed (the reference's peaks are unknown)");
      w = pd / pr;
    }
    pr = a;
    pd = a * w;
    pdd = a * w * w;
  }
  if (!(pr > 0 && pd > 0 && pdd > 0))
    s.fail("normalised needs a reference with known non-zero peaks of r, r', r'' (e.g. a sine), "
           "or normalise_amplitude and normalise_frequency");
  Vec v(3);
  v << pr, pd, pdd;
  return v;
}

std::map<std::string, Mat> loadWeights(const ConfigNode& n) {
  const std::string path = n.asString();
  try {
    return loadParameters(path);
  } catch (const std::runtime_error& e) {
    n.fail(e.what());
  }
}

NnFelLaw::Params parseFelParams(const ConfigNode& n, const LawContext& c, NnFelLaw::Mode mode) {
  NnFelLaw::Params p;
  p.mode = mode;
  p.net = parseNet(n, 3);
  p.learn = parseLearning(n);
  p.input_scale = parseInputScale(n, c);
  p.reset_v_on_load = n.get("reset_v_on_load", true);
  return p;
}

std::vector<std::string> felKeys(bool integrated) {
  std::vector<std::string> k(kNetKeys.begin(), kNetKeys.end());
  for (const char* s : {"eta", "alpha", "input_scaling", "normalise_amplitude", "normalise_frequency",
                        "weights_file"})
    k.push_back(s);
  if (integrated)
    for (const char* s : {"epsilon", "epsilon_deg", "n_epsilon", "reset_v_on_load"}) k.push_back(s);
  return k;
}

std::unique_ptr<LearningLaw> makeNnFel(const ConfigNode& n, const LawContext& c, NnFelLaw::Mode mode) {
  n.allowKeys(felKeys(mode == NnFelLaw::Mode::kIntegrated));
  if (c.channels != 1 || c.inputs != 1) n.fail("the NN laws are single-channel (one output, one input)");
  if (mode == NnFelLaw::Mode::kOffline && !n.has("weights_file"))
    n.fail("nn_offline needs 'weights_file' (trained weights; it never learns)");
  auto law = n.wrap([&] { return std::make_unique<NnFelLaw>(parseFelParams(n, c, mode)); });
  if (n.has("weights_file")) {
    const auto w = loadWeights(n["weights_file"]);
    n["weights_file"].wrap([&] { law->loadTrained(w); return 0; });
  }
  return law;
}

std::unique_ptr<LearningLaw> makeNnCascade(const ConfigNode& n, const LawContext& c) {
  n.allowKeys({"nn1", "nn2", "form", "plant_sign", "error_gain", "error_delay", "error_scaling",
               "weights_file"});
  if (c.channels != 1 || c.inputs != 1) n.fail("nn_cascade is single-channel");
  NnCascadeLaw::Params p;
  const ConfigNode n1 = n.has("nn1") ? n["nn1"] : ConfigNode(YAML::Node(YAML::NodeType::Map), n.path() + ".nn1");
  n1.allowKeys(felKeys(true));
  if (n1.has("weights_file")) n1["weights_file"].fail("put weights_file at the nn_cascade level (it loads NN1)");
  p.nn1 = parseFelParams(n1, c, NnFelLaw::Mode::kIntegrated);
  const ConfigNode n2 = n.has("nn2") ? n["nn2"] : ConfigNode(YAML::Node(YAML::NodeType::Map), n.path() + ".nn2");
  {
    std::vector<std::string> k(kNetKeys.begin(), kNetKeys.end());
    k.push_back("eta");
    k.push_back("alpha");
    n2.allowKeys(k);
  }
  p.net2 = parseNet(n2, 3);
  p.learn2 = parseLearning(n2);
  const std::string form = n.has("form") ? n["form"].asEnum({"positive", "negative"}) : "negative";
  p.plant_sign = form == "positive" ? 1.0 : -1.0;
  p.error_gain = form == "positive" ? 0.0 : -2.0;
  p.plant_sign = n.get("plant_sign", p.plant_sign);
  p.error_gain = n.get("error_gain", p.error_gain);
  p.error_delay = n.get("error_delay", 1);
  if (n.has("error_scaling")) {
    const ConfigNode s = n["error_scaling"];
    if (s.isSequence()) {
      p.error_scale = s.asVector();
      if (p.error_scale.size() != 3) s.fail("needs 3 entries (e, e', e'')");
    } else if (s.asEnum({"none"}) == "none") {
      p.error_scale = Vec();
    }
  }
  auto law = n.wrap([&] { return std::make_unique<NnCascadeLaw>(p); });
  if (n.has("weights_file")) {
    const auto w = loadWeights(n["weights_file"]);
    n["weights_file"].wrap([&] { law->loadTrained(w); return 0; });
  }
  return law;
}

const bool kRegistered =
    registerPlant("dc_servo", makeDcServo) && registerController("pid", makePid) &&
    registerController("pole_placement_pid", makePolePlacementPid) &&
    registerLaw("nn_online", [](const ConfigNode& n, const LawContext& c) { return makeNnFel(n, c, NnFelLaw::Mode::kOnline); }) &&
    registerLaw("nn_offline", [](const ConfigNode& n, const LawContext& c) { return makeNnFel(n, c, NnFelLaw::Mode::kOffline); }) &&
    registerLaw("nn_integrated", [](const ConfigNode& n, const LawContext& c) { return makeNnFel(n, c, NnFelLaw::Mode::kIntegrated); }) &&
    registerLaw("nn_cascade", makeNnCascade);

}  // namespace
}  // namespace config
}  // namespace fel
