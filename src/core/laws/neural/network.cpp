// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/neural/network.hpp"

#include "feedback_error_learning/core/size_limits.hpp"

#include <cmath>

namespace fel {

// std::mt19937_64's sequence is fixed by the standard; the real-valued distributions are not,
// so the conversion to [0, 1) is done here (53 high bits).
UniformRng::UniformRng(std::uint64_t seed) : gen_(seed) {}

double UniformRng::next() { return static_cast<double>(gen_() >> 11) * (1.0 / 9007199254740992.0); }

void BipolarNetwork::Params::validate() const {
  require(inputs >= 1, "inputs: must be >= 1");
  require(hidden >= 1, "hidden: must be >= 1");
  requireKey(hidden <= limits::kMaxHidden, "hidden",
             "must be <= " + std::to_string(limits::kMaxHidden) + " neurons (got " + std::to_string(hidden) + ")");
  require(outputs >= 1, "outputs: must be >= 1");
  require(std::isfinite(init_dw_scale) && std::isfinite(init_dw_offset) && std::isfinite(init_w_scale),
          "init_dw_scale / init_dw_offset / init_w_scale: must be finite");
}

BipolarNetwork::BipolarNetwork(const Params& p) : p_(p) {
  p_.validate();
  const int ni = p.inputs + (p.hidden_bias ? 1 : 0);
  const int nh = p.hidden + (p.output_bias ? 1 : 0);
  W_ = Mat::Zero(p.hidden, ni);
  V_ = Mat::Zero(p.outputs, nh);
  dW_ = Mat::Zero(p.hidden, ni);
  dV_ = Mat::Zero(p.outputs, nh);
  UniformRng rng(p.seed);
  // Row-major draw order (hidden unit j, input i), like filling MATLAB's rand(b, c) row by row.
  for (int j = 0; j < p.hidden; ++j)
    for (int i = 0; i < ni; ++i) dW_(j, i) = p.init_dw_offset + p.init_dw_scale * rng.next();
  if (p.init_w_scale != 0.0)
    for (int j = 0; j < p.hidden; ++j)
      for (int i = 0; i < ni; ++i) W_(j, i) = p.init_w_scale * (2.0 * rng.next() - 1.0);
}

const Vec& BipolarNetwork::augmentInput(const Vec& x) const {
  if (x.size() != p_.inputs)  // checked every step: the message is built only on failure
    throw Error("network input has size " + std::to_string(x.size()) + ", expected " +
                std::to_string(p_.inputs));
  xa_.resize(x.size() + (p_.hidden_bias ? 1 : 0));
  xa_.head(x.size()) = x;
  if (p_.hidden_bias) xa_(x.size()) = 1.0;
  return xa_;
}

void BipolarNetwork::forward(const Vec& x, Vec& y, Vec& z) const {
  const Vec& xa = augmentInput(x);
  sh_.noalias() = W_ * xa;
  y = sh_.unaryExpr([](double v) { return f(v); });
  if (p_.output_bias) {
    ya_.resize(y.size() + 1);
    ya_.head(y.size()) = y;
    ya_(y.size()) = 1.0;
    so_.noalias() = V_ * ya_;
  } else {
    so_.noalias() = V_ * y;
  }
  z = so_.unaryExpr([](double v) { return f(v); });
}

Vec BipolarNetwork::output(const Vec& x) const {
  Vec z;
  outputInto(x, z);
  return z;
}

void BipolarNetwork::outputInto(const Vec& x, Vec& z) const { forward(x, y_, z); }

void BipolarNetwork::gradient(const Vec& x, const Vec& u_fb, Mat& gW, Mat& gV) const {
  if (u_fb.size() != p_.outputs)
    throw Error("teaching error has size " + std::to_string(u_fb.size()) + ", expected " +
                std::to_string(p_.outputs));
  forward(x, y_, z_);  // also fills xa_
  // delta1_k = dE/ds_o,k = (z_k - t_k) f'(s_o,k) = -u_fb,k * 1/2 (1 - z_k^2)      (3.12)
  delta1_ = (-0.5 * u_fb.array() * (1.0 - z_.array().square())).matrix();
  if (p_.output_bias) {
    ya_.resize(y_.size() + 1);
    ya_.head(y_.size()) = y_;
    ya_(y_.size()) = 1.0;
    gV.noalias() = delta1_ * ya_.transpose();
  } else {
    gV.noalias() = delta1_ * y_.transpose();
  }
  // delta2_j = sum_k delta1_k V_kj * 1/2 (1 - y_j^2)                               (3.13)
  back_.noalias() = V_.leftCols(p_.hidden).transpose() * delta1_;
  delta2_ = (back_.array() * 0.5 * (1.0 - y_.array().square())).matrix();
  gW.noalias() = delta2_ * xa_.transpose();
}

void BipolarNetwork::step(const Vec& x, const Vec& u_fb, double eta, double alpha) {
  gradient(x, u_fb, gW_, gV_);  // both with V before the update
  dV_ = -eta * gV_ + alpha * dV_;  // (5.1)
  V_ += dV_;                       // (5.2)
  dW_ = -eta * gW_ + alpha * dW_;  // (5.3)
  W_ += dW_;                       // (5.4)
}

void BipolarNetwork::setV(const Mat& v) {
  require(v.rows() == V_.rows() && v.cols() == V_.cols(), "V: wrong size");
  V_ = v;
}

std::map<std::string, Mat> BipolarNetwork::blocks(const std::string& prefix) const {
  return {{prefix + "W", W_}, {prefix + "V", V_}, {prefix + "dW", dW_}, {prefix + "dV", dV_}};
}

void BipolarNetwork::offerBlocks(ParameterFill& f, std::string_view prefix) const {
  f.block(prefix, "W", W_);
  f.block(prefix, "V", V_);
  f.block(prefix, "dW", dW_);
  f.block(prefix, "dV", dV_);
}

int BipolarNetwork::setBlocks(const std::map<std::string, Mat>& b, const std::string& prefix) {
  struct Slot { const char* name; Mat* m; };
  Slot slots[] = {{"W", &W_}, {"V", &V_}, {"dW", &dW_}, {"dV", &dV_}};
  for (const Slot& s : slots) {
    auto it = b.find(prefix + s.name);
    if (it == b.end()) continue;
    require(it->second.rows() == s.m->rows() && it->second.cols() == s.m->cols(),
            "parameter block '" + prefix + s.name + "' is " + std::to_string(it->second.rows()) + "x" +
                std::to_string(it->second.cols()) + ", the network needs " + std::to_string(s.m->rows()) +
                "x" + std::to_string(s.m->cols()) + " (check hidden / biases)");
    require(it->second.allFinite(), "parameter block '" + prefix + s.name + "' has non-finite entries");
  }
  int used = 0;
  for (const Slot& s : slots) {
    auto it = b.find(prefix + s.name);
    if (it == b.end()) continue;
    *s.m = it->second;
    ++used;
  }
  return used;
}

Vec scaledInput(const Vec& raw, const Vec& scale) {
  if (scale.size() == 0) return raw;
  return raw.cwiseQuotient(scale);
}

void checkInputScale(const Vec& s, int n, const std::string& name) {
  if (s.size() == 0) return;
  require(s.size() == n, name + ": needs " + std::to_string(n) + " entries");
  for (int i = 0; i < s.size(); ++i)
    require(s(i) > 0.0 && std::isfinite(s(i)), name + ": every entry must be > 0");
}

}  // namespace fel
