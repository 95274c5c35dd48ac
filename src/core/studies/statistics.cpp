// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/studies/statistics.hpp"

#include <algorithm>
#include <cmath>

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace stats {

Interval wilson(long successes, long n, double z) {
  require(n >= 0 && successes >= 0 && successes <= n,
          "wilson: need 0 <= successes <= n (got " + std::to_string(successes) + " of " +
              std::to_string(n) + ")");
  require(z > 0.0, "wilson: z must be > 0");
  if (n == 0) return {0.0, 1.0};
  const double nn = static_cast<double>(n), p = static_cast<double>(successes) / nn, z2 = z * z;
  const double denom = 1.0 + z2 / nn;
  const double centre = (p + z2 / (2.0 * nn)) / denom;
  const double half = z * std::sqrt(p * (1.0 - p) / nn + z2 / (4.0 * nn * nn)) / denom;
  Interval iv{centre - half, centre + half};
  // The exact end points at 0/n and n/n (round-off would otherwise leave them at +-1e-17).
  if (successes == 0) iv.lo = 0.0;
  if (successes == n) iv.hi = 1.0;
  iv.lo = std::max(0.0, iv.lo);
  iv.hi = std::min(1.0, iv.hi);
  return iv;
}

double binomialHalfCdf(long k, long n) {
  require(n >= 0, "binomialHalfCdf: n must be >= 0");
  if (k < 0) return 0.0;
  if (k >= n) return 1.0;
  // log P(X = i) = log C(n, i) - n log 2, by the recurrence C(n, i) = C(n, i-1) (n-i+1)/i.
  double log_term = -static_cast<double>(n) * std::log(2.0);
  double sum = std::exp(log_term);
  for (long i = 1; i <= k; ++i) {
    log_term += std::log(static_cast<double>(n - i + 1)) - std::log(static_cast<double>(i));
    sum += std::exp(log_term);
  }
  return std::min(1.0, sum);
}

McNemar mcnemar(long b, long c) {
  require(b >= 0 && c >= 0, "mcnemar: the discordant counts must be >= 0");
  McNemar m;
  m.b = b;
  m.c = c;
  const long n = b + c;
  if (n == 0) return m;
  const long k = std::min(b, c);
  const double at_most = binomialHalfCdf(k, n), below = binomialHalfCdf(k - 1, n);
  m.p_exact = std::min(1.0, 2.0 * at_most);
  m.p_mid = std::min(1.0, 2.0 * (below + 0.5 * (at_most - below)));
  return m;
}

}  // namespace stats
}  // namespace fel
