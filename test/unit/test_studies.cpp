// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the study statistics and bookkeeping (core/studies): the Wilson interval and
// McNemar's test against closed-form values for small counts, shard selection, quantile bins,
// failure causes, plant features and the study summary.
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "feedback_error_learning/core/studies/plant_features.hpp"
#include "feedback_error_learning/core/studies/shards.hpp"
#include "feedback_error_learning/core/studies/statistics.hpp"
#include "feedback_error_learning/core/studies/study_summary.hpp"

using namespace fel;

TEST(Statistics, WilsonClosedFormAtTheEnds) {
  // x = 0: [0, z^2/(n + z^2)]; x = n: [n/(n + z^2), 1].
  const double z2 = stats::kZ95 * stats::kZ95;
  for (long n : {1L, 3L, 10L, 50L, 1000L}) {
    const auto lo = stats::wilson(0, n), hi = stats::wilson(n, n);
    EXPECT_EQ(lo.lo, 0.0);
    EXPECT_NEAR(lo.hi, z2 / (n + z2), 1e-15) << n;
    EXPECT_NEAR(hi.lo, n / (n + z2), 1e-15) << n;
    EXPECT_EQ(hi.hi, 1.0);
  }
}

TEST(Statistics, WilsonSmallCounts) {
  // 5/10 by hand: centre 1/2, half-width z sqrt(1/40 + z^2/400)/(1 + z^2/10).
  const double z = stats::kZ95, z2 = z * z;
  const double half = z * std::sqrt(0.025 + z2 / 400.0) / (1.0 + z2 / 10.0);
  const auto a = stats::wilson(5, 10);
  EXPECT_NEAR(a.lo, 0.5 - half, 1e-15);
  EXPECT_NEAR(a.hi, 0.5 + half, 1e-15);
  EXPECT_NEAR(a.lo, 0.2365930905, 1e-10);  // the printed tables' [0.2366, 0.7634]
  // The thesis's 44/50 and 49/50 (Noguchi Secs. 3.5, 5.7): 88 % [76.2, 94.4], 98 % [89.5, 99.6].
  EXPECT_NEAR(stats::wilson(44, 50).lo, 0.76195182617, 1e-10);
  EXPECT_NEAR(stats::wilson(44, 50).hi, 0.94382399849, 1e-10);
  EXPECT_NEAR(stats::wilson(49, 50).lo, 0.89504556410, 1e-10);
  EXPECT_NEAR(stats::wilson(49, 50).hi, 0.99646074073, 1e-10);
  // Every bound solves (x/n - p)^2 = z^2 p (1 - p)/n, the interval's definition.
  for (long n : {3L, 7L, 20L})
    for (long x = 1; x < n; ++x) {
      const auto iv = stats::wilson(x, n);
      for (double p : {iv.lo, iv.hi}) {
        const double ph = double(x) / double(n);
        EXPECT_NEAR((ph - p) * (ph - p), z2 * p * (1 - p) / double(n), 1e-14) << x << "/" << n;
      }
    }
  EXPECT_EQ(stats::wilson(0, 0).lo, 0.0);
  EXPECT_EQ(stats::wilson(0, 0).hi, 1.0);
  EXPECT_THROW(stats::wilson(4, 3), Error);
  EXPECT_THROW(stats::wilson(-1, 3), Error);
}

TEST(Statistics, BinomialHalfCdfExactFractions) {
  EXPECT_DOUBLE_EQ(stats::binomialHalfCdf(0, 5), 1.0 / 32.0);
  EXPECT_DOUBLE_EQ(stats::binomialHalfCdf(1, 5), 6.0 / 32.0);
  EXPECT_DOUBLE_EQ(stats::binomialHalfCdf(2, 12), 79.0 / 4096.0);  // 1 + 12 + 66
  EXPECT_DOUBLE_EQ(stats::binomialHalfCdf(5, 10), 638.0 / 1024.0);
  EXPECT_EQ(stats::binomialHalfCdf(-1, 4), 0.0);
  EXPECT_EQ(stats::binomialHalfCdf(4, 4), 1.0);
  EXPECT_EQ(stats::binomialHalfCdf(0, 0), 1.0);
  // Symmetry P(X <= k) + P(X <= n - k - 1) = 1 at a large n (log-space terms, whose rounding
  // errors add up over the ~5000 terms to about 2e-12 here).
  EXPECT_NEAR(stats::binomialHalfCdf(4900, 10000) + stats::binomialHalfCdf(5099, 10000), 1.0, 1e-10);
  EXPECT_NEAR(stats::binomialHalfCdf(4999, 10000), 0.5 - 0.5 * 0.007978646139382158, 1e-11);  // (1 - P(X = n/2))/2
  EXPECT_THROW(stats::binomialHalfCdf(1, -1), Error);
}

