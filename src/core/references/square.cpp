// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/references/square.hpp"

#include <cmath>

namespace fel {

void SquareReference::Params::validate() const {
  require(period > 0.0 && std::isfinite(period), "square: period must be > 0 [s]");
  require(duty > 0.0 && duty < 1.0, "square: duty must be in (0, 1)");
  require(std::isfinite(amplitude) && std::isfinite(offset) && std::isfinite(delay),
          "square: amplitude, offset and delay must be finite");
}

SquareReference::SquareReference(Params p) : p_(p) { p_.validate(); }

void SquareReference::sample(double t, double& r, double& r_dot, double& r_ddot) const {
  double ph = std::fmod(t - p_.delay, p_.period) / p_.period;
  if (ph < 0.0) ph += 1.0;
  // A tiny tolerance so that a sample exactly at a switching instant is not decided by round-off.
  r = p_.offset + (ph < p_.duty - 1e-12 ? p_.amplitude : -p_.amplitude);
  r_dot = 0.0;
  r_ddot = 0.0;
}

double SquareReference::nextBreak(double t) const {
  // Edges at delay + n period and delay + (n + duty) period; the first one after t (with the
  // sample()'s tolerance, so that t at an edge gives the following one).
  const double P = p_.period;
  const double n = std::floor((t - p_.delay) / P);
  for (int j = 0; j < 3; ++j) {
    for (double frac : {0.0, p_.duty}) {
      const double e = p_.delay + (n + j + frac) * P;
      if (e > t + 1e-12 * P) return e;
    }
  }
  return p_.delay + (n + 3.0) * P;  // not reached
}

void SquareReference::peaks(double& r, double& r_dot, double& r_ddot) const {
  r = std::abs(p_.offset) + std::abs(p_.amplitude);
  r_dot = r_ddot = 0.0;
}

}  // namespace fel
