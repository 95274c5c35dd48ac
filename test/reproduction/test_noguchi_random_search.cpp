// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011, the random-plant searches: Sec. 3.5 (Tables 1-5, PIT-FEL, alpha = 100),
// Sec. 4.6 (Tables 6-9, improved PIT-FEL, variable gain sigma = 1e4, re-tuned K_fb),
// Sec. 5.7 (Tables 10-13, VFEL, variable gain sigma = 1e4). 150 plants x 1000 s plus the 13
// re-tuned runs x 5000 s at Ts = 1 ms: all of them run once, in one parallel batch on all
// cores, the first time a test needs them, and every test reads the shared results.
//
// Where our reproduction differs from the printed marks, the test asserts what we find and
// doc/reproduction/random_search.md explains why.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <limits>
#include <set>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/studies/random_search.hpp"

using namespace fel;
using fel::config::SearchRun;

namespace {

const std::string kData = std::string(FEL_SOURCE_DIR) + "/data/noguchi";

bool lawsAvailable() {
  const auto ids = config::lawIds();
  for (const char* id : {"pit_fel", "pit_fel_improved", "vfel"})
    if (std::find(ids.begin(), ids.end(), id) == ids.end()) return false;
  return true;
}

const char* methodOf(int chapter) {
  return chapter == 3 ? "pit_fel" : chapter == 4 ? "pit_fel_improved" : "vfel";
}

struct AllRuns {
  std::map<int, std::vector<SearchRun>> table, retuned;  // by chapter
  double wall = 0.0;
};

const AllRuns& allRuns() {
  static const AllRuns runs = [] {
    AllRuns r;
    std::vector<config::SearchJob> jobs;
    std::vector<std::pair<int, bool>> tag;  // chapter, retuned
    const auto retuned = config::readRetuned(kData + "/retuned.csv");
    for (int ch : {3, 4, 5}) {
      const auto plants =
          config::readPlantCsv(kData + "/random_search_ch" + std::to_string(ch) + "_plants.csv");
      config::SearchOptions o;  // the thesis setting and our documented defaults
      o.method = methodOf(ch);
      for (size_t i = 0; i < plants.size(); ++i) {
        jobs.push_back({static_cast<int>(i + 1), plants[i], o});
        tag.emplace_back(ch, false);
      }
      for (const auto& rt : retuned) {
        if (rt.chapter != ch) continue;
        config::SearchJob j{rt.number, plants[static_cast<size_t>(rt.number - 1)], o};
        if (!std::isnan(rt.alpha)) j.options.alpha = rt.alpha;
        if (rt.has_K) j.options.K = TransferFunction(rt.K_num, rt.K_den);
        j.options.horizon = rt.horizon;
        jobs.push_back(j);
        tag.emplace_back(ch, true);
      }
    }
    // Longest first, so the 5000 s runs do not end up alone on one core at the end.
    std::vector<size_t> order(jobs.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
      return jobs[a].options.horizon > jobs[b].options.horizon;
    });
    std::vector<config::SearchJob> sorted;
    for (size_t i : order) sorted.push_back(jobs[i]);
    const auto t0 = std::chrono::steady_clock::now();
    const auto res = config::runSearch(sorted, 0);
    r.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::vector<SearchRun> back(jobs.size());
    for (size_t k = 0; k < order.size(); ++k) back[order[k]] = res[k];
    for (size_t i = 0; i < jobs.size(); ++i)
      (tag[i].second ? r.retuned : r.table)[tag[i].first].push_back(back[i]);
    std::printf("[ search   ] %zu runs (150 x 1000 s + %zu re-tuned x 5000 s) in %.1f s wall\n",
                jobs.size(), jobs.size() - 150, r.wall);
    return r;
  }();
  return runs;
}


const std::vector<config::PrintedResult>& printed() {
  static const auto p = config::readPrintedResults(kData + "/printed_results.csv");
  return p;
}

std::vector<int> failedSet(const std::vector<SearchRun>& runs) {
  std::vector<int> f;
  for (const auto& r : runs)
    if (!r.success) f.push_back(r.number);
  return f;
}

const SearchRun& byNumber(const std::vector<SearchRun>& runs, int no) {
  for (const auto& r : runs)
    if (r.number == no) return r;
  throw std::runtime_error("no run for plant " + std::to_string(no));
}

std::string listOf(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ", ") + std::to_string(x);
  return "{" + s + "}";
}

