// SPDX-License-Identifier: BSD-3-Clause
// Closed-loop claims of Ch. 5 (the three learning modes) of Morita (2022), each test naming its thesis section. What the tests assert is what we
// measured (doc/reproduction/morita.md): where a thesis claim does not reproduce, the test
// asserts our finding and says so.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "morita_harness.hpp"

using namespace morita;

// ---------------------------------------------------------------------------------------------
// Mode equivalences (Morita Sec. 5.2, Figs. 5.1-5.3; issue #5 tests)
// ---------------------------------------------------------------------------------------------

// Integrated with epsilon = infinity never learns; with v reset to 0 it outputs f(0) = 0, so the
// loop equals the PID alone, step by step (Morita Ch. 5.2.3, Fig. 5.3).
TEST(MoritaModes, Ch5IntegratedWithInfiniteThresholdEqualsPidAlone) {
  YAML::Node a = experiment("morita_5_2_load_step");
  set(a, "compensator.laws.nn_integrated.weights_file=" + src("data/morita/trained_weights.json"));
  set(a, "compensator.laws.nn_integrated.epsilon_deg=1.0e300");
  set(a, "compensator.laws.nn_offline.weights_file=" + src("data/morita/trained_weights.json"));
  set(a, "simulation.horizon=5");
  YAML::Node b = YAML::Clone(a);
  set(b, "compensator.law=fb_only");
  const RunResult ra = run(a), rb = run(b);
  ASSERT_EQ(ra.e.size(), rb.e.size());
  for (size_t k = 0; k < ra.e.size(); ++k) ASSERT_EQ(ra.e[k], rb.e[k]) << "step " << k;
  EXPECT_GT(maxAbs(rb.e, 1, 5), 1e-4);  // and the PID alone does leave an error to learn
}

// Integrated, always on (epsilon < 0), N_eps = 1, from the same initialisation = online (Ch. 5.2).
TEST(MoritaModes, Ch5IntegratedAlwaysOnWithOneUpdateEqualsOnline) {
  YAML::Node a = experiment("morita_5_1_online");
  set(a, "simulation.save_parameters=[]");
  set(a, "simulation.horizon=5");
  YAML::Node b = YAML::Clone(a);
  set(b, "compensator.law=nn_integrated");
  set(b, "compensator.laws.nn_integrated={hidden: 10, eta: 0.004, alpha: 0.001, seed: 1, init_dw_scale: 700.0, "
         "input_scaling: normalised, epsilon: -1, n_epsilon: 1}");
  const RunResult ra = run(a), rb = run(b);
  ASSERT_EQ(ra.e.size(), rb.e.size());
  for (size_t k = 0; k < ra.e.size(); ++k) ASSERT_EQ(ra.e[k], rb.e[k]) << "step " << k;
  for (const auto& kv : ra.params) EXPECT_EQ(kv.second, rb.params.at(kv.first)) << kv.first;
  // ... and N_eps = 2 is a different law.
  set(b, "compensator.laws.nn_integrated.n_epsilon=2");
  EXPECT_NE(run(b).e.back(), ra.e.back());
}

// Offline never changes a weight, even through a load change (Ch. 5.2.2, Fig. 5.2).
TEST(MoritaModes, Ch5OfflineNeverChangesAWeight) {
  YAML::Node y = loadStep("morita_5_2_load_step", "nn_offline", 1, src("data/morita/trained_weights.json"));
  set(y, "simulation.horizon=20");
  const RunResult r = run(y);
  const auto w = config::loadParameters(src("data/morita/trained_weights.json"));
  for (const auto& kv : w) EXPECT_EQ(r.params.at(kv.first), kv.second) << kv.first;
}

