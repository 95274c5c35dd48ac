// SPDX-License-Identifier: BSD-3-Clause
// Table and closed-loop claims of Ch. 6 (the update rule) and Ch. 7 (disturbances, cascade) of Morita (2022), each test naming its thesis section. What the tests assert is what we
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
// Ch. 6 (Tables 6.1-6.4, eqs. (6.13)-(6.39)): the update rule from the printed tables
// ---------------------------------------------------------------------------------------------
namespace {
SweepTable table(const char* name) {
  const std::string path = src(std::string("data/morita/") + name);
  // Minimal reader (same format as fel_sim tune's): '#' comments, header, rows.
  std::FILE* f = std::fopen(path.c_str(), "r");
  EXPECT_NE(f, nullptr) << path;
  SweepTable t;
  char line[512];
  bool header = false;
  std::vector<std::vector<double>> rows;
  while (f && std::fgets(line, sizeof line, f)) {
    if (line[0] == '#' || line[0] == '\n') continue;
    std::vector<double> cells;
    char* p = line;
    if (!header) {
      p = std::strchr(p, ',');
      while (p) {
        cells.push_back(std::strtod(p + 1, nullptr));
        p = std::strchr(p + 1, ',');
      }
      t.n = cells;
      header = true;
      continue;
    }
    char* end;
    for (double v = std::strtod(p, &end); end != p; v = std::strtod(p, &end)) {
      cells.push_back(v);
      p = end;
      if (*p == ',') ++p;
    }
    t.eta.push_back(cells[0]);
    rows.emplace_back(cells.begin() + 1, cells.end());
  }
  if (f) std::fclose(f);
  t.values.resize(static_cast<int>(rows.size()), static_cast<int>(t.n.size()));
  for (size_t i = 0; i < rows.size(); ++i)
    for (size_t j = 0; j < t.n.size(); ++j) t.values(static_cast<int>(i), static_cast<int>(j)) = rows[i][j];
  return t;
}
}  // namespace

// Sec. 6.4.1-6.4.2: the row-minimum least-squares refit reproduces the published surfaces
// (6.13), (6.14), (6.27), (6.28) -- T_sb and T_sa to the printed digits (d2 of T_sa printed
// -0.3 for -0.25), E_mb close, E_ma roughly (ties and rounding in Table 6.2).
TEST(MoritaCh6, Sec6_4_RowMinimumRefitOfTheTables) {
  const SweepTable t61 = table("table6_1.csv"), t62 = table("table6_2.csv"), t63 = table("table6_3.csv"),
                   t64 = table("table6_4.csv");
  ASSERT_EQ(t61.values.rows(), 19);
  ASSERT_EQ(t63.values.cols(), 7);
  const QuadSurface Tsb = fitRowMinima(t63), Tsa = fitRowMinima(t64), Emb = fitRowMinima(t61), Ema = fitRowMinima(t62);
  // (6.27) T_sb = 6.5e3 eta^2 + 3.2e-4 N^2 - 220.8 eta - 9.9e-2 N + 3.3
  EXPECT_NEAR(Tsb.a, 6.5e3, 0.1e3);
  EXPECT_NEAR(Tsb.b, 3.2e-4, 0.05e-4);
  EXPECT_NEAR(Tsb.c, -220.8, 0.05);
  EXPECT_NEAR(Tsb.d, -9.9e-2, 0.05e-2);
  EXPECT_NEAR(Tsb.e, 3.3, 0.05);
  // (6.28) T_sa = 7.3e3 eta^2 + 6.9e-3 N^2 - 232.8 eta - 0.3 N + 3.8 (refit d = -0.252)
  EXPECT_NEAR(Tsa.a, 7.3e3, 0.05e3);
  EXPECT_NEAR(Tsa.b, 6.9e-3, 0.05e-3);
  EXPECT_NEAR(Tsa.c, -232.8, 0.05);
  EXPECT_NEAR(Tsa.d, -0.252, 0.001);
  EXPECT_NEAR(Tsa.e, 3.8, 0.05);
  // (6.13) E_mb = 10.2 eta^2 - 8.8e-6 N^2 - 0.2 eta + 1.4e-4 N + 1.1e-3
  EXPECT_NEAR(Emb.a, 10.2, 0.3);
  EXPECT_NEAR(Emb.c, -0.2, 0.005);
  EXPECT_NEAR(Emb.d, 1.4e-4, 0.25e-4);
  EXPECT_NEAR(Emb.e, 1.1e-3, 0.1e-3);
  // (6.14) E_ma = 1.4 eta^2 + 7.6e-6 N^2 - 4.5e-2 eta - 1.7e-4 N + 2.4e-3 (rough)
  EXPECT_NEAR(Ema.a, 1.4, 0.45);
  EXPECT_NEAR(Ema.b, 7.6e-6, 0.6e-6);
  EXPECT_NEAR(Ema.d, -1.7e-4, 0.1e-4);
  EXPECT_NEAR(Ema.e, 2.4e-3, 0.2e-3);
}

