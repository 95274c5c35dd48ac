// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/nn_laws.hpp"

#include <cmath>

namespace fel {

namespace {

Vec scaled(const Vec& raw, const Vec& scale) {
  if (scale.size() == 0) return raw;
  return raw.cwiseQuotient(scale);
}

void checkScale(const Vec& s, int n, const std::string& name) {
  if (s.size() == 0) return;
  require(s.size() == n, name + ": needs " + std::to_string(n) + " entries");
  for (int i = 0; i < s.size(); ++i)
    require(s(i) > 0.0 && std::isfinite(s(i)), name + ": every entry must be > 0");
}

Mat column(const Vec& v) { return Mat(v); }

}  // namespace

void NnLearningParams::validate() const {
  require(eta >= 0.0 && std::isfinite(eta), "eta: must be >= 0 (learning rate)");
  require(alpha >= 0.0 && alpha < 1.0, "alpha: must be in [0, 1) (momentum)");
  require(std::isfinite(epsilon), "epsilon: must be finite (< 0 means: always learn)");
  require(n_epsilon >= 1, "n_epsilon: must be >= 1");
}

// ---------------------------------------------------------------------------------------------
// nn_online / nn_offline / nn_integrated
// ---------------------------------------------------------------------------------------------
void NnFelLaw::Params::validate() const {
  net.validate();
  require(net.inputs == 3, "inputs: the compensator network takes r, r', r'' (3 inputs)");
  require(net.outputs == 1, "outputs: the servo has one input");
  learn.validate();
  checkScale(input_scale, 3, "input_scale");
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
  require(in.r.size() == 1 && in.r_dot.size() == 1 && in.r_ddot.size() == 1,
          id() + ": needs one reference channel with r, r', r''");
  Vec x(3);
  x << in.r(0), in.r_dot(0), in.r_ddot(0);
  return scaled(x, p_.input_scale);
}

LawOutput NnFelLaw::output(const LawInput& in) const {
  LawOutput o;
  o.fb_reference = in.r;
  o.fb_reference_dot = in.r_dot;
  o.u_ff = net_.output(networkInput(in));
  return o;
}

void NnFelLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double) {
  last_updates_ = 0;
  if (!learning_enabled_ || p_.mode == Mode::kOffline) return;
  int n = 1;
  if (p_.mode == Mode::kIntegrated) {
    // Offline mode while |e| <= epsilon; N_eps repeated updates on the same sample otherwise.
    if (!(std::abs(fb.e(0)) > p_.learn.epsilon)) return;
    n = p_.learn.n_epsilon;
  }
  const Vec x = networkInput(in);
  // u_f(k) is fixed within the sample (the plant does not advance), so the N_eps iterations
  // are N_eps gradient steps on the same data point; each re-runs the forward pass.
  for (int i = 0; i < n; ++i) net_.step(x, fb.u_fb, p_.learn.eta, p_.learn.alpha);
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
    checkScale(scale, 3, "parameter block 'input_scale'");
  }
  BipolarNetwork n = net_;
  n.setBlocks(p);  // checks every size before changing anything
  net_ = n;
  p_.input_scale = scale;
}

void NnFelLaw::loadTrained(const std::map<std::string, Mat>& p) {
  setParameters(p);
  if (p_.mode == Mode::kIntegrated && p_.reset_v_on_load) {
    // Spec §5.3 step 1: the trained w, dw, dv are loaded, v starts at 0 (u_n(0) = 0).
    net_.zeroV();
  }
  initial_ = net_;
}

// ---------------------------------------------------------------------------------------------
// nn_cascade
// ---------------------------------------------------------------------------------------------
void NnCascadeLaw::Params::validate() const {
  require(nn1.mode == NnFelLaw::Mode::kIntegrated, "nn1: the lower network uses the integrated method");
  nn1.validate();
  net2.validate();
  require(net2.inputs == 3, "nn2.inputs: the upper network takes e, e', e'' (3 inputs)");
  require(net2.outputs == 1, "nn2.outputs: must be 1");
  learn2.validate();
  checkScale(error_scale, 3, "error_scale");
  require(std::isfinite(plant_sign) && std::isfinite(error_gain), "plant_sign / error_gain: must be finite");
  require(error_delay >= 0 && error_delay <= 100, "error_delay: must be in [0, 100] samples");
}

NnCascadeLaw::NnCascadeLaw(Params p) : p_(std::move(p)), nn1_((p_.validate(), p_.nn1)) {
  net2_ = BipolarNetwork(p_.net2);
  net2_initial_ = net2_;
  reset();
}

Vec NnCascadeLaw::upperInput() const { return scaled(xe_, p_.error_scale); }