config::Agreement report(int ch) {
  const auto& runs = allRuns().table.at(ch);
  const auto a = config::compareWithPrinted(runs, printed(), ch);
  std::vector<double> r = a.ratios;
  std::sort(r.begin(), r.end());
  std::printf("[ Ch. %d    ] ours %d/50 (failed %s), printed %d/50 (failed %s); L2 ours/printed over the "
              "printed successes: min %.3f, quartiles %.3f / %.3f / %.3f, max %.3f; within 5 %%: %d/%d\n",
              ch, a.ours_success, listOf(a.ours_failed).c_str(), a.printed_success,
              listOf(a.printed_failed).c_str(), r.front(), r[r.size() / 4], a.median_ratio,
              r[3 * r.size() / 4], r.back(), a.within5, a.printed_success);
  return a;
}

#define REQUIRE_LAWS()                                                                      \
  if (!lawsAvailable()) GTEST_SKIP() << "the linear FEL laws (pit_fel, pit_fel_improved, "  \
                                        "vfel) are not registered in this build"

}  // namespace

// Sec. 3.5, Tables 3-4: 44/50 succeed; the failures are exactly No. 19, 20, 25, 29, 39, 46;
// for at least 40 of the 44 successes our L2 norm is within 5 % of the printed one.
TEST(NoguchiRandomSearch, Sec3_5_PitFel_FailuresExactlyThePrintedOnes_L2Within5Percent) {
  REQUIRE_LAWS();
  const auto a = report(3);
  EXPECT_EQ(a.ours_failed, (std::vector<int>{19, 20, 25, 29, 39, 46}));
  EXPECT_EQ(a.ours_success, 44);
  EXPECT_GE(a.within5, 40);
  EXPECT_NEAR(a.median_ratio, 1.0, 0.02);
}

// Sec. 4.6, Tables 8-9: at least 40 of the 44 printed successes succeed with L2 within 5 %;
// the printed failures No. 5, 19, 23, 29 fail; No. 34 and 46 are reported.
// What we find (doc/reproduction/random_search.md): the failure set is the printed one. No. 5
// and 19 diverge; No. 23 and 29 recover after a blow-up (max |e| 1.2e3 and 1.0e2 against a unit
// reference), which the rule's peak bound (10) calls a failure; without that bound No. 23 would
// count as a success.
TEST(NoguchiRandomSearch, Sec4_6_PitFelImproved_PrintedSuccessesAndFailures) {
  REQUIRE_LAWS();
  const auto a = report(4);
  const auto& runs = allRuns().table.at(4);
  EXPECT_GE(a.within5, 40);
  EXPECT_NEAR(a.median_ratio, 1.0, 0.02);
  EXPECT_EQ(a.ours_failed, (std::vector<int>{5, 19, 23, 29, 34, 46}));
  const SearchRun& no23 = byNumber(runs, 23);
  std::printf("[ Ch. 4    ] No. 23: max |e| %.4g, L2 %.4g, final RMS %.3g; No. 29: max |e| %.4g\n",
              no23.metrics.max_abs, no23.metrics.l2, no23.metrics.final_rms,
              byNumber(runs, 29).metrics.max_abs);
  EXPECT_GT(no23.metrics.max_abs, 100.0) << "the blow-up of No. 23";
  search::SuccessRule no_peak;
  no_peak.peak_max = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(no_peak.succeeded(no23.metrics)) << "No. 23 converges after its blow-up";
}

// Sec. 4.6: "No. 1 (6.8761) and No. 47 (3.8099) have a large initial overshoot, hence a large
// L2 norm, but learning succeeded" — they are the two largest peaks among the printed
// successes, above the unit reference amplitude, and they succeed.
TEST(NoguchiRandomSearch, Sec4_6_No1And47_LargeOvershootButSuccess) {
  REQUIRE_LAWS();
  const auto& runs = allRuns().table.at(4);
  std::vector<std::pair<double, int>> peaks;
  for (const auto& p : printed())
    if (p.chapter == 4 && !p.failed) peaks.emplace_back(byNumber(runs, p.number).metrics.max_abs, p.number);
  std::sort(peaks.rbegin(), peaks.rend());
  ASSERT_GE(peaks.size(), 3u);
  std::printf("[ Ch. 4    ] largest peaks of the printed successes: No. %d %.3g, No. %d %.3g, next No. %d %.3g\n",
              peaks[0].second, peaks[0].first, peaks[1].second, peaks[1].first, peaks[2].second,
              peaks[2].first);
  const std::set<int> top{peaks[0].second, peaks[1].second};
  EXPECT_EQ(top, (std::set<int>{1, 47}));
  EXPECT_GT(peaks[1].first, 2.0);
  for (int no : {1, 47}) EXPECT_TRUE(byNumber(runs, no).success) << "No. " << no;
}

