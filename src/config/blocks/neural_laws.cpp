// SPDX-License-Identifier: BSD-3-Clause
// YAML of Morita's neural laws (`compensator.laws.<id>`): nn_online, nn_offline, nn_integrated
// (one network, Ch. 5-6) and nn_cascade (Ch. 7). Keys and defaults: doc/configuration.md
// ("compensator").
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/laws/neural/network.hpp"
#include "feedback_error_learning/core/laws/neural/nn_cascade.hpp"
#include "feedback_error_learning/core/laws/neural/nn_fel.hpp"
#include "feedback_error_learning/core/laws/neural/per_joint_nn.hpp"

namespace fel {
namespace config {
namespace {

constexpr double kPi = 3.14159265358979323846;

const std::initializer_list<const char*> kNetKeys = {
    "hidden", "hidden_bias", "output_bias", "seed", "init_dw_scale", "init_dw_offset", "init_w_scale"};

BipolarNetwork::Params parseNet(const ConfigNode& n, int inputs) {
  BipolarNetwork::Params p;
  p.inputs = inputs;
  p.hidden = n.get("hidden", p.hidden);
  p.hidden_bias = n.get("hidden_bias", p.hidden_bias);
  p.output_bias = n.get("output_bias", p.output_bias);
  const int seed = n.get("seed", static_cast<int>(p.seed));
  if (seed < 0) n["seed"].fail("must be >= 0");
  p.seed = static_cast<std::uint64_t>(seed);
  p.init_dw_scale = n.get("init_dw_scale", p.init_dw_scale);
  p.init_dw_offset = n.get("init_dw_offset", p.init_dw_offset);
  p.init_w_scale = n.get("init_w_scale", p.init_w_scale);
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
// `channel`: the reference channel whose peaks "normalised" uses (per_joint: the joint's own).
Vec parseInputScale(const ConfigNode& n, const LawContext& c, int channel = 0) {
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
  if (c.reference && channel < c.reference->size() && (c.reference->size() == 1 || c.reference->size() == c.channels))
    c.reference->channel(channel).peaks(pr, pd, pdd);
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

NnFelLaw::Params parseFelParams(const ConfigNode& n, const LawContext& c, NnFelLaw::Mode mode, int channel = 0) {
  NnFelLaw::Params p;
  p.mode = mode;
  p.net = parseNet(n, 3);
  p.learn = parseLearning(n);
  p.input_scale = parseInputScale(n, c, channel);
  p.reset_v_on_load = n.get("reset_v_on_load", p.reset_v_on_load);
  p.output_scale = n.get("output_scale", p.output_scale);
  return p;
}

std::vector<std::string> felKeys(bool integrated) {
  std::vector<std::string> k(kNetKeys.begin(), kNetKeys.end());
  for (const char* s : {"eta", "alpha", "input_scaling", "normalise_amplitude", "normalise_frequency",
                        "weights_file", "per_joint", "output_scale"})
    k.push_back(s);
  if (integrated)
    for (const char* s : {"epsilon", "epsilon_deg", "n_epsilon", "reset_v_on_load"}) k.push_back(s);
  return k;
}

std::unique_ptr<LearningLaw> makeNnFel(const ConfigNode& n, const LawContext& c, NnFelLaw::Mode mode) {
  n.allowKeys(felKeys(mode == NnFelLaw::Mode::kIntegrated));
  if (mode == NnFelLaw::Mode::kOffline && !n.has("weights_file"))
    n.fail("nn_offline needs 'weights_file' (trained weights; it never learns)");
  // per_joint: true -- m copies of the single-channel law, copy j on channel j (per_joint_nn.hpp).
  if (n.get("per_joint", false)) {
    if (c.channels != c.inputs)
      n["per_joint"].fail("needs as many plant inputs as outputs (the plant has " + std::to_string(c.channels) +
                          " outputs, " + std::to_string(c.inputs) + " inputs)");
    std::vector<NnFelLaw> joints;
    for (int j = 0; j < c.channels; ++j)
      joints.push_back(n.wrap([&] { return NnFelLaw(parseFelParams(n, c, mode, j)); }));
    auto law = n.wrap([&] { return std::make_unique<PerJointNnLaw>(std::move(joints)); });
    if (n.has("weights_file")) {
      const auto w = loadWeights(n["weights_file"]);
      n["weights_file"].wrap([&] { law->loadTrained(w); return 0; });
    }
    return law;
  }
  if (c.channels != 1 || c.inputs != 1)
    n.fail("the NN laws are single-channel (one output, one input); per_joint: true runs one copy per "
           "channel on a plant with as many inputs as outputs");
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
  for (const char* k : {"per_joint", "output_scale"})
    if (n1.has(k)) n1[k].fail("not available in nn_cascade (single-channel, Morita's output range)");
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
  p.error_delay = n.get("error_delay", p.error_delay);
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
    registerLaw("nn_online", [](const ConfigNode& n, const LawContext& c) { return makeNnFel(n, c, NnFelLaw::Mode::kOnline); }) &&
    registerLaw("nn_offline", [](const ConfigNode& n, const LawContext& c) { return makeNnFel(n, c, NnFelLaw::Mode::kOffline); }) &&
    registerLaw("nn_integrated", [](const ConfigNode& n, const LawContext& c) { return makeNnFel(n, c, NnFelLaw::Mode::kIntegrated); }) &&
    registerLaw("nn_cascade", makeNnCascade);

}  // namespace
}  // namespace config
}  // namespace fel
