// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011 in its own, continuous-time setting (simulation.integrator: continuous, issue
// #13) against the same experiments sampled at Ts = 1 ms: where the two verdicts differ, the
// difference is a finding about sampled-data FEL, asserted as such
// (doc/reproduction/noguchi.md, doc/reproduction/random_search.md).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>

#include "feedback_error_learning/config/studies/random_search.hpp"
#include "noguchi_harness.hpp"

using namespace fel;
using namespace noguchi;

namespace {

const std::string kData = std::string(FEL_SOURCE_DIR) + "/data/noguchi";
const char* kContinuous = "simulation.integrator=continuous";

std::vector<config::SearchRun> searchRuns(int chapter, const std::string& integrator) {
  const auto plants =
      config::readPlantCsv(kData + "/random_search_ch" + std::to_string(chapter) + "_plants.csv");
  config::SearchOptions o;  // the thesis setting and our documented defaults
  o.method = chapter == 3 ? "pit_fel" : chapter == 4 ? "pit_fel_improved" : "vfel";
  o.integrator = integrator;
  std::vector<config::SearchJob> jobs;
  for (size_t i = 0; i < plants.size(); ++i) jobs.push_back({static_cast<int>(i + 1), plants[i], o});
  return config::runSearch(jobs, 0);
}

std::set<int> failures(const std::vector<config::SearchRun>& runs) {
  std::set<int> f;
  for (const auto& r : runs)
    if (!r.success) f.insert(r.number);
  return f;
}

std::string listOf(const std::set<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ", ") + std::to_string(x);
  return "{" + s + "}";
}

/// Printed successes whose continuous L2 is within `tol` of the printed value; and the count.
std::pair<int, int> withinOfPrinted(const std::vector<config::SearchRun>& runs, int chapter, double tol) {
  const auto printed = config::readPrintedResults(kData + "/printed_results.csv");
  int n = 0, ok = 0;
  for (const auto& p : printed) {
    if (p.chapter != chapter || p.failed) continue;
    for (const auto& r : runs) {
      if (r.number != p.number) continue;
      ++n;
      if (std::abs(r.metrics.l2 / p.l2 - 1.0) <= tol) ++ok;
    }
  }
  return {ok, n};
}

}  // namespace

// Sec. 3.4.4, Figs. 33-37: PIT-FEL on the coupled carts at alpha = 100 converges in the thesis.
// In continuous time it does (marginally: the RMS keeps falling over 300 s); sampled at 1 ms
// the same law diverges. The verdict hinges on the sampling, not on the law.
TEST(NoguchiContinuous, Sec3_4_4_PitFelAlpha100ConvergesInContinuousTimeDivergesSampled) {
  const char* f = "noguchi_3_4_4_carts.yaml";
  const auto r = runAll({RunSpec{f, {"compensator.law=pit_fel", kContinuous}},
                         RunSpec{f, {"compensator.law=pit_fel"}}});
  report("sec3_4_4.continuous.final_rms_20s", r[0].finalRms(20.0));
  report("sec3_4_4.continuous.rms_100s_20s", r[0].rms(100.0, 20.0));
  report("sec3_4_4.sampled_1ms.diverged_at", r[1].diverged_at);
  EXPECT_FALSE(r[0].diverged);
  EXPECT_LT(r[0].finalRms(20.0), 1e-2);
  EXPECT_LT(r[0].finalRms(20.0), r[0].rms(100.0, 20.0));  // still converging
  EXPECT_TRUE(r[1].diverged || r[1].finalRms(20.0) > 1.0);
}