// ---------------------------------------------------------------------------------------------
// Ch. 5.4.1: online learning vs PID alone; learning stops improving at about 40 s
// ---------------------------------------------------------------------------------------------
TEST(MoritaCh5, Sec5_4_1_OnlineLearningStopsImprovingByAbout40s) {
  std::vector<RunResult> on(kSeeds);
  RunResult pid;
  parallel(kSeeds + 1, [&](int i) {
    YAML::Node y = experiment("morita_5_1_online");
    set(y, "simulation.save_parameters=[]");
    set(y, "simulation.horizon=90");
    if (i == kSeeds) {
      set(y, "compensator.law=fb_only");
      pid = run(y);
    } else {
      set(y, "compensator.laws.nn_online.seed=" + std::to_string(i + 1));
      on[static_cast<size_t>(i)] = run(y);
    }
  });
  const double e_pid = maxAbs(pid.e, 39, 40);
  for (int s = 0; s < kSeeds; ++s) {
    const auto& e = on[static_cast<size_t>(s)].e;
    const double e5 = maxAbs(e, 4, 5), e20 = maxAbs(e, 19, 20), e40 = maxAbs(e, 39, 40), e90 = maxAbs(e, 89, 90);
    std::printf("[ Ch5.4.1 seed %d ] max|e| [deg]: PID %.5f, online at 5 s %.5f, 20 s %.5f, 40 s %.5f, 90 s %.5f\n",
                s + 1, e_pid * kDeg, e5 * kDeg, e20 * kDeg, e40 * kDeg, e90 * kDeg);
    EXPECT_LT(e40, 0.05 * e_pid);   // the network has learned the inverse model
    EXPECT_GT(e5, 3.0 * e90);       // still improving early on
    EXPECT_LT(e40, 1.6 * e90);      // ~ at the floor by 40 s (thesis: no gain after 40 s)
  }
}

// ---------------------------------------------------------------------------------------------
// Ch. 5.4.4 (Fig. 5.7): the load step J_M -> 10 J_M at 15 s, online / offline / integrated
// ---------------------------------------------------------------------------------------------
TEST(MoritaCh5, Sec5_4_4_LoadStepOrderingsOverSeeds) {
  struct Seed { RunResult on, off, in; };
  std::vector<Seed> res(kSeeds);
  parallel(kSeeds, [&](int i) {
    const int seed = i + 1;
    const std::string w = trainWeights(seed);
    Seed& r = res[static_cast<size_t>(i)];
    r.on = run(loadStep("morita_5_2_load_step", "nn_online", seed, w));
    r.off = run(loadStep("morita_5_2_load_step", "nn_offline", seed, w));
    r.in = run(loadStep("morita_5_2_load_step", "nn_integrated", seed, w));
  });
  for (int s = 0; s < kSeeds; ++s) {
    const Seed& r = res[static_cast<size_t>(s)];
    auto ts = [](const RunResult& x, const char* k) { return x.m.at(k); };
    std::printf("[ Ch5.4.4 seed %d ] T_s before: on %.2f off %.2f int %.2f | after: on %.2f off %.2f int %.2f s\n",
                s + 1, ts(r.on, "settling_time_before"), ts(r.off, "settling_time_before"), ts(r.in, "settling_time_before"),
                ts(r.on, "settling_time_after"), ts(r.off, "settling_time_after"), ts(r.in, "settling_time_after"));
    std::printf("[ Ch5.4.4 seed %d ] max|e| last 1 s [deg] before: on %.5f off %.5f int %.5f | after: on %.5f off %.5f int %.5f\n",
                s + 1, ts(r.on, "max_e_last1s_before_deg"), ts(r.off, "max_e_last1s_before_deg"),
                ts(r.in, "max_e_last1s_before_deg"), ts(r.on, "max_e_last1s_after_deg"),
                ts(r.off, "max_e_last1s_after_deg"), ts(r.in, "max_e_last1s_after_deg"));
    // Sec. 5.4.4 (before): online settles far slower than integrated, itself slower than offline.
    EXPECT_GT(ts(r.on, "settling_time_before"), 4.0 * ts(r.in, "settling_time_before"));
    EXPECT_GT(ts(r.in, "settling_time_before"), ts(r.off, "settling_time_before"));
    // Sec. 5.4.4 (after): offline never settles (sustained error), integrated settles fastest,
    // about 4x faster than online (thesis 4.2x; we measure 3.5-8x).
    EXPECT_EQ(ts(r.off, "settling_time_after"), 15.0);
    EXPECT_LT(3.0 * ts(r.in, "settling_time_after"), ts(r.on, "settling_time_after"));
    // Steady-state error after the change: integrated < online < offline; offline >> integrated
    // (thesis: offline 40x, online 10x integrated; we measure ~15x and ~1.2x).
    EXPECT_LT(ts(r.in, "max_e_last1s_after_deg"), ts(r.on, "max_e_last1s_after_deg"));
    EXPECT_LT(ts(r.on, "max_e_last1s_after_deg"), ts(r.off, "max_e_last1s_after_deg"));
    EXPECT_GT(ts(r.off, "max_e_last1s_after_deg"), 8.0 * ts(r.in, "max_e_last1s_after_deg"));
    // Before the change the thesis has integrated (0.0001) < offline (0.0002) < online (0.0008);
    // we measure integrated ~ offline (within 20 %, either way round) < online.
    EXPECT_LT(ts(r.in, "max_e_last1s_before_deg"), 1.25 * ts(r.off, "max_e_last1s_before_deg"));
    EXPECT_LT(ts(r.in, "max_e_last1s_before_deg"), ts(r.on, "max_e_last1s_before_deg"));
    // Sec. 5.4.4 (B): during 15.0-15.6 s the integrated NN output exceeds both others'.
    EXPECT_GT(ts(r.in, "max_abs_u_ff_15_15p6"), ts(r.off, "max_abs_u_ff_15_15p6"));
    EXPECT_GT(ts(r.in, "max_abs_u_ff_15_15p6"), ts(r.on, "max_abs_u_ff_15_15p6"));
    // ... and its u_f is smaller than both after the change.
    EXPECT_LT(ts(r.in, "rms_u_fb_after"), ts(r.on, "rms_u_fb_after"));
    EXPECT_LT(ts(r.in, "rms_u_fb_after"), ts(r.off, "rms_u_fb_after"));
  }
}

