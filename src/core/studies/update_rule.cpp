// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/studies/update_rule.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

using cd = std::complex<double>;

void SweepTable::validate() const {
  require(!eta.empty() && !n.empty(), "sweep table: needs at least one eta row and one N column");
  require(values.rows() == static_cast<int>(eta.size()) && values.cols() == static_cast<int>(n.size()),
          "sweep table: values must be " + std::to_string(eta.size()) + "x" + std::to_string(n.size()));
}

std::vector<std::array<double, 3>> rowMinima(const SweepTable& t, TieBreak tie) {
  t.validate();
  std::vector<std::array<double, 3>> pts;
  for (int i = 0; i < t.values.rows(); ++i) {
    int best = -1;
    for (int j = 0; j < t.values.cols(); ++j) {
      const double v = t.values(i, j);
      if (!std::isfinite(v)) continue;
      if (best < 0 || v < t.values(i, best) || (tie == TieBreak::kLast && v == t.values(i, best))) best = j;
    }
    if (best >= 0) pts.push_back({t.eta[static_cast<size_t>(i)], t.n[static_cast<size_t>(best)], t.values(i, best)});
  }
  return pts;
}

QuadSurface fitQuadSurface(const std::vector<std::array<double, 3>>& points) {
  require(points.size() >= 5, "surface fit: needs at least 5 points (5 coefficients)");
  // Normal equations (6.7)-(6.12), solved by a rank-revealing QR of the design matrix (the same
  // least-squares solution, better conditioned than inverting sum phi phi^T).
  Mat X(static_cast<int>(points.size()), 5);
  Vec y(static_cast<int>(points.size()));
  for (size_t k = 0; k < points.size(); ++k) {
    const double eta = points[k][0], n = points[k][1];
    X.row(static_cast<int>(k)) << eta * eta, n * n, eta, n, 1.0;
    y(static_cast<int>(k)) = points[k][2];
  }
  // Column scaling so that eta^2 ~ 1e-8 and N^2 ~ 100 do not ruin the rank decision.
  const Vec s = X.colwise().norm().transpose();
  for (int j = 0; j < 5; ++j) require(s(j) > 0.0, "surface fit: a regressor is identically zero");
  const Mat Xs = X * s.cwiseInverse().asDiagonal();
  Eigen::ColPivHouseholderQR<Mat> qr(Xs);
  require(qr.rank() == 5, "surface fit: the points do not determine the 5 coefficients (rank " +
                              std::to_string(qr.rank()) + ")");
  const Vec c = qr.solve(y).cwiseQuotient(s);
  return {c(0), c(1), c(2), c(3), c(4)};
}

namespace {

// A real root of t^3 + a2 t^2 + a1 t + a0 (Cardano / trigonometric): the largest one.
double largestRealCubicRoot(double a2, double a1, double a0) {
  const double Q = (3.0 * a1 - a2 * a2) / 9.0;
  const double R = (9.0 * a2 * a1 - 27.0 * a0 - 2.0 * a2 * a2 * a2) / 54.0;
  const double disc = Q * Q * Q + R * R;
  if (disc >= 0.0) {
    const double sq = std::sqrt(disc);
    return std::cbrt(R + sq) + std::cbrt(R - sq) - a2 / 3.0;
  }
  const double th = std::acos(std::clamp(R / std::sqrt(-Q * Q * Q), -1.0, 1.0));
  const double m = 2.0 * std::sqrt(-Q);
  const double pi = 3.14159265358979323846;
  double best = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < 3; ++k) best = std::max(best, m * std::cos((th + 2.0 * pi * k) / 3.0) - a2 / 3.0);
  return best;
}

}  // namespace