// Sec. 6.5.1: E_mr = 0.002 deg, T_sr = 1.5 s give (0.022, 2) before the
// change; after it the refit gives eta = 0.000375, N = 20.9 (thesis 0.00029, 20). With the
// printed d2 = -0.3 the small root leaves (0, 1) and only eta = 0.0353 (N = 18.4) remains.
TEST(MoritaCh6, Sec6_5_UpdateRuleFromTheRefitAndThePrintedCoefficients) {
  const SweepTable t61 = table("table6_1.csv"), t62 = table("table6_2.csv"), t63 = table("table6_3.csv"),
                   t64 = table("table6_4.csv");
  const UpdateRuleResult before = invertSurfaces(fitRowMinima(t61), fitRowMinima(t63), 0.002, 1.5, 30.0, 0.0002, 0.02);
  ASSERT_TRUE(before.found);
  EXPECT_NEAR(before.eta, 0.022, 0.0005);
  EXPECT_EQ(before.n_rounded, 2);
  const UpdateRuleResult after = invertSurfaces(fitRowMinima(t62), fitRowMinima(t64), 0.002, 1.5, 30.0, 0.0002, 0.02);
  ASSERT_TRUE(after.found);
  EXPECT_GE(after.eta, 0.0003);
  EXPECT_LE(after.eta, 0.0004);
  EXPECT_GE(after.n, 20.0);
  EXPECT_LE(after.n, 21.0);
  // Ferrari agrees with the companion-matrix roots.
  for (const UpdateRuleResult* r : {&before, &after}) {
    const auto g = Polynomial({r->quartic[0], r->quartic[1], r->quartic[2], r->quartic[3], r->quartic[4]}).roots();
    for (const auto& c : r->candidates) {
      double best = 1e9;
      for (auto z : g) best = std::min(best, std::abs(z - c.eta));
      EXPECT_LT(best, 1e-8 * std::max(1.0, std::abs(c.eta)));
    }
  }
  // The printed coefficients: "before" (0.0227, 1.41 -> rounds to 1; the thesis reports 2)
  const QuadSurface Emb{10.2, -8.8e-6, -0.2, 1.4e-4, 1.1e-3}, Tsb{6.5e3, 3.2e-4, -220.8, -9.9e-2, 3.3};
  const UpdateRuleResult pb = invertSurfaces(Emb, Tsb, 0.002, 1.5, 30.0, 0.0002, 0.02);
  EXPECT_NEAR(pb.eta, 0.0227, 0.0002);
  EXPECT_NEAR(pb.n, 1.41, 0.01);
  // "after" with d2 = -0.3: the other branch.
  const QuadSurface Ema{1.4, 7.6e-6, -0.045, -1.7e-4, 2.4e-3}, Tsa{7.3e3, 6.9e-3, -232.8, -0.3, 3.8};
  const UpdateRuleResult pa = invertSurfaces(Ema, Tsa, 0.002, 1.5, 30.0, 0.0002, 0.02);
  ASSERT_TRUE(pa.found);
  EXPECT_NEAR(pa.eta, 0.0353, 0.0002);
  EXPECT_NEAR(pa.n, 18.4, 0.1);
  // ... and with d2 = -0.25 (the refit's -0.252 rounded) the small root is back near the thesis's.
  QuadSurface Tsa2 = Tsa;
  Tsa2.d = -0.25;
  const UpdateRuleResult pa2 = invertSurfaces(Ema, Tsa2, 0.002, 1.5, 30.0, 0.0002, 0.02);
  EXPECT_NEAR(pa2.eta, 0.00024, 0.00002);
  EXPECT_EQ(pa2.n_rounded, 20);
}

