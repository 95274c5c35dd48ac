// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011 Chapter 4 (improved PIT-FEL [52]): Secs. 4.4 and 4.5, Figs. 40–77.
// Metrics: see noguchi_harness.hpp and doc/reproduction/noguchi.md.
#include "noguchi_harness.hpp"

using namespace noguchi;

namespace {
RunSpec law(const char* file, const std::string& id, double horizon = -1.0) {
  return RunSpec{file, {"compensator.law=" + id}, horizon};
}
RunSpec gain(const char* file, const std::string& g, double horizon = -1.0) {
  return RunSpec{file, {"compensator.law=pit_fel_improved", "compensator.laws.pit_fel_improved.gain=" + g}, horizon};
}
Mat trueTheta(const char* file, const std::string& id) {
  const auto ex = load(RunSpec{file, {}});
  return fel::config::trueValuesFor(ex, id).at(0).values.theta;
}
}  // namespace

// Sec. 4.4.1, Figs. 41–47: the non-SPR example. The Ch. 3 law [51] (alpha = 0.2)
// diverges; Muramatsu (alpha = 50) converges; the proposed fixed gain (alpha = 50) converges
// faster than Muramatsu; the variable gain (sigma = 5e4) far faster. Non-PE: Theta settles
// while y -> w. Thesis horizons are not given; with the stated gains the fixed-gain laws need
// hundreds of seconds (the loop gain |PK| at 0.25 Hz is 0.02, so the regressor is small).
TEST(NoguchiCh4, Sec4_4_1_NonSprExample) {
  const char* f = "noguchi_4_4_1.yaml";
  // Long runs first so that the two workers stay busy; FB only and the variable gain settle early.
  const auto r = runAll({law(f, "fb_only", 100.0), law(f, "pit_fel", 1000.0), law(f, "fel_muramatsu"),
                         gain(f, "fixed"), gain(f, "variable", 300.0)});
  const double T = 4.0, fb = r[0].finalRms(T);
  const double tm = r[2].settleTime(0.1 * fb, T), tf = r[3].settleTime(0.1 * fb, T),
               tv = r[4].settleTime(0.1 * fb, T);
  const Mat th0 = trueTheta(f, "pit_fel_improved");
  report("sec4_4_1.fb_only.rms", fb);
  report("sec4_4_1.pit_fel.final_rms", r[1].finalRms(T));
  report("sec4_4_1.pit_fel.max_abs_u", r[1].max_abs_u);
  report("sec4_4_1.muramatsu.t_10pct_fb", tm);
  report("sec4_4_1.fixed.t_10pct_fb", tf);
  report("sec4_4_1.variable.t_10pct_fb", tv);
  report("sec4_4_1.muramatsu.final_rms", r[2].finalRms(T));
  report("sec4_4_1.fixed.final_rms", r[3].finalRms(T));
  report("sec4_4_1.variable.final_rms", r[4].finalRms(T));
  report("sec4_4_1.fixed.theta_rel_distance_from_true", relDistance(r[3].finalTheta(), th0));
  report("sec4_4_1.variable.theta_rel_distance_from_true", relDistance(r[4].finalTheta(), th0));
  EXPECT_TRUE(r[1].diverged || r[1].finalRms(T) > 2.0 * fb);  // [51] diverges
  ASSERT_TRUE(std::isfinite(tm));
  ASSERT_TRUE(std::isfinite(tf));
  ASSERT_TRUE(std::isfinite(tv));
  EXPECT_LT(tf, tm);        // proposed fixed faster than Muramatsu
  EXPECT_LT(tv, 0.1 * tf);  // variable "remarkably faster"
  // y -> w and Theta settles (drift over the last 10 % below 1 % of |Theta|).
  for (size_t i = 3; i < 5; ++i) {
    EXPECT_LT(r[i].finalRms(T), 1e-3 * fb);
    EXPECT_LT(r[i].thetaDrift(0.9 * r[i].horizon), 0.01 * r[i].finalTheta().cwiseAbs().maxCoeff());
  }
  // Fixed gain: settles far from F_0 = [32 12], H_0 = 4 (non-PE), as the thesis reports.
  EXPECT_GT(relDistance(r[3].finalTheta(), th0), 0.1);
}

// Sec. 4.4.2, Figs. 48–52: MIMO plant 1. Alali [9] (alpha = 0.3) does not converge
// (its error grows erratically beyond the FB-only level over 3000 s); the proposed fixed
// (alpha = 100, slowly: ~900 s) and variable (sigma = 5e4) gains give y -> w.
TEST(NoguchiCh4, Sec4_4_2_MimoStable) {
  const char* f = "noguchi_4_4_2.yaml";
  const auto r = runAll({law(f, "fb_only", 100.0), law(f, "fel_gradient"), gain(f, "fixed"), gain(f, "variable", 300.0)});
  const double T = 20.0, fb = r[0].finalRms(T);
  const Mat th0 = trueTheta(f, "pit_fel_improved");
  report("sec4_4_2.fb_only.rms", fb);
  report("sec4_4_2.alali.final_rms", r[1].finalRms(T));
  report("sec4_4_2.alali.max_abs_u", r[1].max_abs_u);
  report("sec4_4_2.fixed.t_10pct_fb", r[2].settleTime(0.1 * fb, T));
  report("sec4_4_2.variable.t_10pct_fb", r[3].settleTime(0.1 * fb, T));
  report("sec4_4_2.fixed.final_rms", r[2].finalRms(T));
  report("sec4_4_2.variable.final_rms", r[3].finalRms(T));
  report("sec4_4_2.fixed.theta_rel_distance_from_true", relDistance(r[2].finalTheta(), th0));
  report("sec4_4_2.variable.theta_rel_distance_from_true", relDistance(r[3].finalTheta(), th0));
  EXPECT_FALSE(std::isfinite(r[1].settleTime(0.1 * fb, T)));  // Alali: no convergence
  EXPECT_GT(r[1].finalRms(T), fb);                             // ... and worse than FB only
  for (size_t i = 2; i < 4; ++i) {
    EXPECT_TRUE(std::isfinite(r[i].settleTime(0.1 * fb, T)));
    EXPECT_LT(r[i].finalRms(T), 0.01 * fb);
  }
  EXPECT_LT(r[3].settleTime(0.1 * fb, T), r[2].settleTime(0.1 * fb, T));
}

