// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/neural/per_joint_nn.hpp"

#include <algorithm>
#include <cstdio>

namespace fel {

namespace {
const std::string kPrefix = "joint";
void one(const Vec& v, int j, Vec& out) {
  out.resize(1);
  out(0) = v.size() > j ? v(j) : 0.0;
}
}  // namespace

PerJointNnLaw::PerJointNnLaw(std::vector<NnFelLaw> joints) : joints_(std::move(joints)) {
  require(!joints_.empty(), "per-joint NN law: needs at least one joint");
  for (const auto& j : joints_)
    require(j.params().mode == joints_[0].params().mode, "per-joint NN law: all joints need the same mode");
  sub_in_.resize(joints_.size());
  sub_out_.resize(joints_.size());
  sub_fb_.resize(joints_.size());
}

void PerJointNnLaw::split(const LawInput& in) const {
  const int m = numChannels();
  if (in.r.size() != m || in.r_dot.size() != m || in.r_ddot.size() != m)
    throw Error(id() + " (per joint): needs " + std::to_string(m) + " reference channels with r, r', r''");
  for (int j = 0; j < m; ++j) {
    LawInput& s = sub_in_[static_cast<size_t>(j)];
    s.t = in.t;
    one(in.r, j, s.r);
    one(in.r_dot, j, s.r_dot);
    one(in.r_ddot, j, s.r_ddot);
  }
}

void PerJointNnLaw::outputInto(const LawInput& in, LawOutput& o) const {
  split(in);
  const int m = numChannels();
  o.fb_reference = in.r;
  o.fb_reference_dot = in.r_dot;
  o.u_ff.resize(m);
  for (int j = 0; j < m; ++j) {
    joints_[static_cast<size_t>(j)].outputInto(sub_in_[static_cast<size_t>(j)], sub_out_[static_cast<size_t>(j)]);
    o.u_ff(j) = sub_out_[static_cast<size_t>(j)].u_ff(0);
  }
}

void PerJointNnLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  split(in);
  const int m = numChannels();
  if (fb.e.size() != m || fb.u_fb.size() != m)
    throw Error(id() + " (per joint): feedback has " + std::to_string(fb.u_fb.size()) +
                " inputs, the law " + std::to_string(m));
  for (int j = 0; j < m; ++j) {
    const size_t i = static_cast<size_t>(j);
    LawFeedback& f = sub_fb_[i];
    one(fb.e, j, f.e);
    one(fb.u_fb, j, f.u_fb);
    one(fb.u, j, f.u);
    one(fb.y, j, f.y);
    joints_[i].setLearningEnabled(learning_enabled_);
    joints_[i].update(sub_in_[i], sub_out_[i], f, Ts);
    updates_ += static_cast<unsigned long long>(joints_[i].lastUpdates());
  }
}

void PerJointNnLaw::reset() {
  for (auto& j : joints_) j.reset();
  updates_ = 0;
}

LawStatus PerJointNnLaw::status() const {
  LawStatus s = LearningLaw::status();
  const Mat& v0 = joints_[0].network().V();
  Mat th(numChannels(), v0.size());
  for (int j = 0; j < numChannels(); ++j) {
    const Mat& v = joints_[static_cast<size_t>(j)].network().V();
    th.row(j) = Eigen::Map<const Eigen::RowVectorXd>(v.data(), v.size());
  }
  s.theta = th;
  return s;
}

void PerJointNnLaw::safeOutputInto(const LawInput& in, LawOutput& o) const {
  o.fb_reference = in.r;
  o.fb_reference_dot = in.r_dot;
  o.u_ff.setZero(numInputs());
}

double PerJointNnLaw::parameterMaxAbs() const {
  double a = 0.0;
  for (const auto& j : joints_) a = std::max(a, j.parameterMaxAbs());
  return a;
}

double PerJointNnLaw::epsilonNorm() const {
  double a = 0.0;
  for (const auto& j : joints_) a = std::max(a, j.epsilonNorm());
  return a;
}