// Sec. 6.3 (Tables 6.1-6.4) on our own plant, a few sweep points (the full 19 x 7 sweep is
// `scripts/morita_ch6_sweep.sh`): at eta = 0.004 the settling time falls with N_eps (Table 6.3:
// 2.177 s at 3, 1.198 s at 15; Table 6.4: 1.660 -> 0.740 s). The thesis's divergence at large
// eta * N_eps does not reproduce (asserted below as measured).
TEST(MoritaCh6, Sec6_3_SweepPoints) {
  const std::string w = src("data/morita/trained_weights.json");
  const std::vector<std::pair<double, int>> pts = {{0.004, 3}, {0.004, 15}, {0.02, 15}};
  std::vector<RunResult> r(pts.size());
  parallel(static_cast<int>(pts.size()), [&](int i) {
    YAML::Node y = loadStep("morita_5_2_load_step", "nn_integrated", 1, w);
    set(y, "compensator.laws.nn_integrated.eta=" + std::to_string(pts[static_cast<size_t>(i)].first));
    set(y, "compensator.laws.nn_integrated.n_epsilon=" + std::to_string(pts[static_cast<size_t>(i)].second));
    r[static_cast<size_t>(i)] = run(y);
  });
  for (size_t i = 0; i < pts.size(); ++i)
    std::printf("[ Ch6.3 ] eta %.4f N %2d: T_s before %.3f after %.3f, E_m before %.5f after %.5f deg%s\n", pts[i].first,
                pts[i].second, r[i].m["settling_time_before"], r[i].m["settling_time_after"],
                r[i].m["max_e_last1s_before_deg"], r[i].m["max_e_last1s_after_deg"], r[i].diverged ? " (diverged)" : "");
  EXPECT_LT(r[1].m["settling_time_before"], r[0].m["settling_time_before"]);
  EXPECT_LT(r[1].m["settling_time_after"], r[0].m["settling_time_after"]);
  // Tables 6.1-6.4 diverge at eta = 0.02, N_eps = 15 (E_m ~ 7 deg); our loop does not diverge
  // anywhere on the 19 x 7 grid (the full sweep): at this corner it settles fastest.
  EXPECT_FALSE(r[2].diverged);
  EXPECT_LT(r[2].m["max_e_last1s_before_deg"], 1e-3);
  EXPECT_LT(r[2].m["settling_time_before"], r[1].m["settling_time_before"]);
}

// ---------------------------------------------------------------------------------------------
// Ch. 7 (Tables 7.1, 7.2; Sec. 7.4.2-7.4.4): cascade NN
// ---------------------------------------------------------------------------------------------
namespace {
struct Ch7Run {
  double peak_e_deg = 0, max_us = 0, max_un = 0, max_e_deg_after = 0, max_e_deg_before = 0;
  bool diverged = false;
};

Ch7Run runCh7(double ratio, const std::string& law, const std::string& form, const std::vector<std::string>& extra = {}) {
  YAML::Node y = experiment("morita_7_cascade");
  set(y, "compensator.law=" + law);
  set(y, "compensator.laws.nn_cascade.form=" + form);
  set(y, "compensator.laws.nn_cascade.weights_file=" + src("data/morita/trained_weights.json"));
  set(y, "compensator.laws.nn_integrated.weights_file=" + src("data/morita/trained_weights.json"));
  char ev[128];
  std::snprintf(ev, sizeof ev, "simulation.events=[{t: 15.0, plant_parameter: J_L, value: %.9g}]", ratio * kJM);
  set(y, ev);
  for (const auto& s : extra) set(y, s);
  Ch7Run c;
  const RunResult r = run(y, [&](Simulation& sim, RunResult&) {
    const double t = sim.last().t;
    if (t < 14.95 || t >= 15.2) return;
    if (auto* l = dynamic_cast<NnCascadeLaw*>(&sim.compensator().active())) {
      c.max_us = std::max(c.max_us, std::abs(l->lastUs()));
      c.max_un = std::max(c.max_un, std::abs(l->lastUn()));
    }
  });
  c.peak_e_deg = r.m.at("peak_e_after_change_deg");
  c.max_e_deg_after = r.m.at("max_e_after_deg");
  c.max_e_deg_before = r.m.at("max_e_last1s_before_deg");
  c.diverged = r.diverged;
  return c;
}
}  // namespace

