// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011 Chapter 5 (Virtual FEL) and its comparison with [52]: Secs. 5.5 and 5.6,
// Figs. 81–106. The error is the virtual error e~ = w - y. Metrics: noguchi_harness.hpp,
// doc/reproduction/noguchi.md.
#include "noguchi_harness.hpp"

using namespace noguchi;

namespace {
RunSpec law(const char* file, const std::string& id, double horizon = -1.0) {
  return RunSpec{file, {"compensator.law=" + id}, horizon};
}
double peakWindowRms(const RunOut& o, double T) {
  double m = 0.0;
  for (double t = T; t <= o.horizon + 1e-9; t += 0.5) m = std::max(m, o.rms(t, T));
  return m;
}
}  // namespace

// Sec. 5.5.1, Figs. 81–84: the Ch. 4 law (fixed alpha = 0.1) diverges, and so does
// the Block B test loop (Fig. 82) that contains only the loop G(t); VFEL (fixed alpha = 2)
// converges, very slowly.
TEST(NoguchiCh5, Sec5_5_1_Ch4DivergesWithBlockBVfelConvergesSlowly) {
  const char* f = "noguchi_5_5_1.yaml";
  const auto r = runAll({law(f, "vfel"), law(f, "fb_only", 100.0), law(f, "pit_fel_improved", 200.0)});
  const double T = 5.0, fb = r[1].finalRms(T);
  const RunOut& c4 = r[2];
  const RunOut& v = r[0];
  report("sec5_5_1.fb_only.rms", fb);
  report("sec5_5_1.ch4.diverged_at", c4.diverged_at);
  report("sec5_5_1.ch4.block_b_y2_peak", c4.block_b_peak);
  report("sec5_5_1.vfel.rms_at_500s", v.rms(500.0, T));
  report("sec5_5_1.vfel.rms_at_1500s", v.rms(1500.0, T));
  report("sec5_5_1.vfel.final_rms", v.finalRms(T));
  report("sec5_5_1.vfel.t_10pct_fb", v.settleTime(0.1 * fb, T));
  EXPECT_TRUE(c4.diverged);
  EXPECT_GT(c4.block_b_peak, 100.0);  // y_2 (reference amplitude 1) diverges too
  EXPECT_FALSE(v.diverged);
  EXPECT_LT(v.rms(1500.0, T), v.rms(500.0, T));
  EXPECT_LT(v.finalRms(T), v.rms(1500.0, T));
  EXPECT_LT(v.finalRms(T), 0.05 * fb);
  EXPECT_GT(v.settleTime(0.1 * fb, T), 500.0);  // "extremely slow"
}

// Sec. 5.5.2, Figs. 85–88: MIMO plant with a finite zero. The thesis: [52] with
// variable sigma = 200 diverges and so does Block B. DOES NOT HOLD here, with G(t) = I_2 (x) G^(t)
// as Sec. 4.2 prints it (g_structure: tied, the default) nor with G(t) learned as a full 2 x 2
// block (g_structure: full): the Ch. 4 loop stays stable and converges, and Block B stays
// bounded. Why (doc/reproduction/noguchi.md, test/scripts/test_block_b_stability.py): with the
// tied G the Block B loop is unstable only for G^ > 2.66, and the learned G^(t) stays below it.
// VFEL (sigma = 5e4, 16 parameters) tracks well and Theta settles quickly.
TEST(NoguchiCh5, Sec5_5_2_VfelFastCh4DoesNotDivergeHere) {
  const char* f = "noguchi_5_5_2.yaml";
  const auto r = runAll({law(f, "fb_only"), law(f, "pit_fel_improved"), law(f, "vfel"),
                         RunSpec{f, {"compensator.law=pit_fel_improved", "compensator.laws.pit_fel_improved.g_structure=full"}}});
  const double T = 20.0, fb = r[0].finalRms(T);
  report("sec5_5_2.fb_only.rms", fb);
  report("sec5_5_2.ch4_tied.final_rms", r[1].finalRms(T));
  report("sec5_5_2.ch4_tied.block_b_y2_peak", r[1].block_b_peak);
  report("sec5_5_2.ch4_full.final_rms", r[3].finalRms(T));
  report("sec5_5_2.ch4_full.block_b_y2_peak", r[3].block_b_peak);
  report("sec5_5_2.vfel.t_10pct_fb", r[2].settleTime(0.1 * fb, T));
  report("sec5_5_2.vfel.final_rms", r[2].finalRms(T));
  report("sec5_5_2.vfel.theta_drift_after_30s", r[2].thetaDrift(30.0));
  for (size_t i : {1u, 3u}) {  // the Ch. 4 law, tied and full: the printed divergence does not reproduce
    EXPECT_FALSE(r[i].diverged) << r[i].spec.sets.back();
    EXPECT_LT(r[i].finalRms(T), 0.1 * fb) << r[i].spec.sets.back();
    EXPECT_LT(r[i].block_b_peak, 100.0) << r[i].spec.sets.back();
  }
  EXPECT_LT(r[2].finalRms(T), 0.01 * fb);
  EXPECT_LT(r[2].settleTime(0.1 * fb, T), 30.0);
  EXPECT_LT(r[2].thetaDrift(30.0), 0.05 * r[2].finalTheta().cwiseAbs().maxCoeff());
}