std::map<std::string, Mat> PerJointNnLaw::parameters() const {
  std::map<std::string, Mat> out;
  for (size_t j = 0; j < joints_.size(); ++j)
    for (const auto& kv : joints_[j].parameters()) out[kPrefix + std::to_string(j) + "." + kv.first] = kv.second;
  return out;
}

void PerJointNnLaw::parametersInto(std::map<std::string, Mat>& out) const {
  ParameterFill f(out);
  char prefix[32];  // "joint<j>." without a std::string
  for (size_t j = 0; j < joints_.size(); ++j) {
    const int n = std::snprintf(prefix, sizeof prefix, "%s%zu.", kPrefix.c_str(), j);
    joints_[j].offerParameters(f, std::string_view(prefix, static_cast<size_t>(n)));
  }
  if (!f.complete()) out = parameters();
}

std::vector<std::map<std::string, Mat>> PerJointNnLaw::splitBlocks(const std::map<std::string, Mat>& p) const {
  std::vector<std::map<std::string, Mat>> per(joints_.size());
  bool prefixed = false, plain = false;
  for (const auto& kv : p) {
    const auto dot = kv.first.find('.');
    if (dot == std::string::npos) {
      plain = true;
      for (auto& m : per) m[kv.first] = kv.second;
      continue;
    }
    prefixed = true;
    const std::string head = kv.first.substr(0, dot);
    size_t j = joints_.size();
    if (head.size() > kPrefix.size() && head.compare(0, kPrefix.size(), kPrefix) == 0 &&
        std::all_of(head.begin() + static_cast<long>(kPrefix.size()), head.end(), ::isdigit))
      j = std::stoul(head.substr(kPrefix.size()));
    if (j >= joints_.size())
      throw Error("law '" + id() + "' (per joint) has no parameter block '" + kv.first + "' (blocks: joint0." +
                  "W ... joint" + std::to_string(joints_.size() - 1) + ".input_scale)");
    per[j][kv.first.substr(dot + 1)] = kv.second;
  }
  if (prefixed && plain)
    throw Error("law '" + id() + "' (per joint): give blocks of every joint (joint<j>.W, ...) or of one "
                "network (W, V, ...), not both");
  return per;
}

void PerJointNnLaw::setParameters(const std::map<std::string, Mat>& p) {
  const auto per = splitBlocks(p);
  std::vector<NnFelLaw> copy = joints_;
  for (size_t j = 0; j < copy.size(); ++j) {
    try {
      copy[j].setParameters(per[j]);
    } catch (const Error& e) {
      throw Error(kPrefix + std::to_string(j) + ": " + e.what());
    }
  }
  joints_ = std::move(copy);
}

void PerJointNnLaw::loadTrained(const std::map<std::string, Mat>& p) {
  const auto per = splitBlocks(p);
  std::vector<NnFelLaw> copy = joints_;
  for (size_t j = 0; j < copy.size(); ++j) {
    if (!per[j].count("W") || !per[j].count("V"))
      throw Error(kPrefix + std::to_string(j) + ": the trained weights have no W and V for this joint");
    try {
      copy[j].loadTrained(per[j]);
    } catch (const Error& e) {
      throw Error(kPrefix + std::to_string(j) + ": " + e.what());
    }
  }
  joints_ = std::move(copy);
}

void PerJointNnLaw::setGain(const std::string& name, double value) {
  std::vector<NnFelLaw> copy = joints_;
  for (auto& j : copy) j.setGain(name, value);
  joints_ = std::move(copy);
}

void PerJointNnLaw::saveState(StateWriter& w) const {
  for (size_t i = 0; i < joints_.size(); ++i)
    for (const auto& kv : joints_[i].state()) w.mat("joint" + std::to_string(i) + "." + kv.first, kv.second);
}

void PerJointNnLaw::loadState(const StateReader& r) {
  for (size_t i = 0; i < joints_.size(); ++i) {
    StateBlocks b;
    for (const auto& kv : joints_[i].state())
      b[kv.first] = r.mat("joint" + std::to_string(i) + "." + kv.first, kv.second.rows(), kv.second.cols());
    joints_[i].setState(b);
  }
}

}  // namespace fel