LawOutput NnCascadeLaw::output(const LawInput& in) const {
  LawOutput o = nn1_.output(in);
  const double us = net2_.output(upperInput())(0);
  o.u_ff(0) += p_.plant_sign * us;
  return o;
}

void NnCascadeLaw::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                          double Ts) {
  // The outputs that formed u_ff_k (same weights, same inputs as in output()).
  const Vec x2 = upperInput();
  last_un_ = nn1_.network().output(nn1_.networkInput(in))(0);
  last_us_ = net2_.output(x2)(0);
  const double us_delayed =
      p_.error_delay == 0 ? last_us_ : us_hist_[static_cast<size_t>(p_.error_delay - 1)];
  if (learning_enabled_) {
    // NN2 (online): E_s = 1/2 u_e^2, u_e = u_f + u_n + error_gain u_s(k - d)   (7.1), (7.10)
    Vec ue(1);
    ue(0) = fb.u_fb(0) + last_un_ + p_.error_gain * us_delayed;
    net2_.step(x2, ue, p_.learn2.eta, p_.learn2.alpha);
    ++updates_;
  }
  nn1_.setLearningEnabled(learning_enabled_);
  nn1_.update(in, out, fb, Ts);
  // Shift the u_s history and form the next NN2 input from e_k.
  if (!us_hist_.empty()) {
    for (size_t i = us_hist_.size() - 1; i > 0; --i) us_hist_[i] = us_hist_[i - 1];
    us_hist_[0] = last_us_;
  }
  const double e = fb.e(0);
  const double edot = have_prev_ ? (e - e_prev_) / Ts : 0.0;
  const double eddot = have_prev_ ? (edot - edot_prev_) / Ts : 0.0;
  have_prev_ = true;
  xe_ << e, edot, eddot;
  e_prev_ = e;
  edot_prev_ = edot;
}

void NnCascadeLaw::reset() {
  nn1_.reset();
  net2_ = net2_initial_;
  e_prev_ = 0.0;
  edot_prev_ = 0.0;
  xe_ = Vec::Zero(3);
  us_hist_.assign(static_cast<size_t>(p_.error_delay), 0.0);
  last_un_ = last_us_ = 0.0;
  have_prev_ = false;
  updates_ = 0;
}

LawStatus NnCascadeLaw::status() const {
  LawStatus s = LearningLaw::status();
  s.theta = Mat(2, p_.net2.hidden + (p_.net2.output_bias ? 1 : 0));
  s.theta.setZero();
  const Mat v1 = nn1_.network().V(), v2 = net2_.V();
  if (v1.cols() == s.theta.cols()) s.theta.row(0) = v1.row(0);
  s.theta.row(1) = v2.row(0);
  return s;
}

std::map<std::string, Mat> NnCascadeLaw::parameters() const {
  std::map<std::string, Mat> b;
  for (const auto& kv : nn1_.parameters()) b["nn1." + kv.first] = kv.second;
  for (const auto& kv : net2_.blocks("nn2.")) b[kv.first] = kv.second;
  b["nn2.error_scale"] = column(p_.error_scale.size() ? p_.error_scale : Vec(Vec::Ones(3)));
  return b;
}

void NnCascadeLaw::setParameters(const std::map<std::string, Mat>& p) {
  std::map<std::string, Mat> b1, b2;
  Vec escale = p_.error_scale;
  for (const auto& kv : p) {
    if (kv.first.rfind("nn1.", 0) == 0) {
      b1[kv.first.substr(4)] = kv.second;
    } else if (kv.first == "nn2.error_scale") {
      require(kv.second.size() == 3, "parameter block 'nn2.error_scale' must have 3 entries");
      escale = Eigen::Map<const Vec>(kv.second.data(), 3);
      checkScale(escale, 3, "parameter block 'nn2.error_scale'");
    } else if (kv.first == "nn2.W" || kv.first == "nn2.V" || kv.first == "nn2.dW" || kv.first == "nn2.dV") {
      b2[kv.first] = kv.second;
    } else {
      throw Error("law 'nn_cascade' has no parameter block '" + kv.first +
                  "' (blocks: nn1.W, nn1.V, nn1.dW, nn1.dV, nn1.input_scale, nn2.W, nn2.V, nn2.dW, "
                  "nn2.dV, nn2.error_scale)");
    }
  }
  NnFelLaw n1 = nn1_;
  n1.setParameters(b1);
  BipolarNetwork n2 = net2_;
  n2.setBlocks(b2, "nn2.");
  nn1_ = n1;
  net2_ = n2;
  p_.error_scale = escale;
}

void NnCascadeLaw::loadTrained(const std::map<std::string, Mat>& p) {
  nn1_.loadTrained(p);
}

}  // namespace fel
