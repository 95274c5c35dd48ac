// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/inverse_model.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace fel {

using cd = std::complex<double>;

TfMatrix ssToTf(const StateSpace& ss) {
  ss.validate();
  const int n = ss.numStates();
  // Faddeev–LeVerrier: (sI - A)^{-1} = sum_k N_k s^{n-1-k} / a(s), N_0 = I,
  // a_k = -tr(A N_{k-1}) / k, N_k = A N_{k-1} + a_k I.
  std::vector<double> a(static_cast<size_t>(n + 1), 0.0);
  a[0] = 1.0;
  std::vector<Mat> N;
  Mat Nk = Mat::Identity(n, n);
  for (int k = 1; k <= n; ++k) {
    N.push_back(Nk);
    const Mat AN = ss.A * Nk;
    a[static_cast<size_t>(k)] = -AN.trace() / k;
    Nk = AN + a[static_cast<size_t>(k)] * Mat::Identity(n, n);
  }
  const Polynomial den(a);
  TfMatrix g(ss.numOutputs(), ss.numInputs());
  for (int i = 0; i < ss.numOutputs(); ++i) {
    for (int j = 0; j < ss.numInputs(); ++j) {
      std::vector<double> num(static_cast<size_t>(n + 1), 0.0);
      for (int k = 0; k < n; ++k)
        num[static_cast<size_t>(k + 1)] = (ss.C.row(i) * N[static_cast<size_t>(k)] * ss.B.col(j))(0, 0);
      Polynomial p(num);
      p = p + den * ss.D(i, j);
      // Round-off below 1e-12 of the largest coefficient is zero (keeps the relative degree).
      std::vector<double> c = p.coeffs();
      double mx = 0.0;
      for (double v : c) mx = std::max(mx, std::abs(v));
      for (double& v : c) if (std::abs(v) < 1e-12 * mx) v = 0.0;
      g(i, j) = TransferFunction(Polynomial(c), den);
    }
  }
  return g;
}

StateSpace closedLoop(const StateSpace& P, const StateSpace& K) {
  P.validate();
  K.validate();
  require(K.numInputs() == P.numOutputs() && K.numOutputs() == P.numInputs(),
          "closed loop: controller size does not fit the plant");
  require(P.D.size() == 0 || P.D.cwiseAbs().maxCoeff() == 0.0, "closed loop: plant must be strictly proper");
  const int np = P.numStates(), nk = K.numStates();
  StateSpace cl;
  cl.A = Mat::Zero(np + nk, np + nk);
  cl.A.topLeftCorner(np, np) = P.A - P.B * K.D * P.C;
  cl.A.topRightCorner(np, nk) = P.B * K.C;
  cl.A.bottomLeftCorner(nk, np) = -K.B * P.C;
  cl.A.bottomRightCorner(nk, nk) = K.A;
  cl.B = Mat::Zero(np + nk, P.numOutputs());
  cl.B.topRows(np) = P.B * K.D;
  cl.B.bottomRows(nk) = K.B;
  cl.C = Mat::Zero(P.numOutputs(), np + nk);
  cl.C.leftCols(np) = P.C;
  cl.D = Mat::Zero(P.numOutputs(), P.numOutputs());
  return cl;
}

namespace {
TransferFunction neg(const TransferFunction& g) { return TransferFunction::gain(-1.0) * g; }
/// Drops numerator/denominator coefficients below 1e-12 of the largest (round-off from
/// cancelling leading terms in the MIMO adjugate would otherwise fake a higher degree).
Polynomial trimmed(const Polynomial& p) {
  std::vector<double> c = p.coeffs();
  double mx = 0.0;
  for (double v : c) mx = std::max(mx, std::abs(v));
  for (double& v : c) if (std::abs(v) < 1e-12 * mx) v = 0.0;
  return Polynomial(c);
}
TransferFunction trimmed(const TransferFunction& g) { return TransferFunction(trimmed(g.num()), trimmed(g.den())); }
}  // namespace

InverseModel plantInverseModel(const TfMatrix& P) {
  require(P.rows() == P.cols(), "true values: the plant must be square");
  require(P.rows() <= 2, "true values: plant inverses are implemented for m <= 2 channels");
  TfMatrix inv(P.rows(), P.cols());
  if (P.rows() == 1) {
    inv(0, 0) = trimmed(P(0, 0)).inverse();
  } else {
    const TransferFunction det = trimmed(P(0, 0) * P(1, 1) + neg(P(0, 1) * P(1, 0)));
    const TransferFunction idet = det.inverse();
    inv(0, 0) = trimmed(P(1, 1) * idet);
    inv(0, 1) = trimmed(neg(P(0, 1)) * idet);
    inv(1, 0) = trimmed(neg(P(1, 0)) * idet);
    inv(1, 1) = trimmed(P(0, 0) * idet);
  }
  TfMatrix M(P.rows(), P.cols());
  for (int i = 0; i < P.rows(); ++i)
    for (int j = 0; j < P.cols(); ++j) {
      Polynomial q, r;
      inv(i, j).num().divide(inv(i, j).den(), q, r);
      M(i, j) = TransferFunction(q, Polynomial::constant(1.0));
    }
  InverseModel im;
  im.inverse = [inv](cd s) { return CMat(inv(s)); };
  im.polynomial_part = [M](cd s) { return CMat(M(s)); };
  return im;
}

InverseModel closedLoopInverseModel(const TfMatrix& P, const TfMatrix& K) {
  require(P.rows() == K.cols() && P.cols() == K.rows(), "true values: controller size does not fit the plant");
  InverseModel im;
  im.inverse = [P, K](cd s) {
    const CMat L = CMat(P(s)) * CMat(K(s));
    return CMat(L.partialPivLu().inverse() + CMat::Identity(L.rows(), L.cols()));
  };
  return im;
}

}  // namespace fel
