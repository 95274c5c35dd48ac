// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/neural/nn_cascade.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

namespace {
Mat column(const Vec& v) { return Mat(v); }
}  // namespace

void NnCascadeLaw::Params::validate() const {
  require(nn1.mode == NnFelLaw::Mode::kIntegrated, "nn1: the lower network uses the integrated method");
  nn1.validate();
  net2.validate();
  require(net2.inputs == 3, "nn2.inputs: the upper network takes e, e', e'' (3 inputs)");
  require(net2.outputs == 1, "nn2.outputs: must be 1");
  learn2.validate();
  checkInputScale(error_scale, 3, "error_scale");
  require(std::isfinite(plant_sign) && std::isfinite(error_gain), "plant_sign / error_gain: must be finite");
  require(error_delay >= 0 && error_delay <= 100, "error_delay: must be in [0, 100] samples");
}

NnCascadeLaw::NnCascadeLaw(Params p) : p_(std::move(p)), nn1_((p_.validate(), p_.nn1)) {
  net2_ = BipolarNetwork(p_.net2);
  net2_initial_ = net2_;
  reset();
}

Vec NnCascadeLaw::upperInput() const { return scaledInput(xe_, p_.error_scale); }

void NnCascadeLaw::upperInputInto(Vec& x) const {
  x = xe_;
  if (p_.error_scale.size()) x.array() /= p_.error_scale.array();  // as scaledInput(), in place
}

void NnCascadeLaw::outputInto(const LawInput& in, LawOutput& o) const {
  nn1_.outputInto(in, o);
  upperInputInto(x2_);
  net2_.outputInto(x2_, z_);
  const double us = z_(0);
  o.u_ff(0) += p_.plant_sign * us;
}

void NnCascadeLaw::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                          double Ts) {
  // The outputs that formed u_ff_k (same weights, same inputs as in output()).
  upperInputInto(x2_);
  const Vec& x2 = x2_;
  nn1_.networkInputInto(in, x1_);
  nn1_.network().outputInto(x1_, z_);
  last_un_ = z_(0);
  net2_.outputInto(x2, z_);
  last_us_ = z_(0);
  const double us_delayed =
      p_.error_delay == 0 ? last_us_ : us_hist_[static_cast<size_t>(p_.error_delay - 1)];
  if (learning_enabled_) {
    // NN2 (online): E_s = 1/2 u_e^2, u_e = u_f + u_n + error_gain u_s(k - d)   (7.1), (7.10)
    ue_.resize(1);
    ue_(0) = fb.u_fb(0) + last_un_ + p_.error_gain * us_delayed;
    net2_.step(x2, ue_, p_.learn2.eta, p_.learn2.alpha);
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

double NnCascadeLaw::parameterMaxAbs() const {
  const Mat& W = net2_.W();
  const Mat& V = net2_.V();
  if (!W.allFinite() || !V.allFinite()) return std::numeric_limits<double>::infinity();
  const double m2 = std::max(W.size() ? W.cwiseAbs().maxCoeff() : 0.0, V.size() ? V.cwiseAbs().maxCoeff() : 0.0);
  return std::max(nn1_.parameterMaxAbs(), m2);
}

double NnCascadeLaw::epsilonNorm() const {
  const double ue = ue_.size() ? std::abs(ue_(0)) : 0.0;
  if (!std::isfinite(ue)) return ue;
  return std::max(ue, nn1_.epsilonNorm());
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

void NnCascadeLaw::parametersInto(std::map<std::string, Mat>& out) const {
  ParameterFill f(out);
  nn1_.offerParameters(f, "nn1.");
  net2_.offerBlocks(f, "nn2.");
  if (p_.error_scale.size())
    f.block("nn2.", "error_scale", p_.error_scale);
  else
    f.block("nn2.", "error_scale", Eigen::Vector3d::Ones());
  if (!f.complete()) out = parameters();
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
      checkInputScale(escale, 3, "parameter block 'nn2.error_scale'");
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

std::vector<TunableGain> NnCascadeLaw::gains() const {
  std::vector<TunableGain> g;
  for (auto& x : nn1_.gains()) {
    x.name = "nn1." + x.name;
    g.push_back(x);
  }
  for (const auto& x : p_.learn2.gains("nn2.", false)) g.push_back(x);
  return g;
}

void NnCascadeLaw::setGain(const std::string& name, double value) {
  try {
    if (name.rfind("nn1.", 0) == 0) {
      nn1_.setGain(name.substr(4), value);
      return;
    }
    if (name.rfind("nn2.", 0) == 0) {
      p_.learn2.setGain(name.substr(4), value, false);
      return;
    }
  } catch (const Error& e) {
    throw Error(name, e.detail());
  }
  LearningLaw::setGain(name, value);
}

void NnCascadeLaw::loadTrained(const std::map<std::string, Mat>& p) {
  nn1_.loadTrained(p);
}

void NnCascadeLaw::saveState(StateWriter& w) const {
  for (const auto& kv : nn1_.state()) w.mat("nn1." + kv.first, kv.second);
  w.scalar("e_prev", e_prev_);
  w.scalar("edot_prev", edot_prev_);
  w.vec("xe", xe_);
  Vec h(static_cast<Eigen::Index>(us_hist_.size()));
  for (size_t i = 0; i < us_hist_.size(); ++i) h(static_cast<Eigen::Index>(i)) = us_hist_[i];
  w.vec("us_hist", h);
  w.scalar("last_un", last_un_);
  w.scalar("last_us", last_us_);
  w.scalar("have_prev", have_prev_ ? 1.0 : 0.0);
}

void NnCascadeLaw::loadState(const StateReader& r) {
  StateBlocks n1;
  for (const auto& kv : nn1_.state()) n1[kv.first] = r.mat("nn1." + kv.first, kv.second.rows(), kv.second.cols());
  nn1_.setState(n1);
  e_prev_ = r.scalar("e_prev");
  edot_prev_ = r.scalar("edot_prev");
  xe_ = r.vec("xe", xe_.size());
  const Vec h = r.vec("us_hist", static_cast<long>(us_hist_.size()));
  for (size_t i = 0; i < us_hist_.size(); ++i) us_hist_[i] = h(static_cast<Eigen::Index>(i));
  last_un_ = r.scalar("last_un");
  last_us_ = r.scalar("last_us");
  have_prev_ = r.scalar("have_prev") != 0.0;
}

}  // namespace fel