// Sec. 4.4.3, Figs. 53–54: unstable MIMO plant, variable gain: tracking succeeds
// and Theta settles.
TEST(NoguchiCh4, Sec4_4_3_MimoUnstable) {
  const char* f = "noguchi_4_4_3.yaml";
  const auto r = runAll({law(f, "fb_only", 100.0), gain(f, "variable")});
  const double T = 20.0, fb = r[0].finalRms(T);
  const Mat th0 = trueTheta(f, "pit_fel_improved");
  report("sec4_4_3.fb_only.rms", fb);
  report("sec4_4_3.variable.t_10pct_fb", r[1].settleTime(0.1 * fb, T));
  report("sec4_4_3.variable.final_rms", r[1].finalRms(T));
  report("sec4_4_3.variable.theta_rel_distance_from_true", relDistance(r[1].finalTheta(), th0));
  report("sec4_4_3.variable.theta_drift_last10pct", r[1].thetaDrift(0.9 * r[1].horizon));
  EXPECT_FALSE(r[0].diverged);
  EXPECT_LT(r[1].finalRms(T), 0.01 * fb);
}

// Sec. 4.5.1, Figs. 55–71: model car. Muramatsu and the proposed fixed gain
// converge at similar speed (slowly: ~1600 s to 10 % of FB), the variable gain (sigma = 1e4)
// faster; |x0|, |u| < pi/6 (x0 near the limit for the variable gain); sigma = 1e6 leaves it.
TEST(NoguchiCh4, Sec4_5_1_CarVariableFasterWithinLinearRange) {
  const char* f = "noguchi_4_5_1_car.yaml";
  const auto r = runAll({law(f, "fb_only", 100.0), law(f, "fel_muramatsu"), gain(f, "fixed"), gain(f, "variable", 600.0),
                         RunSpec{f, {"compensator.laws.pit_fel_improved.sigma=1.0e6"}, 600.0}});
  const double T = 5.0, fb = r[0].finalRms(T);
  const double tm = r[1].settleTime(0.1 * fb, T), tf = r[2].settleTime(0.1 * fb, T),
               tv = r[3].settleTime(0.1 * fb, T);
  report("sec4_5_1.fb_only.rms", fb);
  report("sec4_5_1.muramatsu.t_10pct_fb", tm);
  report("sec4_5_1.fixed.t_10pct_fb", tf);
  report("sec4_5_1.variable.t_10pct_fb", tv);
  for (size_t i = 1; i < r.size(); ++i) {
    report("sec4_5_1." + std::to_string(i) + ".max_abs_x0", r[i].max_abs_x0);
    report("sec4_5_1." + std::to_string(i) + ".max_abs_u", r[i].max_abs_u);
  }
  ASSERT_TRUE(std::isfinite(tm));
  ASSERT_TRUE(std::isfinite(tf));
  ASSERT_TRUE(std::isfinite(tv));
  EXPECT_NEAR(tf / tm, 1.0, 0.2);
  EXPECT_LT(tv, 0.5 * tf);
  for (size_t i = 1; i < 4; ++i) {
    EXPECT_LT(r[i].max_abs_x0, M_PI / 6);
    EXPECT_LT(r[i].max_abs_u, M_PI / 6);
  }
  EXPECT_GT(std::max(r[4].max_abs_x0, r[4].max_abs_u), M_PI / 6);
}

// Sec. 4.5.2, Figs. 72–77: coupled carts, fixed (alpha = 100) and variable
// (sigma = 5e4) both track; the variable gain is particularly fast.
TEST(NoguchiCh4, Sec4_5_2_CartsVariableParticularlyFast) {
  const char* f = "noguchi_4_5_2_carts.yaml";
  const auto r = runAll({law(f, "fb_only", 100.0), gain(f, "fixed"), gain(f, "variable")});
  const double T = 20.0, fb = r[0].finalRms(T);
  const double tf = r[1].settleTime(0.1 * fb, T), tv = r[2].settleTime(0.1 * fb, T);
  report("sec4_5_2.fb_only.rms", fb);
  report("sec4_5_2.fixed.t_10pct_fb", tf);
  report("sec4_5_2.variable.t_10pct_fb", tv);
  report("sec4_5_2.fixed.final_rms", r[1].finalRms(T));
  report("sec4_5_2.variable.final_rms", r[2].finalRms(T));
  report("sec4_5_2.variable.peak_window_rms_over_fb", [&] {
    double m = 0.0;
    for (double t = 5.0; t <= r[2].horizon; t += 0.5) m = std::max(m, r[2].rms(t, 5.0));
    return m / fb;
  }());
  ASSERT_TRUE(std::isfinite(tf));
  ASSERT_TRUE(std::isfinite(tv));
  EXPECT_LT(tv, 0.5 * tf);
}