// Ch. 5.4.3 (Fig. 5.11, 5.12): reference at 3.0 Hz: offline oscillates persistently after the
// load change and the integrated method is best. At 0.5 Hz the thesis finds offline better than
// integrated; we find the opposite (the 1 Hz-trained network does not generalise to the 0.5 Hz
// input manifold), and assert that.
TEST(MoritaCh5, Sec5_4_3_ReferenceFrequencyChange) {
  std::map<std::string, RunResult> r;
  const std::string w = src("data/morita/trained_weights.json");
  std::vector<std::pair<std::string, std::string>> jobs;
  for (const char* f : {"morita_5_3_3hz", "morita_5_3_0p5hz"})
    for (const char* law : {"nn_online", "nn_offline", "nn_integrated"}) jobs.emplace_back(f, law);
  std::vector<RunResult> out(jobs.size());
  parallel(static_cast<int>(jobs.size()), [&](int i) {
    out[static_cast<size_t>(i)] = run(loadStep(jobs[static_cast<size_t>(i)].first, jobs[static_cast<size_t>(i)].second, 1, w));
  });
  for (size_t i = 0; i < jobs.size(); ++i) r[jobs[i].first + "/" + jobs[i].second] = out[i];
  auto m = [&](const std::string& k, const char* metric) { return r.at(k).m.at(metric); };
  // 3 Hz
  EXPECT_EQ(m("morita_5_3_3hz/nn_offline", "settling_time_after"), 15.0);
  const double off3 = m("morita_5_3_3hz/nn_offline", "max_e_last1s_after_deg");
  EXPECT_GT(off3, 0.5 * m("morita_5_3_3hz/nn_offline", "peak_e_after_change_deg"));  // persistent, not decaying
  EXPECT_LT(m("morita_5_3_3hz/nn_integrated", "max_e_last1s_after_deg"), m("morita_5_3_3hz/nn_online", "max_e_last1s_after_deg"));
  EXPECT_LT(m("morita_5_3_3hz/nn_integrated", "max_e_last1s_after_deg"), off3);
  EXPECT_LT(m("morita_5_3_3hz/nn_integrated", "max_e_last1s_before_deg"), m("morita_5_3_3hz/nn_offline", "max_e_last1s_before_deg"));
  // 0.5 Hz: integrated much better than online (holds) -- and better than offline (thesis: worse).
  EXPECT_LT(2.0 * m("morita_5_3_0p5hz/nn_integrated", "max_e_last2s_after_deg"), m("morita_5_3_0p5hz/nn_online", "max_e_last2s_after_deg"));
  EXPECT_LT(m("morita_5_3_0p5hz/nn_integrated", "max_e_last2s_after_deg"), m("morita_5_3_0p5hz/nn_offline", "max_e_last2s_after_deg"));
  std::printf("[ Ch5.4.3 ] max|e| last period after [deg]: 3 Hz on %.4f off %.4f int %.4f; 0.5 Hz on %.5f off %.5f int %.5f\n",
              m("morita_5_3_3hz/nn_online", "max_e_last1s_after_deg"), off3, m("morita_5_3_3hz/nn_integrated", "max_e_last1s_after_deg"),
              m("morita_5_3_0p5hz/nn_online", "max_e_last2s_after_deg"), m("morita_5_3_0p5hz/nn_offline", "max_e_last2s_after_deg"),
              m("morita_5_3_0p5hz/nn_integrated", "max_e_last2s_after_deg"));
}