// Tables 7.1, 7.2 (Sec. 7.4): the single NN1's peak error right after the load change grows
// about linearly with the load (thesis -6.696 ... -34.17 e-3 deg for 10 ... 50 J_M); the positive
// cascade worsens it (thesis by 1.0-9.5 %), the negative cascade improves it (thesis by
// 0.47-2.58 %). Measured: the positive cascade worsens every case by orders of magnitude (NN2
// saturates); the negative one changes the peak by < 5 % either way (+0.18 %, +0.04 % better at
// 10, 20 J_M; 0.8-3.8 % worse at 30-50 J_M), with |u_s| at 0.2-0.9 % of |u_n| (thesis 0.27-1.12 %).
TEST(MoritaCh7, Sec7_4_1_PeakErrorAndCascadeSigns) {
  const std::vector<double> loads = {10, 20, 30, 40, 50};
  std::vector<Ch7Run> single(loads.size()), neg(loads.size()), pos(loads.size());
  parallel(static_cast<int>(loads.size()), [&](int i) {
    const size_t k = static_cast<size_t>(i);
    single[k] = runCh7(loads[k], "nn_integrated", "negative");
    neg[k] = runCh7(loads[k], "nn_cascade", "negative");
    pos[k] = runCh7(loads[k], "nn_cascade", "positive");
  });
  std::vector<double> peaks;
  for (size_t k = 0; k < loads.size(); ++k) {
    const double s = std::abs(single[k].peak_e_deg), n = std::abs(neg[k].peak_e_deg), p = std::abs(pos[k].peak_e_deg);
    std::printf("[ Ch7 %2.0f J_M ] peak e [1e-3 deg]: single %.3f, negative %.3f (%+.2f %%), positive %.3f (%+.2f %%); "
                "|u_s| negative %.2e V (%.2f %% of |u_n|), positive %.2e V\n",
                loads[k], s * 1e3, n * 1e3, 100 * (s - n) / s, p * 1e3, 100 * (s - p) / s, neg[k].max_us,
                100 * neg[k].max_us / neg[k].max_un, pos[k].max_us);
    peaks.push_back(s);
    EXPECT_FALSE(single[k].diverged);
    // Table 7.1 prints negative peaks; with e = r - y and the load step at a zero crossing of r
    // (r' > 0) our lagging loop gives a positive peak: a sign convention, the magnitude is compared.
    EXPECT_GT(single[k].peak_e_deg, 0.0);
    EXPECT_GT(p, 2.0 * s);                 // positive cascade: much worse (thesis: 1-9.5 % worse)
    EXPECT_LT(std::abs(n - s), 0.05 * s);  // negative cascade: within 5 % (thesis: 0.5-2.6 % better)
  }
  // Linear growth: peak(50)/peak(10) ~ 5 (thesis 5.10), increments roughly equal.
  EXPECT_NEAR(peaks[4] / peaks[0], 5.1, 1.0);
  for (size_t k = 1; k + 1 < peaks.size(); ++k) {
    const double d1 = peaks[k] - peaks[k - 1], d2 = peaks[k + 1] - peaks[k];
    EXPECT_NEAR(d2 / d1, 1.0, 0.35);
  }
  // Our 10 J_M peak is within 30 % of the thesis's 6.696e-3 deg.
  EXPECT_NEAR(peaks[0], 6.696e-3, 0.3 * 6.696e-3);
  // The negative cascade improves the 10 J_M case (the thesis's best case, +2.58 %).
  EXPECT_LT(std::abs(neg[0].peak_e_deg), std::abs(single[0].peak_e_deg));
}

// Secs. 7.4.2-7.4.4, negative cascade: the winding heating to 30 degC (from 25 degC
// at t = 0, tau_h = 1.69 s) makes the upper NN's output ~3x larger around the load change
// (thesis); and the 24 Hz disturbance D(t) = 0.01 sin(150.8 t) leaves a bounded oscillation of
// about +/-0.012 deg after the change (thesis), without divergence.
TEST(MoritaCh7, Sec7_4_2_TemperatureAndDisturbance) {
  std::vector<Ch7Run> r(4);
  parallel(4, [&](int i) {
    switch (i) {
      case 0: r[0] = runCh7(10, "nn_cascade", "negative"); break;
      case 1: r[1] = runCh7(10, "nn_cascade", "negative", {"plant.target_temperature=30.0"}); break;
      case 2: r[2] = runCh7(10, "nn_cascade", "negative", {"plant.target_temperature=60.0"}); break;
      case 3:
        r[3] = runCh7(10, "nn_cascade", "negative", {"plant.disturbance={amplitude: 0.01, omega: 150.8}", "simulation.horizon=20"});
        break;
    }
  });
  std::printf("[ Ch7.4.2 ] max |u_s| 14.95-15.2 s: 25 degC %.3e V, 30 degC %.3e V (x%.2f), 60 degC %.3e V (x%.2f)\n",
              r[0].max_us, r[1].max_us, r[1].max_us / r[0].max_us, r[2].max_us, r[2].max_us / r[0].max_us);
  std::printf("[ Ch7.4.3 ] 24 Hz disturbance: max |e| before %.4f deg, after the change %.4f deg (thesis +/-0.012)\n",
              r[3].max_e_deg_before, r[3].max_e_deg_after);
  // Temperature: the hotter winding (higher R) raises u_s, but only by ~2 % at 30 degC and
  // ~14 % at 60 degC -- the thesis's ~3x at 30 degC does not reproduce (R changes by 2 % only).
  EXPECT_GT(r[1].max_us, r[0].max_us);
  EXPECT_GT(r[2].max_us, r[1].max_us);
  EXPECT_LT(r[1].max_us, 1.5 * r[0].max_us);
  // Disturbance: bounded (no divergence), oscillation of the thesis's order (0.012 deg) -- a
  // sinusoidal error remains because nothing learns a 24 Hz component.
  EXPECT_FALSE(r[3].diverged);
  EXPECT_GT(r[3].max_e_deg_after, 0.002);
  EXPECT_LT(r[3].max_e_deg_after, 0.06);
}
