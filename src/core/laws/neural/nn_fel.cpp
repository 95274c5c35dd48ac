// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/neural/nn_fel.hpp"

#include "feedback_error_learning/core/size_limits.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

namespace {
Mat column(const Vec& v) { return Mat(v); }
}  // namespace

namespace {
// The ranges of the run-time gains, used by validate() and reported by gains().
constexpr double kInf = std::numeric_limits<double>::infinity();
const GainRange kEtaRange{0.0, kInf, false, false};
const GainRange kMomentumRange{0.0, 1.0, false, true};
const GainRange kEpsilonRange{-kInf, kInf, false, false};
const GainRange kNEpsilonRange{1.0, static_cast<double>(limits::kMaxNEpsilon), false, false, true};
}  // namespace

void NnLearningParams::validate() const {
  require(kEtaRange.contains(eta), "eta: must be >= 0 (learning rate)");
  require(kMomentumRange.contains(alpha), "alpha: must be in [0, 1) (momentum)");
  require(kEpsilonRange.contains(epsilon), "epsilon: must be finite (< 0 means: always learn)");
  requireKey(kNEpsilonRange.contains(n_epsilon), "n_epsilon",
             "must be an integer in [1, " + std::to_string(limits::kMaxNEpsilon) + "] (updates per sample; got " +
                 std::to_string(n_epsilon) + ")");
}

std::vector<TunableGain> NnLearningParams::gains(const std::string& prefix, bool integrated) const {
  std::vector<TunableGain> g = {{prefix + "eta", eta, kEtaRange, "learning rate eta"},
                            {prefix + "alpha", alpha, kMomentumRange, "momentum (inertia coefficient) alpha"}};
  if (integrated) {
    g.push_back({prefix + "epsilon", epsilon, kEpsilonRange, "|e| threshold above which it learns [rad]; < 0: always"});
    g.push_back({prefix + "n_epsilon", static_cast<double>(n_epsilon), kNEpsilonRange, "N_eps: updates per sample when |e| > epsilon"});
  }
  return g;
}

void NnLearningParams::setGain(const std::string& name, double value, bool integrated) {
  NnLearningParams p = *this;
  if (name == "eta") p.eta = value;
  else if (name == "alpha") p.alpha = value;
  else if (integrated && name == "epsilon") p.epsilon = value;
  else if (integrated && name == "n_epsilon") {
    if (!kNEpsilonRange.contains(value)) throw Error(name, "must be a whole number >= 1");
    p.n_epsilon = static_cast<int>(value);
  } else {
    throw Error(name, std::string("no run-time gain '") + name + "' (gains: eta, alpha" +
                          (integrated ? ", epsilon, n_epsilon)" : ")"));
  }
  try {
    p.validate();
  } catch (const Error& e) {  // "alpha: must be ..." -> keyed
    const std::string w = e.what();
    const auto c = w.find(": ");
    throw Error(name, c == std::string::npos ? w : w.substr(c + 2));
  }
  *this = p;
}

void NnFelLaw::Params::validate() const {
  net.validate();
  require(net.inputs == 3, "inputs: the compensator network takes r, r', r'' (3 inputs)");
  require(net.outputs == 1, "outputs: the servo has one input");
  learn.validate();
  checkInputScale(input_scale, 3, "input_scale");
  require(std::isfinite(output_scale) && output_scale > 0.0, "output_scale: must be > 0 (u_ff = output_scale z)");
}

NnFelLaw::NnFelLaw(Params p) : p_(std::move(p)) {
  p_.validate();
  net_ = BipolarNetwork(p_.net);
  initial_ = net_;
}

std::string NnFelLaw::id() const {
  switch (p_.mode) {
    case Mode::kOnline: return "nn_online";
    case Mode::kOffline: return "nn_offline";
    case Mode::kIntegrated: return "nn_integrated";
  }
  return "nn";
}

Vec NnFelLaw::networkInput(const LawInput& in) const {
  Vec x;
  networkInputInto(in, x);
  return x;
}

void NnFelLaw::networkInputInto(const LawInput& in, Vec& x) const {
  if (in.r.size() != 1 || in.r_dot.size() != 1 || in.r_ddot.size() != 1)
    throw Error(id() + ": needs one reference channel with r, r', r''");
  x.resize(3);
  x << in.r(0), in.r_dot(0), in.r_ddot(0);
  if (p_.input_scale.size()) x.array() /= p_.input_scale.array();  // as scaledInput(), in place
}

void NnFelLaw::outputInto(const LawInput& in, LawOutput& o) const {
  o.fb_reference = in.r;
  o.fb_reference_dot = in.r_dot;
  networkInputInto(in, x_);
  net_.outputInto(x_, o.u_ff);
  if (p_.output_scale != 1.0) o.u_ff *= p_.output_scale;
}

void NnFelLaw::safeOutputInto(const LawInput& in, LawOutput& o) const {
  o.fb_reference = in.r;
  o.fb_reference_dot = in.r_dot;
  o.u_ff.setZero(numInputs());
}

