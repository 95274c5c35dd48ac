// SPDX-License-Identifier: BSD-3-Clause
/// @file linear_fel_law_true_values.cpp
/// The true values of a linear FEL law: the Θ at which its feedforward equals the plant's
/// inverse model, found by matching the law's basis (prefilter, v, ξ_w) to the inverse model at
/// a set of complex frequencies (LinearFelLaw::trueValues, identityError).
#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

using cd = std::complex<double>;

std::vector<cd> LinearFelLaw::samplePoints() {
  return {cd(0.0, 0.3), cd(0.0, 0.8), cd(0.0, 1.7), cd(0.0, 3.1), cd(0.0, 6.0),
          cd(0.0, 11.0), cd(0.4, 0.5), cd(1.0, 1.0), cd(2.0, -3.0), cd(0.7, 0.0),
          cd(3.0, 7.0), cd(0.2, 2.4), cd(5.0, 0.0), cd(1.5, 4.5)};
}

CMat LinearFelLaw::prefilterAt(cd s) const {
  CMat W = CMat::Zero(m_, m_);
  for (int j = 0; j < m_; ++j) W(j, j) = 1.0 / pre_.L[static_cast<size_t>(j)](s);
  return W;
}

CMat LinearFelLaw::vAt(cd s) const {
  CMat V = CMat::Zero(m_ * nu_, m_);
  const cd fs = p_.f(s);
  for (int j = 0; j < m_; ++j)
    for (int k = 0; k < nu_; ++k) V(j * nu_ + k, j) = std::pow(s, k) / fs;
  return V;
}

CMat LinearFelLaw::xwAt(cd s) const {
  CMat X = CMat::Zero(rho_, m_);
  int o = 0;
  for (int j = 0; j < m_; ++j) {
    const Polynomial lm = pre_.L[static_cast<size_t>(j)].degree() > 0
                              ? pre_.L[static_cast<size_t>(j)].monic()
                              : Polynomial::constant(1.0);
    for (int k = 0; k < rho_j_[static_cast<size_t>(j)]; ++k) X(o + k, j) = std::pow(s, k) / lm(s);
    o += rho_j_[static_cast<size_t>(j)];
  }
  return X;
}

namespace {

// Theta X = T at the sample points: per point s, X gets w Re/Im of basis(s) (kappa x m) and T
// w Re/Im of target(s) (m x m), each point weighted by w so that a large |target| does not
// dominate.
void sampleEquations(int m, int kappa, const std::function<CMat(cd)>& basis, const std::function<CMat(cd)>& target,
                     Mat& X, Mat& T) {
  const auto pts = LinearFelLaw::samplePoints();
  const int cols_per = 2 * m;
  X.resize(kappa, static_cast<int>(pts.size()) * cols_per);
  T.resize(m, X.cols());
  for (size_t i = 0; i < pts.size(); ++i) {
    const CMat b = basis(pts[i]);
    const CMat t = target(pts[i]);
    require(b.rows() == kappa && b.cols() == m && t.rows() == m && t.cols() == m,
            "true values: inconsistent basis size");
    const double w = 1.0 / std::max(1.0, t.cwiseAbs().maxCoeff());
    const int c0 = static_cast<int>(i) * cols_per;
    X.block(0, c0, kappa, m) = w * b.real();
    X.block(0, c0 + m, kappa, m) = w * b.imag();
    T.block(0, c0, m, m) = w * t.real();
    T.block(0, c0 + m, m, m) = w * t.imag();
  }
}

// The relative residual of the solved Theta, and exact zeros where round-off left |Theta_ij| < 1e-11.
void finish(const Mat& X, const Mat& T, TrueValues& tv) {
  const Mat res = tv.theta * X - T;
  tv.residual = res.cwiseAbs().maxCoeff() / std::max(1.0, T.cwiseAbs().maxCoeff());
  for (int i = 0; i < tv.theta.size(); ++i)
    if (std::abs(tv.theta(i)) < 1e-11) tv.theta(i) = 0.0;
}

}  // namespace

TrueValues LinearFelLaw::solveIdentity(int m, int kappa, const std::function<CMat(cd)>& basis,
                                       const std::function<CMat(cd)>& target) {
  Mat X, T;
  sampleEquations(m, kappa, basis, target, X, T);
  TrueValues tv;
  if (kappa == 0) {
    tv.theta = Mat::Zero(m, 0);
    tv.residual = T.cwiseAbs().maxCoeff();
    return tv;
  }
  Vec scale(kappa);
  for (int r = 0; r < kappa; ++r) scale(r) = std::max(X.row(r).norm(), 1e-300);
  const Mat Xs = scale.cwiseInverse().asDiagonal() * X;
  Eigen::JacobiSVD<Mat> svd(Xs.transpose(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-9);
  const Mat thetaS = svd.solve(T.transpose()).transpose();  // m x kappa (scaled coordinates)
  tv.theta = thetaS * scale.cwiseInverse().asDiagonal();
  tv.nullity = kappa - static_cast<int>(svd.rank());
  finish(X, T, tv);
  return tv;
}

TrueValues LinearFelLaw::solveIdentity(const ThetaStructure& st, const std::function<CMat(cd)>& basis,
                                       const std::function<CMat(cd)>& target) {
  // Theta X = T over the sample points, vec(Theta) = S theta_s: every equation
  // sum_j Theta(i, j) X(j, c) = T(i, c) is one row in theta_s.
  const int m = st.rows, kappa = st.cols, p = st.params;
  Mat X, T;
  sampleEquations(m, kappa, basis, target, X, T);
  const int cols = static_cast<int>(X.cols());
  Mat E = Mat::Zero(m * cols, p);
  Vec rhs(m * cols);
  for (int c = 0; c < cols; ++c)
    for (int i = 0; i < m; ++i) {
      rhs(c * m + i) = T(i, c);
      for (int j = 0; j < kappa; ++j) {
        const int q = st.index[static_cast<size_t>(j * m + i)];
        if (q >= 0) E(c * m + i, q) += X(j, c);
      }
    }
  Vec scale(p);
  for (int q = 0; q < p; ++q) scale(q) = std::max(E.col(q).norm(), 1e-300);
  const Mat Es = E * scale.cwiseInverse().asDiagonal();
  Eigen::JacobiSVD<Mat> svd(Es, Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-9);
  const Vec ps = scale.cwiseInverse().asDiagonal() * Vec(svd.solve(rhs));
  TrueValues tv;
  st.toTheta(ps, tv.theta);
  tv.nullity = p - static_cast<int>(svd.rank());
  finish(X, T, tv);
  return tv;
}

TrueValues LinearFelLaw::trueValues(const InverseModel&) const {
  throw Error("law '" + id() + "': no true-value structure");
}

double LinearFelLaw::identityError(const Mat& theta, const InverseModel& inv) const {
  double err = 0.0;
  for (const cd s : samplePoints()) {
    const CMat target = inv.inverse(s) * prefilterAt(s);
    const CMat q = feedforwardAt(theta, s);
    err = std::max(err, (q - target).cwiseAbs().maxCoeff() / std::max(1.0, target.cwiseAbs().maxCoeff()));
  }
  return err;
}

}  // namespace fel
