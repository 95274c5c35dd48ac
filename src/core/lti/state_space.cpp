// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/state_space.hpp"

#include <cmath>

namespace fel {

const char* holdName(Hold h) { return h == Hold::kFoh ? "foh" : "zoh"; }

Hold parseHoldName(const std::string& s) {
  if (s == "zoh") return Hold::kZoh;
  if (s == "foh") return Hold::kFoh;
  throw Error("unknown value '" + s + "' (expected one of: zoh, foh)");
}

void StateSpace::validate() const {
  const auto n = A.rows();
  require(A.cols() == n, "state space: A must be square");
  require(B.rows() == n, "state space: B must have as many rows as A");
  require(C.cols() == n, "state space: C must have as many columns as A");
  require(D.rows() == C.rows() && D.cols() == B.cols(),
          "state space: D must be (rows of C) x (columns of B)");
  require(A.allFinite() && B.allFinite() && C.allFinite() && D.allFinite(),
          "state space: matrices must be finite");
}

StateSpace StateSpace::gain(const Mat& D) {
  return {Mat::Zero(0, 0), Mat::Zero(0, D.cols()), Mat::Zero(D.rows(), 0), D};
}

StateSpace StateSpace::series(const StateSpace& a, const StateSpace& b) {
  require(a.numOutputs() == b.numInputs(), "series: output size of the first must equal input size of the second");
  const int na = a.numStates(), nb = b.numStates();
  StateSpace s;
  s.A = Mat::Zero(na + nb, na + nb);
  s.A.topLeftCorner(na, na) = a.A;
  s.A.bottomLeftCorner(nb, na) = b.B * a.C;
  s.A.bottomRightCorner(nb, nb) = b.A;
  s.B = Mat::Zero(na + nb, a.numInputs());
  s.B.topRows(na) = a.B;
  s.B.bottomRows(nb) = b.B * a.D;
  s.C = Mat::Zero(b.numOutputs(), na + nb);
  s.C.leftCols(na) = b.D * a.C;
  s.C.rightCols(nb) = b.C;
  s.D = b.D * a.D;
  return s;
}

StateSpace StateSpace::append(const StateSpace& a, const StateSpace& b) {
  const int na = a.numStates(), nb = b.numStates();
  StateSpace s;
  s.A = Mat::Zero(na + nb, na + nb);
  s.A.topLeftCorner(na, na) = a.A;
  s.A.bottomRightCorner(nb, nb) = b.A;
  s.B = Mat::Zero(na + nb, a.numInputs() + b.numInputs());
  s.B.topLeftCorner(na, a.numInputs()) = a.B;
  s.B.bottomRightCorner(nb, b.numInputs()) = b.B;
  s.C = Mat::Zero(a.numOutputs() + b.numOutputs(), na + nb);
  s.C.topLeftCorner(a.numOutputs(), na) = a.C;
  s.C.bottomRightCorner(b.numOutputs(), nb) = b.C;
  s.D = Mat::Zero(a.numOutputs() + b.numOutputs(), a.numInputs() + b.numInputs());
  s.D.topLeftCorner(a.numOutputs(), a.numInputs()) = a.D;
  s.D.bottomRightCorner(b.numOutputs(), b.numInputs()) = b.D;
  return s;
}

Eigen::VectorXcd StateSpace::poles() const {
  if (A.rows() == 0) return Eigen::VectorXcd();
  return Eigen::EigenSolver<Mat>(A, false).eigenvalues();
}

bool StateSpace::isStable() const {
  const Eigen::VectorXcd p = poles();
  for (int i = 0; i < p.size(); ++i)
    if (!(p(i).real() < 0.0)) return false;
  return true;
}

Mat StateSpace::dcGain() const {
  if (A.rows() == 0) return D;
  Eigen::FullPivLU<Mat> lu(A);
  require(lu.isInvertible(), "dc gain: A is singular (pole at s = 0)");
  return D - C * lu.solve(B);
}

// Higham (2005), "The scaling and squaring method for the matrix exponential revisited",
// Padé degree 13 with the theta_13 threshold.
Mat expm(const Mat& M) {
  const auto n = M.rows();
  require(M.cols() == n, "expm: matrix must be square");
  if (n == 0) return M;
  static const double b[] = {64764752532480000.0, 32382376266240000.0, 7771770303897600.0,
                             1187353796428800.0,  129060195264000.0,   10559470521600.0,
                             670442572800.0,      33522128640.0,       1323241920.0,
                             40840800.0,          960960.0,            16380.0,
                             182.0,               1.0};
  const double theta13 = 5.371920351148152;
  const double norm1 = M.cwiseAbs().colwise().sum().maxCoeff();
  int s = 0;
  if (norm1 > theta13) s = std::max(0, static_cast<int>(std::ceil(std::log2(norm1 / theta13))));
  const Mat A = M / std::pow(2.0, s);
  const Mat I = Mat::Identity(n, n);
  const Mat A2 = A * A, A4 = A2 * A2, A6 = A4 * A2;
  const Mat U = A * (A6 * (b[13] * A6 + b[11] * A4 + b[9] * A2) + b[7] * A6 + b[5] * A4 +
                     b[3] * A2 + b[1] * I);
  const Mat V = A6 * (b[12] * A6 + b[10] * A4 + b[8] * A2) + b[6] * A6 + b[4] * A4 + b[2] * A2 +
                b[0] * I;
  Mat R = (V - U).partialPivLu().solve(V + U);
  for (int i = 0; i < s; ++i) R = R * R;
  return R;
}

DiscreteStateSpace discretizeZoh(const StateSpace& ss, double Ts) {
  require(Ts > 0.0 && std::isfinite(Ts), "discretizeZoh: Ts must be > 0");
  ss.validate();
  const int n = ss.numStates(), m = ss.numInputs();
  DiscreteStateSpace d;
  d.Ts = Ts;
  d.C = ss.C;
  d.D = ss.D;
  if (n == 0) {
    d.Ad = Mat::Zero(0, 0);
    d.Bd = Mat::Zero(0, m);
    return d;
  }
  Mat M = Mat::Zero(n + m, n + m);
  M.topLeftCorner(n, n) = ss.A * Ts;
  M.topRightCorner(n, m) = ss.B * Ts;
  const Mat E = expm(M);
  d.Ad = E.topLeftCorner(n, n);
  d.Bd = E.topRightCorner(n, m);
  return d;
}

FohDiscretization discretizeFoh(const StateSpace& ss, double Ts) {
  require(Ts > 0.0 && std::isfinite(Ts), "discretizeFoh: Ts must be > 0");
  ss.validate();
  const int n = ss.numStates(), m = ss.numInputs();
  FohDiscretization f;
  f.d.Ts = Ts;
  f.d.C = ss.C;
  f.d.D = ss.D;
  if (n == 0) {
    f.d.Ad = Mat::Zero(0, 0);
    f.d.Bd = Mat::Zero(0, m);
    f.G2 = Mat::Zero(0, m);
    return f;
  }
  // exp([[A, B, 0], [0, 0, I], [0, 0, 0]] Ts) = [[Phi, G1, Ts G2], [0, I, Ts I], [0, 0, I]].
  Mat M = Mat::Zero(n + 2 * m, n + 2 * m);
  M.block(0, 0, n, n) = ss.A * Ts;
  M.block(0, n, n, m) = ss.B * Ts;
  M.block(n, n + m, m, m) = Mat::Identity(m, m) * Ts;
  const Mat E = expm(M);
  const Mat Phi = E.block(0, 0, n, n);
  const Mat G1 = E.block(0, n, n, m);
  f.G2 = E.block(0, n + m, n, m) / Ts;
  f.d.Ad = Phi;
  f.d.Bd = G1 + (Phi - Mat::Identity(n, n)) * f.G2;
  f.d.D = ss.D + ss.C * f.G2;
  return f;
}

}  // namespace fel