double NnFelLaw::parameterMaxAbs() const {
  const Mat& W = net_.W();
  const Mat& V = net_.V();
  if (!W.allFinite() || !V.allFinite()) return std::numeric_limits<double>::infinity();
  return std::max(W.size() ? W.cwiseAbs().maxCoeff() : 0.0, V.size() ? V.cwiseAbs().maxCoeff() : 0.0);
}

void NnFelLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double) {
  last_updates_ = 0;
  last_teach_ = fb.u_fb.size() ? fb.u_fb.cwiseAbs().maxCoeff() : 0.0;
  if (!fb.u_fb.allFinite()) last_teach_ = std::numeric_limits<double>::infinity();
  if (!learning_enabled_ || p_.mode == Mode::kOffline) return;
  int n = 1;
  if (p_.mode == Mode::kIntegrated) {
    // Offline mode while |e| <= epsilon; N_eps repeated updates on the same sample otherwise.
    if (!(std::abs(fb.e(0)) > p_.learn.epsilon)) return;
    n = p_.learn.n_epsilon;
  }
  networkInputInto(in, x_);
  const Vec& x = x_;
  // u_f(k) is fixed within the sample (the plant does not advance), so the N_eps iterations
  // are N_eps gradient steps on the same data point; each re-runs the forward pass.
  const Vec* teach = &fb.u_fb;
  if (p_.output_scale != 1.0) {  // the teaching error in units of z
    teach_ = fb.u_fb / p_.output_scale;
    teach = &teach_;
  }
  for (int i = 0; i < n; ++i) net_.step(x, *teach, p_.learn.eta, p_.learn.alpha);
  last_updates_ = n;
  updates_ += static_cast<unsigned long long>(n);
}

void NnFelLaw::reset() {
  net_ = initial_;
  last_updates_ = 0;
  updates_ = 0;
}

LawStatus NnFelLaw::status() const {
  LawStatus s = LearningLaw::status();
  s.theta = net_.V();
  return s;
}

std::map<std::string, Mat> NnFelLaw::parameters() const {
  auto b = net_.blocks();
  b["input_scale"] = column(p_.input_scale.size() ? p_.input_scale : Vec(Vec::Ones(3)));
  return b;
}

void NnFelLaw::offerParameters(ParameterFill& f, std::string_view prefix) const {
  net_.offerBlocks(f, prefix);
  if (p_.input_scale.size())
    f.block(prefix, "input_scale", p_.input_scale);
  else
    f.block(prefix, "input_scale", Eigen::Vector3d::Ones());
}

void NnFelLaw::parametersInto(std::map<std::string, Mat>& out) const {
  ParameterFill f(out);
  offerParameters(f, "");
  if (!f.complete()) out = parameters();
}

void NnFelLaw::setParameters(const std::map<std::string, Mat>& p) {
  for (const auto& kv : p)
    if (kv.first != "W" && kv.first != "V" && kv.first != "dW" && kv.first != "dV" &&
        kv.first != "input_scale")
      throw Error("law '" + id() + "' has no parameter block '" + kv.first +
                  "' (blocks: W, V, dW, dV, input_scale)");
  Vec scale = p_.input_scale;
  auto it = p.find("input_scale");
  if (it != p.end()) {
    require(it->second.size() == 3, "parameter block 'input_scale' must have 3 entries");
    scale = Eigen::Map<const Vec>(it->second.data(), 3);
    checkInputScale(scale, 3, "parameter block 'input_scale'");
  }
  BipolarNetwork n = net_;
  n.setBlocks(p);  // checks every size before changing anything
  net_ = n;
  p_.input_scale = scale;
}

std::vector<TunableGain> NnFelLaw::gains() const {
  if (p_.mode == Mode::kOffline) return {};
  return p_.learn.gains("", p_.mode == Mode::kIntegrated);
}

void NnFelLaw::setGain(const std::string& name, double value) {
  if (p_.mode == Mode::kOffline) LearningLaw::setGain(name, value);
  p_.learn.setGain(name, value, p_.mode == Mode::kIntegrated);
}

void NnFelLaw::loadTrained(const std::map<std::string, Mat>& p) {
  setParameters(p);
  if (p_.mode == Mode::kIntegrated && p_.reset_v_on_load) {
    // Morita Sec. 5.2 (Fig. 5.3): the trained w, dw, dv are loaded, v starts at 0 (u_n(0) = 0).
    net_.zeroV();
  }
  initial_ = net_;
}

void NnFelLaw::saveState(StateWriter& w) const {
  w.scalar("last_updates", last_updates_);
  w.scalar("last_teach", last_teach_);
}

void NnFelLaw::loadState(const StateReader& r) {
  last_updates_ = static_cast<int>(r.scalar("last_updates"));
  last_teach_ = r.scalar("last_teach");
}

}  // namespace fel