// Sec. 5.6.1, Figs. 89–100: model car with VFEL, fixed (alpha = 50) and variable
// (sigma = 1e4) both track with converging parameters inside |x0|, |u| < pi/6.
TEST(NoguchiCh5, Sec5_6_1_VfelCarWithinLinearRange) {
  const char* f = "noguchi_5_6_1_car.yaml";
  const auto r = runAll({law(f, "fb_only", 100.0), RunSpec{f, {"compensator.laws.vfel.gain=fixed"}}, law(f, "vfel", 300.0)});
  const double T = 5.0, fb = r[0].finalRms(T);
  report("sec5_6_1.fb_only.rms", fb);
  report("sec5_6_1.fixed.t_10pct_fb", r[1].settleTime(0.1 * fb, T));
  report("sec5_6_1.variable.t_10pct_fb", r[2].settleTime(0.1 * fb, T));
  for (size_t i = 1; i < 3; ++i) {
    report("sec5_6_1." + std::string(i == 1 ? "fixed" : "variable") + ".max_abs_x0", r[i].max_abs_x0);
    report("sec5_6_1." + std::string(i == 1 ? "fixed" : "variable") + ".max_abs_u", r[i].max_abs_u);
    report("sec5_6_1." + std::string(i == 1 ? "fixed" : "variable") + ".final_rms", r[i].finalRms(T));
    EXPECT_TRUE(std::isfinite(r[i].settleTime(0.1 * fb, T)));
    EXPECT_LT(r[i].max_abs_x0, M_PI / 6);
    EXPECT_LT(r[i].max_abs_u, M_PI / 6);
    EXPECT_LT(r[i].thetaDrift(0.9 * r[i].horizon), 0.01 * r[i].finalTheta().cwiseAbs().maxCoeff());
  }
  EXPECT_LT(r[2].settleTime(0.1 * fb, T), r[1].settleTime(0.1 * fb, T));
}

// Sec. 5.6.2, Figs. 101–106: coupled carts with VFEL (28 parameters), fixed
// (alpha = 100) and variable (sigma = 5e4) both track; the variable gain is the fastest method
// on the carts (vs Ch. 4 variable, Ch. 4 fixed, Ch. 3 conventional) with no abrupt overshoot
// (peak 5 s-window RMS below the FB-only level, whereas Ch. 4's variable gain overshoots).
TEST(NoguchiCh5, Sec5_6_2_VfelVariableFastestOnCartsWithoutOvershoot) {
  const char* f = "noguchi_5_6_2_carts.yaml";
  const auto r = runAll({law(f, "fb_only"), RunSpec{f, {"compensator.laws.vfel.gain=fixed"}}, law(f, "vfel"),
                         RunSpec{"noguchi_4_5_2_carts.yaml", {}},
                         RunSpec{"noguchi_3_4_4_carts.yaml", {"compensator.law=fel_gradient"}}});
  const double T = 20.0, fb = r[0].finalRms(T);
  const double tf = r[1].settleTime(0.1 * fb, T), tv = r[2].settleTime(0.1 * fb, T),
               t4 = r[3].settleTime(0.1 * fb, T), t3 = r[4].settleTime(0.1 * fb, T);
  report("sec5_6_2.fb_only.rms", fb);
  report("sec5_6_2.vfel_fixed.t_10pct_fb", tf);
  report("sec5_6_2.vfel_variable.t_10pct_fb", tv);
  report("sec5_6_2.ch4_variable.t_10pct_fb", t4);
  report("sec5_6_2.ch3_conventional.t_10pct_fb", t3);
  report("sec5_6_2.vfel_variable.peak_window_rms_over_fb", peakWindowRms(r[2], 5.0) / fb);
  report("sec5_6_2.ch4_variable.peak_window_rms_over_fb", peakWindowRms(r[3], 5.0) / fb);
  ASSERT_TRUE(std::isfinite(tf));
  ASSERT_TRUE(std::isfinite(tv));
  EXPECT_LT(tv, t4);
  EXPECT_LT(tv, t3);
  EXPECT_LT(tv, tf);
  EXPECT_LT(peakWindowRms(r[2], 5.0), fb);
  EXPECT_GT(peakWindowRms(r[3], 5.0), fb);
}
