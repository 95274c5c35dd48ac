// SPDX-License-Identifier: BSD-3-Clause
// LatencyStats: the realtime loop's wake-up and input-latency statistics (histogram quantiles).
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <vector>

#include "feedback_error_learning/core/sim/latency_stats.hpp"

using fel::LatencyStats;

TEST(LatencyStats, QuantilesBoundTheExactOnesFromAboveWithinOneBin) {
  std::mt19937 rng(7);
  std::lognormal_distribution<double> d(std::log(80e-6), 0.8);  // ~80 us with a long tail
  LatencyStats s;
  std::vector<double> v;
  for (int i = 0; i < 20000; ++i) {
    v.push_back(d(rng));
    s.record(v.back());
  }
  std::sort(v.begin(), v.end());
  for (double q : {0.5, 0.9, 0.99, 0.999}) {
    const double exact = v[static_cast<std::size_t>(std::ceil(q * v.size())) - 1];
    const double got = s.quantile(q);
    EXPECT_GE(got, exact) << "q = " << q;
    EXPECT_LE(got, exact * std::pow(10.0, 1.0 / LatencyStats::kBinsPerDecade) * (1 + 1e-12)) << "q = " << q;
  }
  EXPECT_EQ(s.max(), v.back());
  EXPECT_EQ(s.quantile(1.0), v.back());
  EXPECT_EQ(s.count(), 20000u);
  double sum = 0;
  for (double x : v) sum += x;
  EXPECT_NEAR(s.mean(), sum / v.size(), 1e-15);
}

TEST(LatencyStats, CountAboveIsExactAtBinEdgesAndClampsOutliers) {
  LatencyStats s;
  for (int i = 0; i < 990; ++i) s.record(100e-6);
  for (int i = 0; i < 10; ++i) s.record(2e-3);
  s.record(-5e-6);  // woke early: counts as 0
  s.record(100.0);  // beyond 10 s: last bin, exact max
  EXPECT_EQ(s.count(), 1002u);
  EXPECT_EQ(s.countAbove(1e-3), 11u);
  EXPECT_EQ(s.countAbove(LatencyStats::upperEdge(LatencyStats::binOf(100e-6))), 11u);
  EXPECT_EQ(s.max(), 100.0);
  EXPECT_LT(s.quantile(0.5), 113e-6);
  EXPECT_GE(s.quantile(0.5), 100e-6);
  s.reset();
  EXPECT_EQ(s.count(), 0u);
  EXPECT_EQ(s.quantile(0.99), 0.0);
}
