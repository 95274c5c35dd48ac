// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/fel_gradient.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

using cd = std::complex<double>;

FelGradientLaw::FelGradientLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("fel_gradient", std::move(p), pre, inputs, Ts) {
  requireKey(p_.gain.type == GainType::kFixed, "gain", "the gradient law (4) has a fixed gain only");
  require(inputs_ == m_, "needs a square plant (" + std::to_string(m_) + " outputs, " +
                             std::to_string(inputs_) + " inputs)");
  initTheta(Mat::Zero(m_, 2 * m_ * nu_ + m_));
}

void FelGradientLaw::fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1,
                                  const Eigen::Ref<const Vec>& v2, Vec& xi) const {
  xi << v1, v2, in.r;
}

void FelGradientLaw::v2Input(const LawOutput& out, const LawFeedback&, const Mat&, const Vec&,
                             Vec& v) const {
  v = out.u_ff;
}


void FelGradientLaw::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) {
  const Vec& xi = regressorBuffer(in);
  gradientStep(fb.u_fb, xi, Ts);
  stepV1(in.r);
  stepV2(out.u_ff);
}

std::vector<std::string> FelGradientLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "C", m_ * nu_);
  addLabels(v, "D", m_ * nu_);
  addLabels(v, "K", m_);
  return v;
}

CMat FelGradientLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s);
  const CMat C = th.leftCols(a).cast<cd>(), D = th.middleCols(a, a).cast<cd>(),
             K = th.rightCols(m_).cast<cd>();
  return solveLeft(CMat::Identity(m_, m_) - D * V, C * V + K);
}

TrueValues FelGradientLaw::trueValues(const InverseModel& inv) const {
  const int a = m_ * nu_;
  return solveIdentity(m_, 2 * a + m_,
                       [&](cd s) {
                         const CMat T = inv.inverse(s) * prefilterAt(s);
                         const CMat V = vAt(s);
                         CMat b(2 * a + m_, m_);
                         b << V, V * T, CMat::Identity(m_, m_);
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

}  // namespace fel