// Sec. 4.6: No. 34 and 46 (printed L2 859.09 and 259708) have the fastest loop poles of all
// 150 plants (|s| = 1.1e4 and 2.2e3 rad/s with K_fb's gain 50.5 at high frequency): at
// Ts = 1 ms the sampled-data loop is unstable even without learning, so they diverge.
TEST(NoguchiRandomSearch, Sec4_6_No34And46_DivergeAlsoWithFeedbackOnly) {
  REQUIRE_LAWS();
  const auto& runs = allRuns().table.at(4);
  const auto plants = config::readPlantCsv(kData + "/random_search_ch4_plants.csv");
  for (int no : {34, 46}) {
    const auto& r = byNumber(runs, no);
    std::printf("[ Ch. 4    ] No. %d: diverged %d at %.3f s, L2 up to then %.4g\n", no,
                r.metrics.diverged, r.diverged_at, r.metrics.l2);
    EXPECT_TRUE(r.metrics.diverged) << "No. " << no;
    config::SearchOptions o;
    o.method = "fb_only";
    o.horizon = 120.0;
    const auto fb = config::runSearch({{no, plants[static_cast<size_t>(no - 1)], o}}, 1);
    EXPECT_TRUE(fb[0].metrics.diverged) << "No. " << no << " with feedback only";
  }
}

// Sec. 5.7, Tables 12-13: 49/50 succeed over 1000 s and No. 8 is the failure; the L2
// agreement is reported (distribution of ours / printed). No run diverges, and No. 8 is the one
// run that has not converged (its final RMS is several times any other's).
TEST(NoguchiRandomSearch, Sec5_7_Vfel_49of50_No8TheFailure) {
  REQUIRE_LAWS();
  const auto a = report(5);
  const auto& runs = allRuns().table.at(5);
  EXPECT_EQ(a.ours_failed, (std::vector<int>{8}));
  double worst_other = 0.0;
  for (const auto& r : runs) {
    EXPECT_FALSE(r.metrics.diverged) << "No. " << r.number;
    if (r.number != 8) worst_other = std::max(worst_other, r.metrics.final_rms);
  }
  std::printf("[ Ch. 5    ] final RMS: No. 8 %.3g, worst of the other 49 %.3g\n",
              byNumber(runs, 8).metrics.final_rms, worst_other);
  EXPECT_LT(worst_other, 2e-2);
  EXPECT_GT(byNumber(runs, 8).metrics.final_rms, 5.0 * worst_other);
}

// Sec. 5.7: "No. 29 (3.9722) and No. 34 (2.9989) have a larger L2 norm because of slight
// overshoot, but succeed": both overshoot the unit reference (max |e| > 1) and succeed.
TEST(NoguchiRandomSearch, Sec5_7_No29And34_OvershootButSucceed) {
  REQUIRE_LAWS();
  const auto& runs = allRuns().table.at(5);
  for (int no : {29, 34}) {
    const auto& r = byNumber(runs, no);
    std::printf("[ Ch. 5    ] No. %d: max |e| %.3g, L2 %.4f, success %d\n", no, r.metrics.max_abs,
                r.metrics.l2, r.success);
    EXPECT_GT(r.metrics.max_abs, 1.0) << "No. " << no;
    EXPECT_TRUE(r.success) << "No. " << no;
  }
}

// Sec. 5.7: No. 8 succeeds when the horizon is 5000 s (so 50/50 on [0, 5000] s).
TEST(NoguchiRandomSearch, Sec5_7_No8SucceedsOver5000s) {
  REQUIRE_LAWS();
  const auto& r = allRuns().retuned.at(5);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].number, 8);
  EXPECT_DOUBLE_EQ(r[0].horizon, 5000.0);
  std::printf("[ Ch. 5    ] No. 8 over 5000 s: final RMS %.3g (mid %.3g), L2 %.4f\n",
              r[0].metrics.final_rms, r[0].metrics.mid_rms, r[0].metrics.l2);
  EXPECT_TRUE(r[0].success);
  EXPECT_FALSE(byNumber(allRuns().table.at(5), 8).success);
}

