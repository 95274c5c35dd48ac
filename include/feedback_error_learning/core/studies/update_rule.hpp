// SPDX-License-Identifier: BSD-3-Clause
/// @file update_rule.hpp
/// The learning-rate / count-threshold update rule of Morita (2022), Ch. 6.4: least-squares
/// quadratic surfaces f(eta, N) = a eta^2 + b N^2 + c eta + d N + e (no cross term, (6.1)-(6.28))
/// fitted to the row minima of a sweep table, and their inversion for targets (E_mr, T_sr):
/// eliminating N^2 gives N = A eta^2 + B eta + C (6.29)-(6.30); substituting into the E surface
/// gives the quartic D eta^4 + E eta^3 + F eta^2 + G eta + H = 0 (6.31)-(6.32), solved in closed
/// form by Ferrari's method (6.33)-(6.38). Candidates with eta outside (0, 1), complex roots,
/// negative or too large N are discarded (6.39).
#pragma once

#include <array>
#include <complex>
#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// f(eta, N) = a eta^2 + b N^2 + c eta + d N + e.
struct QuadSurface {
  double a = 0, b = 0, c = 0, d = 0, e = 0;
  double operator()(double eta, double n) const { return a * eta * eta + b * n * n + c * eta + d * n + e; }
};

/// A sweep table: values(i, j) at eta[i], n[j] (Morita Tables 6.1-6.4 layout).
struct SweepTable {
  std::vector<double> eta;
  std::vector<double> n;
  Mat values;
  void validate() const;
};

/// How a tie between equal row entries is broken.
enum class TieBreak { kFirst, kLast };

/// One point per eta row: (eta, N at the row minimum, the minimum): our reading of the points
/// Morita fits in Sec. 6.4.1-6.4.2 ("the combinations of eta and N_eps that give the minimum");
/// it reproduces the published surfaces.
std::vector<std::array<double, 3>> rowMinima(const SweepTable& t, TieBreak tie = TieBreak::kFirst);

/// Least squares over points (eta, N, y): [a b c d e] = (sum phi phi^T)^{-1} sum phi y,
/// phi = [eta^2, N^2, eta, N, 1] ((6.12)/(6.26)). @throws Error with fewer than 5 points or a
/// rank-deficient design.
QuadSurface fitQuadSurface(const std::vector<std::array<double, 3>>& points);

/// The row-minimum fit the thesis uses.
inline QuadSurface fitRowMinima(const SweepTable& t, TieBreak tie = TieBreak::kFirst) {
  return fitQuadSurface(rowMinima(t, tie));
}

/// Roots of z^4 coefficients {D, E, F, G, H} (descending) by Ferrari's method (6.33)-(6.38),
/// with the resolvent cubic t^3 - p t^2 - 4 r t + 4 p r - q^2 = 0 solved by Cardano.
/// @throws Error if D == 0.
std::vector<std::complex<double>> ferrariQuartic(double D, double E, double F, double G, double H);

/// A candidate (eta, N) of the update rule.
struct UpdateRuleCandidate {
  std::complex<double> eta;
  std::complex<double> n;
  bool accepted = false;
  std::string reason;  ///< why it was rejected ("complex eta", "eta outside (0, 1)", ...)
};

/// The result of inverting the surfaces for (E_mr, T_sr).
struct UpdateRuleResult {
  double A = 0, B = 0, C = 0;                 ///< N = A eta^2 + B eta + C   (6.30)
  std::array<double, 5> quartic{};            ///< D, E, F, G, H             (6.32)
  std::vector<UpdateRuleCandidate> candidates;
  bool found = false;
  double eta = 0.0;     ///< the chosen learning rate
  double n = 0.0;       ///< its N (unrounded)
  int n_rounded = 0;    ///< max(1, round(n))
};

/// Inverts E(eta, N) = E_mr, T(eta, N) = T_sr.
/// @param n_max candidates with N > n_max are "large" and discarded (the thesis rejects
///        N = 37.7 and keeps 20; our default 30 sits between, see doc/methods.md, 'The
///        update rule of Morita Ch. 6')
/// @param eta_lo, eta_hi the swept eta range: among accepted candidates the one nearest to it
///        (0 inside) is chosen, ties to the smaller eta (the thesis gives no rule)
UpdateRuleResult invertSurfaces(const QuadSurface& E, const QuadSurface& T, double E_mr, double T_sr,
                                double n_max = 30.0, double eta_lo = 0.0, double eta_hi = 1.0);

}  // namespace fel