TEST(Statistics, McNemarExactAndMidP) {
  // b = 0, c = 5: p = 2 / 32, mid-p = 2 (0 + 1/64).
  auto m = stats::mcnemar(0, 5);
  EXPECT_DOUBLE_EQ(m.p_exact, 0.0625);
  EXPECT_DOUBLE_EQ(m.p_mid, 0.03125);
  // b = 1, c = 4: p = 2 * 6/32, mid-p = 2 (1/32 + 5/64).
  m = stats::mcnemar(1, 4);
  EXPECT_DOUBLE_EQ(m.p_exact, 0.375);
  EXPECT_DOUBLE_EQ(m.p_mid, 0.21875);
  // b = 2, c = 10: p = 2 * 79/4096, mid-p = 2 (13/4096 + 66/8192).
  m = stats::mcnemar(2, 10);
  EXPECT_DOUBLE_EQ(m.p_exact, 158.0 / 4096.0);
  EXPECT_DOUBLE_EQ(m.p_mid, 92.0 / 4096.0);
  EXPECT_DOUBLE_EQ(stats::mcnemar(10, 2).p_exact, m.p_exact);  // symmetric in b, c
  // Equal counts, and no discordant pair: no evidence either way.
  EXPECT_EQ(stats::mcnemar(3, 3).p_exact, 1.0);
  EXPECT_EQ(stats::mcnemar(3, 3).p_mid, 1.0);
  EXPECT_EQ(stats::mcnemar(0, 0).p_exact, 1.0);
  // Large counts stay finite and ordered.
  const auto big = stats::mcnemar(400, 600);
  EXPECT_GT(big.p_exact, 0.0);
  EXPECT_LT(big.p_exact, 1e-9);
  EXPECT_LT(big.p_mid, big.p_exact);
  EXPECT_THROW(stats::mcnemar(-1, 2), Error);
}