// Sec. 3.5, Table 5: with the re-tuned alpha and K_fb, e -> 0 within 5000 s for the six
// failures.
TEST(NoguchiRandomSearch, Table5_RetunedCh3FailuresConvergeOver5000s) {
  REQUIRE_LAWS();
  const auto& r = allRuns().retuned.at(3);
  ASSERT_EQ(r.size(), 6u);
  for (const auto& x : r)
    std::printf("[ Table 5  ] No. %d: success %d, diverged %d, final RMS %.3g, mid RMS %.3g\n",
                x.number, x.success, x.metrics.diverged, x.metrics.final_rms, x.metrics.mid_rms);
  EXPECT_EQ(failedSet(r), (std::vector<int>{}));
}

// Sec. 4.6: re-tuning only K_fb to (s^2 + s + 1)/(s^2 + 3s + 3) gives e -> 0 within 5000 s
// for all six failures. What we find (doc/reproduction/random_search.md): none diverges (not
// even No. 46, whose plain loop P K_fb is unstable); No. 19, 23, 34, 46 pass our rule; No. 5
// and 29 settle at a residual RMS of about 1e-3 and 3.4e-3 that stops decreasing: the
// sampled-data floor of the Ch. 4 law, above our 1e-3 floor, so they count as failures at
// Ts = 1 ms. The next test shows that it is a floor of the discretization.
TEST(NoguchiRandomSearch, Sec4_6_RetunedKfbCh4FailuresConvergeOver5000s) {
  REQUIRE_LAWS();
  const auto& r = allRuns().retuned.at(4);
  ASSERT_EQ(r.size(), 6u);
  for (const auto& x : r) {
    std::printf("[ Sec. 4.6 ] No. %d: success %d, diverged %d, final RMS %.3g, mid RMS %.3g\n",
                x.number, x.success, x.metrics.diverged, x.metrics.final_rms, x.metrics.mid_rms);
    EXPECT_FALSE(x.metrics.diverged) << "No. " << x.number;
    EXPECT_LT(x.metrics.final_rms, 5e-3) << "No. " << x.number;
    // Every run that fails the rule fails it only on the floor: converged to a residual that
    // no longer decreases, within 5x of the rule's 1e-3.
    if (!x.success) EXPECT_GT(x.metrics.final_rms / x.metrics.mid_rms, 0.9) << "No. " << x.number;
  }
  EXPECT_EQ(failedSet(r), (std::vector<int>{5, 29}));
}

// The reason No. 5 and 29 of the Sec. 4.6 re-tuned runs do not pass: their residual is
// O(Ts) (it falls by about half when Ts is halved), i.e. the sample-and-hold floor of the
// discrete-time loop, absent in the thesis's continuous-time simulation.
TEST(NoguchiRandomSearch, Sec4_6_RetunedNo5And29_ResidualHalvesWithTs) {
  REQUIRE_LAWS();
  const auto plants = config::readPlantCsv(kData + "/random_search_ch4_plants.csv");
  const auto& r1 = allRuns().retuned.at(4);
  std::vector<config::SearchJob> jobs;
  for (const auto& rt : config::readRetuned(kData + "/retuned.csv")) {
    if (rt.chapter != 4 || (rt.number != 5 && rt.number != 29)) continue;
    config::SearchOptions o;
    o.method = "pit_fel_improved";
    o.K = TransferFunction(rt.K_num, rt.K_den);
    o.horizon = rt.horizon;
    o.Ts = 0.5e-3;
    jobs.push_back({rt.number, plants[static_cast<size_t>(rt.number - 1)], o});
  }
  ASSERT_EQ(jobs.size(), 2u);
  const auto r2 = config::runSearch(jobs, 0);
  for (const auto& x : r2) {
    const double at1 = byNumber(r1, x.number).metrics.final_rms;
    std::printf("[ Sec. 4.6 ] No. %d: final RMS %.3g at Ts = 1 ms, %.3g at 0.5 ms (ratio %.2f)\n",
                x.number, at1, x.metrics.final_rms, x.metrics.final_rms / at1);
    EXPECT_FALSE(x.metrics.diverged);
    EXPECT_GT(x.metrics.final_rms / at1, 0.35) << "No. " << x.number;
    EXPECT_LT(x.metrics.final_rms / at1, 0.65) << "No. " << x.number;
  }
}
