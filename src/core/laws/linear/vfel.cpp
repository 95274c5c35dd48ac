// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/vfel.hpp"
#include "feedback_error_learning/core/lti/gemv.hpp"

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

VfelLaw::VfelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("vfel", std::move(p), pre, inputs, Ts) {
  rho_bar_ = p_.rho_bar < 0 ? rho_max_ : p_.rho_bar;
  for (int j = 0; j < m_; ++j)
    requireKey(rho_j_[static_cast<size_t>(j)] >= rho_bar_, "rho_bar",
               std::to_string(rho_bar_) + " exceeds the degree " +
                   std::to_string(rho_j_[static_cast<size_t>(j)]) + " of prefilter channel " +
                   std::to_string(j) + ": s^rho_bar W(s) would be improper (VFEL needs every l_i of degree rho_bar)");
  Polynomial ell;
  if (p_.ell.isZero()) {
    // Sec. 5.2: the monic version of the prefilter polynomial (Ch. 5 says monic).
    for (const auto& l : pre_.L)
      if (l.degree() == rho_max_) { ell = l.degree() > 0 ? l.monic() : Polynomial::constant(1.0); break; }
  } else {
    ell = p_.ell;
  }
  requireKey(ell.degree() >= rho_bar_, "ell", "degree " + std::to_string(ell.degree()) +
                                                  " < rho_bar = " + std::to_string(rho_bar_) +
                                                  " makes s^rho_bar/ell(s) improper");
  requireKey(ell.degree() == 0 || ell.isHurwitz(), "ell", "must be Hurwitz");
  const int a = m_ * nu_;
  const int k = 2 * a + m_ * (rho_bar_ + 1);
  TfMatrix tf(k + m_, 2 * m_);
  const Polynomial fl = p_.f * ell;
  for (int j = 0; j < m_; ++j) {
    for (int i = 0; i < nu_; ++i) {
      tf(j * nu_ + i, j) = tfOver(i, fl);           // V (1/ell) y
      tf(a + j * nu_ + i, m_ + j) = tfOver(i, fl);  // V (1/ell) u~
    }
    for (int d = 0; d <= rho_bar_; ++d) tf(2 * a + d * m_ + j, j) = tfOver(d, ell);  // s^d/ell y
    tf(k + j, m_ + j) = TransferFunction(Polynomial::constant(1.0), ell);
  }
  setRegressor(tf);
  Mat th0 = Mat::Zero(m_, k);
  // H(0) = I, our choice (Ch. 5 asks only for Theta(0) != 0, eqs. (116)-(119)): u~ = w at the
  // start.
  th0.middleCols(2 * a, m_).setIdentity();
  initTheta(th0);
  driveV1ThroughPrefilter();
}

void VfelLaw::fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1,
                           const Eigen::Ref<const Vec>& v2, Vec& xi) const {
  const int a = m_ * nu_;
  double* x = put(xi.data(), v1.data(), a);  // xi = [v1; v2; w; w'; ...; w^(rho_bar)]
  x = put(x, v2.data(), a);
  const Eigen::Index ld = in.w_derivs.rows();  // row d of the column-major w_derivs: stride ld
  const double* w = in.w_derivs.data();
  for (int d = 0; d <= rho_bar_; ++d)
    for (int j = 0; j < m_; ++j) *x++ = w[d + j * ld];
}

void VfelLaw::v2Input(const LawOutput& out, const LawFeedback&, const Mat&, const Vec&,
                      Vec& v) const {
  v = out.fb_reference;
}

void VfelLaw::regressorInput(const LawOutput& out, const LawFeedback& fb, Vec& yu) const {
  yu.resize(2 * m_);
  yu << fb.y, out.fb_reference;
}

void VfelLaw::outputInto(const LawInput& in, LawOutput& o) const {
  gemv(theta(), regressorBuffer(in), o.fb_reference);
  o.fb_reference_dot.resize(0);
  o.u_ff.setZero(inputs_);
}

void VfelLaw::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) {
  yu_.resize(2 * m_);
  put(put(yu_.data(), fb.y.data(), m_), out.fb_reference.data(), m_);  // [y; u~]
  errorModelStep(Ts);
  stepV1(in.r);
  stepV2(out.fb_reference);
}

std::vector<std::string> VfelLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "F", m_ * nu_);
  addLabels(v, "G", m_ * nu_);
  addLabels(v, "H", m_);
  for (int d = 1; d <= rho_bar_; ++d) addLabels(v, "J" + std::to_string(d), m_);
  return v;
}

CMat VfelLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s), W = prefilterAt(s);
  const CMat F = th.leftCols(a).cast<cd>(), G = th.middleCols(a, a).cast<cd>();
  CMat E = CMat::Zero(m_, m_);
  for (int d = 0; d <= rho_bar_; ++d) E += th.middleCols(2 * a + d * m_, m_).cast<cd>() * std::pow(s, d);
  return solveLeft(CMat::Identity(m_, m_) - G * V, F * V * W + E * W);
}

TrueValues VfelLaw::trueValues(const InverseModel& inv) const {
  const int a = m_ * nu_;
  const int k = 2 * a + m_ * (rho_bar_ + 1);
  return solveIdentity(m_, k,
                       [&](cd s) {
                         const CMat W = prefilterAt(s);
                         const CMat T = inv.inverse(s) * W;
                         const CMat V = vAt(s);
                         CMat b(k, m_);
                         b.topRows(a) = V * W;
                         b.middleRows(a, a) = V * T;
                         for (int d = 0; d <= rho_bar_; ++d) b.middleRows(2 * a + d * m_, m_) = std::pow(s, d) * W;
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

}  // namespace fel