TEST(Shards, ParseShard) {
  EXPECT_EQ(study::parseShard("3/64"), (study::Shard{3, 64}));
  EXPECT_EQ(study::parseShard("1/1"), (study::Shard{1, 1}));
  for (const char* bad : {"0/3", "4/3", "3", "/3", "a/3", "3/", "-1/3", "1/3/4", "1.5/3", ""}) {
    try {
      study::parseShard(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const Error& e) {
      EXPECT_EQ(e.key(), "--shard") << bad;
    }
  }
}

TEST(Shards, EveryUnitExactlyOnceAndBalanced) {
  for (size_t units : {0u, 1u, 7u, 12u, 50u, 1000u})
    for (int n : {1, 2, 3, 5, 12, 64}) {
      std::multiset<size_t> seen;
      size_t smallest = units, largest = 0;
      for (int k = 1; k <= n; ++k) {
        const auto u = study::shardUnits(units, {k, n});
        EXPECT_TRUE(std::is_sorted(u.begin(), u.end()));
        for (size_t i : u) {
          EXPECT_EQ(i % static_cast<size_t>(n), static_cast<size_t>(k - 1));
          seen.insert(i);
        }
        smallest = std::min(smallest, u.size());
        largest = std::max(largest, u.size());
      }
      EXPECT_EQ(seen.size(), units) << units << " units, " << n << " shards";
      for (size_t i = 0; i < units; ++i) EXPECT_EQ(seen.count(i), 1u);
      EXPECT_LE(largest - smallest, 1u);
    }
  EXPECT_EQ(study::shardName({3, 64}), "shard-0003-of-0064");
  EXPECT_EQ(study::shardName({12345, 12345}), "shard-12345-of-12345");
  EXPECT_THROW(study::shardUnits(5, {0, 3}), Error);
}

TEST(StudySummary, QuantileEdgesAndBins) {
  const std::vector<double> v{10, 9, 8, 7, 6, 5, 4, 3, 2, 1};
  const auto e = study::quantileEdges(v, 5);
  EXPECT_EQ(e, (std::vector<double>{3, 5, 7, 9}));
  EXPECT_EQ(study::binOf(e, 1), 0u);
  EXPECT_EQ(study::binOf(e, 2.9), 0u);
  EXPECT_EQ(study::binOf(e, 3), 1u);
  EXPECT_EQ(study::binOf(e, 10), 4u);
  // Ties collapse bins but leave none empty.
  EXPECT_EQ(study::quantileEdges({1, 1, 1, 1, 2}, 5), (std::vector<double>{2}));
  EXPECT_TRUE(study::quantileEdges({4, 4, 4}, 5).empty());
  EXPECT_TRUE(study::quantileEdges({}, 5).empty());
  EXPECT_THROW(study::quantileEdges(v, 0), Error);
}

TEST(StudySummary, FailureCauseFollowsTheRuleInOrder) {
  const search::SuccessRule r;
  search::RunMetrics m;
  m.l2 = 1.0;
  m.final_rms = 1e-4;
  m.mid_rms = 1e-3;
  m.max_abs = 1.0;
  EXPECT_EQ(r.cause(m), search::FailureCause::kNone);
  m.final_rms = 0.5;
  EXPECT_EQ(r.cause(m), search::FailureCause::kNotConverged);
  m.final_rms = 5e-3;  // below rms_max but above the floor and not decreasing
  m.mid_rms = 5e-3;
  EXPECT_EQ(r.cause(m), search::FailureCause::kNotConverged);
  m.max_abs = 20.0;
  EXPECT_EQ(r.cause(m), search::FailureCause::kBlewUp);
  m.diverged = true;
  EXPECT_EQ(r.cause(m), search::FailureCause::kDiverged);
  for (auto c : {search::FailureCause::kNone, search::FailureCause::kDiverged, search::FailureCause::kBlewUp,
                 search::FailureCause::kNotConverged})
    EXPECT_EQ(search::parseCause(search::causeName(c)), c);
  EXPECT_THROW(search::parseCause("exploded"), Error);
}

TEST(StudySummary, PlantFeatures) {
  // (s + 2)/(s^2 + 3 s + 2): poles -1, -2; zero -2; b1/a2 = 1.
  auto f = search::plantFeatures({1.0, 3.0, 2.0, 1.0, 2.0});
  EXPECT_EQ(f.poles, search::PoleClass::kStableReal);
  EXPECT_DOUBLE_EQ(f.zero, -2.0);
  EXPECT_DOUBLE_EQ(f.b1_over_a2, 1.0);
  // The loop with K = 1 (a constant): s^2 + 4 s + 4 = (s + 2)^2, fastest pole 2.
  const TransferFunction one(Polynomial({1.0}), Polynomial({1.0}));
  EXPECT_NEAR(search::plantFeatures({1.0, 3.0, 2.0, 1.0, 2.0}, one).loop_pole, 2.0, 1e-6);
  // With the thesis's K_fb (0.505 s + 0.5)/(0.01 s + 1) the loop is
  // (s^2 + 3 s + 2)(0.01 s + 1) + (s + 2)(0.505 s + 0.5) = 0.01 s^3 + 1.535 s^2 + 4.53 s + 3.
  const Polynomial cl({0.01, 1.0 + 0.03 + 0.505, 3.0 + 0.02 + 0.5 + 1.01, 2.0 + 1.0});
  double fastest = 0.0;
  for (const auto& r : cl.roots()) fastest = std::max(fastest, std::abs(r));
  EXPECT_NEAR(f.loop_pole, fastest, 1e-9 * fastest);
  EXPECT_EQ(search::plantFeatures({1.0, 1.0, 5.0, 1.0, 1.0}).poles, search::PoleClass::kStableComplex);
  EXPECT_EQ(search::plantFeatures({1.0, -3.0, 2.0, 1.0, 1.0}).poles, search::PoleClass::kUnstableReal);
  EXPECT_EQ(search::plantFeatures({-1.0, 1.0, -5.0, 1.0, 1.0}).poles, search::PoleClass::kUnstableComplex);
  EXPECT_EQ(search::plantFeatures({1.0, 3.0, 0.0, 1.0, 1.0}).poles, search::PoleClass::kUnstableReal);  // pole at 0
  EXPECT_TRUE(std::isinf(search::plantFeatures({1.0, 3.0, 2.0, 0.0, 1.0}).zero));
  EXPECT_THROW(search::plantFeatures({0.0, 3.0, 2.0, 1.0, 1.0}), Error);
  EXPECT_EQ(search::parsePoleClass("unstable_complex"), search::PoleClass::kUnstableComplex);
  EXPECT_THROW(search::parsePoleClass("stable"), Error);
}

TEST(StudySummary, CountsPairsAndFeatureBins) {
  using search::FailureCause;
  auto feat = [](double zero) {
    search::PlantFeatures f;
    f.zero = zero;
    f.b1_over_a2 = -zero;
    f.loop_pole = 100.0 * -zero;
    f.poles = zero < -2.5 ? search::PoleClass::kStableComplex : search::PoleClass::kStableReal;
    return f;
  };
  // Plants 1..4; A fails 2 (diverged) and 4 (blew up); B fails 4 (not converged) only.
  std::vector<study::Outcome> rows;
  const FailureCause a[] = {FailureCause::kNone, FailureCause::kDiverged, FailureCause::kNone, FailureCause::kBlewUp};
  const FailureCause b[] = {FailureCause::kNone, FailureCause::kNone, FailureCause::kNone, FailureCause::kNotConverged};
  for (int p = 1; p <= 4; ++p) rows.push_back({"A", p, a[p - 1], feat(-double(p))});
  for (int p = 4; p >= 1; --p) rows.push_back({"B", p, b[p - 1], feat(-double(p))});  // any order
  const auto s = study::summarize(rows, 2);
  ASSERT_EQ(s.methods, (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(s.plants, (std::vector<int>{1, 2, 3, 4}));
  const auto& ma = s.per_method[0];
  EXPECT_EQ(ma.successes, 2);
  EXPECT_EQ(ma.runs, 4);
  EXPECT_EQ(ma.diverged, 1);
  EXPECT_EQ(ma.blew_up, 1);
  EXPECT_EQ(ma.not_converged, 0);
  EXPECT_EQ(ma.failed, (std::vector<int>{2, 4}));
  EXPECT_EQ(ma.diverged_plants, (std::vector<int>{2}));
  EXPECT_DOUBLE_EQ(ma.wilson.lo, stats::wilson(2, 4).lo);
  EXPECT_EQ(s.per_method[1].not_converged, 1);
  ASSERT_EQ(s.pairs.size(), 1u);
  EXPECT_EQ(s.pairs[0].both, 2);
  EXPECT_EQ(s.pairs[0].only_a, 0);
  EXPECT_EQ(s.pairs[0].only_b, 1);
  EXPECT_EQ(s.pairs[0].neither, 1);
  EXPECT_DOUBLE_EQ(s.pairs[0].test.p_exact, 1.0);
  // Poles: 2 classes; zero: halves [-4, -2) = plants 4, 3 and [-2, -1] = plants 2, 1.
  ASSERT_EQ(s.features.size(), 4u);
  EXPECT_TRUE(s.features[0].categorical);
  ASSERT_EQ(s.features[0].bins.size(), 2u);
  EXPECT_EQ(s.features[0].bins[0].label, "stable_real");
  EXPECT_EQ(s.features[0].bins[0].plants, 2);
  EXPECT_EQ(s.features[0].bins[0].failures, (std::vector<long>{1, 0}));
  EXPECT_EQ(s.features[0].bins[1].failures, (std::vector<long>{1, 1}));
  const auto& zero = s.features[1];
  EXPECT_EQ(zero.feature, "zero");
  ASSERT_EQ(zero.bins.size(), 2u);
  EXPECT_EQ(zero.bins[0].lo, -4.0);
  EXPECT_EQ(zero.bins[0].hi, -2.0);
  EXPECT_EQ(zero.bins[1].hi, -1.0);
  EXPECT_EQ(zero.bins[0].failures, (std::vector<long>{1, 1}));  // plant 4
  EXPECT_EQ(zero.bins[1].failures, (std::vector<long>{1, 0}));  // plant 2
  // A method without every plant, or a plant twice, is refused.
  rows.pop_back();
  EXPECT_THROW(study::summarize(rows), Error);
  rows.push_back({"B", 2, FailureCause::kNone, feat(-2)});
  EXPECT_THROW(study::summarize(rows), Error);
}