std::vector<cd> ferrariQuartic(double D, double E, double F, double G, double H) {
  require(D != 0.0 && std::isfinite(D), "quartic: leading coefficient D must be non-zero");
  // (6.33)-(6.34): eta = z - E/(4D), z^4 + p z^2 + q z + r = 0.
  const double p = -3.0 * E * E / (8.0 * D * D) + F / D;
  const double q = E * E * E / (8.0 * D * D * D) - E * F / (2.0 * D * D) + G / D;
  const double r = -3.0 * E * E * E * E / (256.0 * D * D * D * D) + E * E * F / (16.0 * D * D * D) -
                   E * G / (4.0 * D * D) + H / D;
  const double shift = -E / (4.0 * D);
  std::vector<cd> roots;
  const double scale = std::max({std::abs(p), std::sqrt(std::abs(r)), std::cbrt(std::abs(q)), 1e-300});
  if (std::abs(q) <= 1e-14 * scale * scale * scale) {
    // Biquadratic: z^2 = (-p +/- sqrt(p^2 - 4r)) / 2.
    const cd d = std::sqrt(cd(p * p - 4.0 * r, 0.0));
    for (cd w : {(-p + d) / 2.0, (-p - d) / 2.0}) {
      const cd z = std::sqrt(w);
      roots.push_back(shift + z);
      roots.push_back(shift - z);
    }
    return roots;
  }
  // (6.36): resolvent cubic t^3 - p t^2 - 4 r t + (4 p r - q^2) = 0; its largest real root
  // t0 >= p (the cubic is -q^2 <= 0 at t = p), so sqrt(t0 - p) is real.
  const double t0 = largestRealCubicRoot(-p, -4.0 * r, 4.0 * p * r - q * q);
  const cd s = std::sqrt(cd(t0 - p, 0.0));
  // (6.37)-(6.38)
  const cd d12 = std::sqrt(-t0 - p + 2.0 * q / s);
  const cd d34 = std::sqrt(-t0 - p - 2.0 * q / s);
  roots.push_back(shift + 0.5 * (-s + d12));
  roots.push_back(shift + 0.5 * (-s - d12));
  roots.push_back(shift + 0.5 * (s + d34));
  roots.push_back(shift + 0.5 * (s - d34));
  return roots;
}

UpdateRuleResult invertSurfaces(const QuadSurface& Es, const QuadSurface& Ts, double E_mr, double T_sr,
                                double n_max, double eta_lo, double eta_hi) {
  const double a1 = Es.a, b1 = Es.b, c1 = Es.c, d1 = Es.d, e1 = Es.e;
  const double a2 = Ts.a, b2 = Ts.b, c2 = Ts.c, d2 = Ts.d, e2 = Ts.e;
  const double den = d1 * b2 - d2 * b1;
  require(den != 0.0, "update rule: d1 b2 - d2 b1 = 0, N cannot be eliminated");
  UpdateRuleResult res;
  // (6.30)
  res.A = -(a1 * b2 - a2 * b1) / den;
  res.B = -(c1 * b2 - c2 * b1) / den;
  res.C = (b2 * E_mr - b1 * T_sr - (e1 * b2 - e2 * b1)) / den;
  const double A = res.A, B = res.B, C = res.C;
  // (6.32); H uses the target E_mr (the source prints E~_mb, a typo)
  const double D = b1 * A * A;
  const double E = 2.0 * b1 * A * B;
  const double F = a1 + b1 * (B * B + 2.0 * A * C) + d1 * A;
  const double G = 2.0 * b1 * B * C + c1 + d1 * B;
  const double H = b1 * C * C + d1 * C + e1 - E_mr;
  res.quartic = {D, E, F, G, H};
  const auto roots = ferrariQuartic(D, E, F, G, H);
  double best_dist = std::numeric_limits<double>::infinity();
  for (const cd& eta : roots) {
    UpdateRuleCandidate c;
    c.eta = eta;
    c.n = A * eta * eta + B * eta + C;  // (6.39)
    const double tol = 1e-9 * std::max(1.0, std::abs(eta));
    if (std::abs(eta.imag()) > tol) c.reason = "complex eta";
    else if (!(eta.real() > 0.0 && eta.real() < 1.0)) c.reason = "eta outside (0, 1)";
    else if (c.n.real() < 0.0) c.reason = "negative N";
    else if (c.n.real() > n_max) c.reason = "large N (> n_max)";
    else c.accepted = true;
    if (c.accepted) {
      const double x = eta.real();
      const double dist = x < eta_lo ? eta_lo - x : x > eta_hi ? x - eta_hi : 0.0;
      if (dist < best_dist || (dist == best_dist && x < res.eta)) {
        best_dist = dist;
        res.found = true;
        res.eta = x;
        res.n = c.n.real();
      }
    }
    res.candidates.push_back(c);
  }
  if (res.found) res.n_rounded = std::max(1, static_cast<int>(std::lround(res.n)));
  return res;
}

}  // namespace fel
