// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/pit_fel.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

using cd = std::complex<double>;

namespace {
/// Copies n entries to d and returns the end (the regressor's blocks by plain copies: the comma
/// initializer's per-block dispatch cost more than the copies at these sizes).
inline double* put(double* d, const double* s, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) d[i] = s[i];
  return d + n;
}
}  // namespace

PitFelLaw::PitFelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("pit_fel", std::move(p), pre, inputs, Ts) {
  requireKey(p_.gain.type == GainType::kFixed, "gain",
             "PIT-FEL (Ch. 3) uses the gradient law (35) with a fixed gain only");
  require(inputs_ == m_, "needs a square plant (" + std::to_string(m_) + " outputs, " +
                             std::to_string(inputs_) + " inputs)");
  initTheta(Mat::Zero(m_, 2 * m_ * nu_ + m_ + rho_));
  driveV1ThroughPrefilter();
}

void PitFelLaw::fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1,
                             const Eigen::Ref<const Vec>& v2, Vec& xi) const {
  double* d = put(xi.data(), v1.data(), v1.size());  // xi = [v1; v2; r; xi_w]
  d = put(d, v2.data(), v2.size());
  d = put(d, in.r.data(), in.r.size());
  put(d, in.xi_w.data(), in.xi_w.size());
}

void PitFelLaw::v2Input(const LawOutput&, const LawFeedback&, const Mat& theta, const Vec& xi,
                        Vec& v) const {
  const int a = m_ * nu_;
  v.noalias() = theta.leftCols(2 * a) * xi.head(2 * a);  // u_g = F xi_f + G xi_g
}


void PitFelLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  const Vec& xi = regressorBuffer(in);
  const int a = m_ * nu_;
  // u_g = F xi_f + G xi_g with Theta_k (the internal loop of (31), not the plant input).
  if (nu_ > 0 && m_ == 1) {
    // One output: Eigen's product takes its inner-product path, u_g = 0 + 1 (the dot summed from
    // its first product); the same sums without its dispatch.
    const double* th = theta().data();
    const double* x = xi.data();
    double s = th[0] * x[0];
    for (int j = 1; j < 2 * a; ++j) s += th[j] * x[j];
    ug_.resize(1);
    ug_(0) = 0.0 + 1.0 * s;
  } else if (nu_ > 0) {
    ug_.noalias() = theta().leftCols(2 * a) * xi.head(2 * a);
  }
  gradientStep(fb.u_fb, xi, Ts);
  stepV1(in.r);
  stepV2(ug_);
}

std::vector<std::string> PitFelLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "F", m_ * nu_);
  addLabels(v, "G", m_ * nu_);
  addLabels(v, "H", m_);
  addLabels(v, "J", rho_);
  return v;
}

CMat PitFelLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s), W = prefilterAt(s);
  const CMat F = th.leftCols(a).cast<cd>(), G = th.middleCols(a, a).cast<cd>(),
             H = th.middleCols(2 * a, m_).cast<cd>(), J = th.rightCols(rho_).cast<cd>();
  return solveLeft(CMat::Identity(m_, m_) - G * V, F * V * W) + H + J * xwAt(s);
}

TrueValues PitFelLaw::trueValues(const InverseModel& inv) const {
  require(static_cast<bool>(inv.polynomial_part),
          "pit_fel true values need the polynomial part of P^{-1}");
  const int a = m_ * nu_;
  // [H J] [I; X_w] = M W (biproper part), [F G] [V; V R] = R (R = P^{-1} - M strictly proper).
  const TrueValues hj = solveIdentity(
      m_, m_ + rho_,
      [&](cd s) {
        CMat b(m_ + rho_, m_);
        b << CMat::Identity(m_, m_), xwAt(s);
        return b;
      },
      [&](cd s) { return CMat(inv.polynomial_part(s) * prefilterAt(s)); });
  const TrueValues fg = solveIdentity(
      m_, 2 * a,
      [&](cd s) {
        const CMat R = inv.inverse(s) - inv.polynomial_part(s);
        const CMat V = vAt(s);
        CMat b(2 * a, m_);
        b << V, V * R;
        return b;
      },
      [&](cd s) { return CMat(inv.inverse(s) - inv.polynomial_part(s)); });
  TrueValues tv;
  tv.theta.resize(m_, 2 * a + m_ + rho_);
  tv.theta << fg.theta, hj.theta;
  tv.nullity = hj.nullity + fg.nullity;
  tv.residual = std::max(hj.residual, fg.residual);
  return tv;
}

}  // namespace fel