// Convergence of the sampled loop to the continuous one: on a non-marginal experiment (Sec. 3.3,
// PIT-FEL, alpha = 3) the largest difference of e on a common 10 ms grid falls like Ts^p as Ts
// halves (2, 1, 0.5 ms); p is measured and asserted to be the first order of the held input.
TEST(NoguchiContinuous, SampledTraceApproachesContinuousAsTsHalves) {
  const char* f = "noguchi_3_3_alpha3.yaml";
  const double T = 20.0;
  auto trace = [&](const std::vector<std::string>& sets, double Ts) {
    RunSpec s{f, sets, T, Ts};
    const config::Experiment ex = load(s);
    Simulation sim = ex.makeSimulation();
    const long every = std::lround(0.01 / ex.sim.Ts);
    std::vector<double> e;
    sim.run([&](const StepSignals& st) {
      if (static_cast<long>(st.k) % every == 0 && st.t < T - 1e-9) e.push_back(st.e(0));
    });
    return e;
  };
  const auto ref = trace({kContinuous}, 1e-3);
  std::vector<double> err;
  for (double Ts : {2e-3, 1e-3, 5e-4}) {
    const auto e = trace({}, Ts);
    ASSERT_EQ(e.size(), ref.size());
    double d = 0.0;
    for (size_t i = 0; i < e.size(); ++i) d = std::max(d, std::abs(e[i] - ref[i]));
    err.push_back(d);
    report("ts_order.max_diff_Ts_" + std::to_string(Ts), d);
  }
  const double p1 = std::log2(err[0] / err[1]), p2 = std::log2(err[1] / err[2]);
  report("ts_order.p_2_to_1ms", p1);
  report("ts_order.p_1_to_0.5ms", p2);
  EXPECT_GT(p1, 0.8);
  EXPECT_LT(p1, 1.3);
  EXPECT_GT(p2, 0.8);
  EXPECT_LT(p2, 1.3);
}

// Sec. 3.5, Tables 3-4, in continuous time: the printed failure set, and the printed L2 to
// 0.5 % on at least 43 of the 44 printed successes.
TEST(NoguchiContinuous, Sec3_5_PitFel_PrintedFailuresAndL2Within0_5Percent) {
  const auto runs = searchRuns(3, "continuous");
  const auto f = failures(runs);
  const auto w = withinOfPrinted(runs, 3, 0.005);
  std::printf("  [measured] ch3 continuous: failures %s, L2 within 0.5 %%: %d/%d\n", listOf(f).c_str(),
              w.first, w.second);
  EXPECT_EQ(f, (std::set<int>{19, 20, 25, 29, 39, 46}));
  EXPECT_EQ(w.second, 44);
  EXPECT_GE(w.first, 43);
}

// Sec. 4.6, Tables 8-9, in continuous time: at least 43 of the 44 printed successes within
// 0.5 % of the printed L2. No. 34 and 46, which diverge sampled at 1 ms even with feedback
// only (their loop pole is fast), are ordinary plants in continuous time: they converge.
TEST(NoguchiContinuous, Sec4_6_PitFelImproved_L2Within0_5Percent_No34And46Converge) {
  const auto runs = searchRuns(4, "continuous");
  const auto f = failures(runs);
  const auto w = withinOfPrinted(runs, 4, 0.005);
  std::printf("  [measured] ch4 continuous: failures %s, L2 within 0.5 %%: %d/%d\n", listOf(f).c_str(),
              w.first, w.second);
  EXPECT_EQ(f, (std::set<int>{5, 19, 23, 29}));  // the printed failures but No. 34 and 46
  EXPECT_EQ(w.second, 44);
  EXPECT_GE(w.first, 43);
  for (int no : {34, 46}) {
    const auto& r = runs[static_cast<size_t>(no - 1)];
    EXPECT_FALSE(r.metrics.diverged) << "No. " << no;
    EXPECT_TRUE(r.success) << "No. " << no;
  }
}

// Sec. 5.7, Tables 12-13, in continuous time: 49 of 50 succeed and No. 8 (not converged by
// 1000 s) is the failure, as printed and as sampled at 1 ms. No L2 bound: the printed norms
// scatter around ours in both settings (the transient depends on the open choices of ell, rho_bar
// and Theta(0); doc/reproduction/random_search.md).
TEST(NoguchiContinuous, Sec5_7_Vfel_49of50_No8TheFailure) {
  const auto runs = searchRuns(5, "continuous");
  const auto f = failures(runs);
  const auto w = withinOfPrinted(runs, 5, 0.05);
  const auto& no8 = runs[7];
  std::printf("  [measured] ch5 continuous: failures %s, L2 within 5 %%: %d/%d, No. 8 final RMS %.4g\n",
              listOf(f).c_str(), w.first, w.second, no8.metrics.final_rms);
  EXPECT_EQ(f, (std::set<int>{8}));
  EXPECT_EQ(w.second, 49);
  EXPECT_FALSE(no8.metrics.diverged);  // No. 8 has not converged yet; it does not diverge
}
