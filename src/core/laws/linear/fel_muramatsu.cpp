// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/fel_muramatsu.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

using cd = std::complex<double>;

FelMuramatsuLaw::FelMuramatsuLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("fel_muramatsu", std::move(p), pre, inputs, Ts) {
  require(m_ == 1 && inputs_ == 1,
          "Muramatsu–Watanabe FEL is SISO (the plant has " + std::to_string(m_) + " outputs)");
  const Polynomial& L = pre_.L[0];
  const Polynomial ell = p_.ell.isZero() ? L : p_.ell;
  requireKey(ell.isHurwitz(), "ell", "must be Hurwitz");
  requireKey(ell.degree() >= L.degree(), "ell", "degree " + std::to_string(ell.degree()) +
                                           " < prefilter degree " + std::to_string(L.degree()) +
                                           " makes L(s)/ell(s) improper");
  const bool same = Polynomial::near(ell, L, 1e-12);
  const int k = 2 * nu_ + 1;
  TfMatrix tf(k + 1, 2);
  const Polynomial fl = p_.f * ell;
  for (int i = 0; i < nu_; ++i) {
    tf(i, 0) = same ? tfOver(i, p_.f) : TransferFunction(Polynomial::monomial(i) * L, fl);
    tf(nu_ + i, 1) = tfOver(i, fl);
  }
  tf(2 * nu_, 0) = same ? TransferFunction::gain(1.0) : TransferFunction(L, ell);
  tf(k, 1) = TransferFunction(Polynomial::constant(1.0), ell);
  setRegressor(tf);
  initTheta(Mat::Zero(1, k));
}

void FelMuramatsuLaw::fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1,
                                   const Eigen::Ref<const Vec>& v2, Vec& xi) const {
  xi << v1, v2, in.r;
}

void FelMuramatsuLaw::v2Input(const LawOutput&, const LawFeedback& fb, const Mat&, const Vec&,
                              Vec& v) const {
  v = fb.u;
}


void FelMuramatsuLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  yu_.resize(2);
  yu_ << fb.y, fb.u;
  errorModelStep(Ts);
  stepV1(in.r);
  stepV2(fb.u);
}

std::vector<std::string> FelMuramatsuLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "c", nu_);
  addLabels(v, "d", nu_);
  addLabels(v, "k", 1);
  return v;
}

CMat FelMuramatsuLaw::feedforwardAt(const Mat& th, cd s) const {
  const CMat V = vAt(s);
  const CMat C = th.leftCols(nu_).cast<cd>(), D = th.middleCols(nu_, nu_).cast<cd>(),
             K = th.rightCols(1).cast<cd>();
  return solveLeft(CMat::Identity(1, 1) - D * V, C * V + K);
}

TrueValues FelMuramatsuLaw::trueValues(const InverseModel& inv) const {
  return solveIdentity(1, 2 * nu_ + 1,
                       [&](cd s) {
                         const CMat T = inv.inverse(s) * prefilterAt(s);
                         const CMat V = vAt(s);
                         CMat b(2 * nu_ + 1, 1);
                         b << V, V * T, CMat::Identity(1, 1);
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

}  // namespace fel
