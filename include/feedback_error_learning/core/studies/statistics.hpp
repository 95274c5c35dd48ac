// SPDX-License-Identifier: BSD-3-Clause
/// @file statistics.hpp
/// The statistics of a Monte-Carlo study of success / failure outcomes: the Wilson score
/// interval of a success rate, and McNemar's test of two methods run on the same plants
/// (exact, with its mid-p). Closed forms only, no special-function library.
#pragma once

namespace fel {
namespace stats {

/// z of a two-sided 95 % interval: the 97.5 % quantile of the standard normal.
constexpr double kZ95 = 1.959963984540054;

/// A closed interval [lo, hi].
struct Interval {
  double lo = 0.0;
  double hi = 1.0;
};

/// The Wilson score interval of a binomial proportion: the p with
/// (x/n - p)^2 <= z^2 p (1 - p) / n, i.e.
///   (x/n + z^2/(2n) -+ z sqrt(x/n (1 - x/n)/n + z^2/(4n^2))) / (1 + z^2/n).
/// Unlike the normal (Wald) interval it stays inside [0, 1] and does not collapse at 0/n or
/// n/n. n = 0 gives [0, 1]. @throws Error unless 0 <= successes <= n and z > 0.
Interval wilson(long successes, long n, double z = kZ95);

/// P(X <= k) for X ~ Binomial(n, 1/2) (0 for k < 0, 1 for k >= n). Summed term by term in
/// log space, so it neither overflows nor underflows for n in the tens of thousands (absolute
/// error about 1e-12 at n = 10^4). @throws Error if n < 0.
double binomialHalfCdf(long k, long n);

/// McNemar's test of paired binary outcomes: of the plants where the two methods disagree,
/// b succeed with the first only and c with the second only. Under the null hypothesis (both
/// methods succeed equally often) b ~ Binomial(b + c, 1/2).
struct McNemar {
  long b = 0, c = 0;
  /// Exact two-sided p-value: min(1, 2 P(X <= min(b, c))); 1 when b + c = 0.
  double p_exact = 1.0;
  /// Mid-p: min(1, 2 [P(X < min(b, c)) + P(X = min(b, c)) / 2]) (less conservative).
  double p_mid = 1.0;
};
/// @throws Error if b < 0 or c < 0.
McNemar mcnemar(long b, long c);

}  // namespace stats
}  // namespace fel
