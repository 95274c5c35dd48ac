// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011 Chapter 3 (PIT-FEL [51] vs Miyamura/Alali [7,9]): Secs. 3.3 and 3.4, Figs. 8–37.
// Metrics: see noguchi_harness.hpp and doc/reproduction/noguchi.md.
#include <complex>

#include "noguchi_harness.hpp"

using namespace noguchi;

namespace {
const char* k33 = "noguchi_3_3_alpha0p5.yaml";
const char* k33a3 = "noguchi_3_3_alpha3.yaml";
RunSpec law(const char* file, const std::string& id, double horizon = -1.0) {
  return RunSpec{file, {"compensator.law=" + id}, horizon};
}
}  // namespace

// Sec. 3.3, Fig. 8: with FB only the output amplitude does not match w: the
// steady-state amplitude ratio |y|/|w| equals |T(j 2 pi/5)| of T = PK/(1+PK) (0.6315), far from 1.
TEST(NoguchiCh3, Sec3_3_Fig8_FbOnlyAmplitudeMismatch) {
  const auto ex = load(law(k33, "fb_only"));
  fel::Simulation sim = ex.makeSimulation();
  double ymax = 0.0, wmax = 0.0;
  sim.run([&](const fel::StepSignals& s) {
    if (s.t >= 70.0) {
      ymax = std::max(ymax, std::abs(s.y(0)));
      wmax = std::max(wmax, std::abs(s.w(0)));
    }
  });
  const std::complex<double> jw(0.0, 2.0 * M_PI / 5.0);
  const double T = std::abs(20.0 / (jw * jw + 7.0 * jw + 12.0 + 20.0));
  report("sec3_3.fb_only.amplitude_ratio", ymax / wmax);
  report("sec3_3.fb_only.expected_ratio", T);
  EXPECT_NEAR(ymax / wmax, T, 0.01 * T);
  EXPECT_LT(ymax / wmax, 0.7);
}

// Sec. 3.3, Figs. 9–14: both FEL laws improve on FB only; the proposed (3
// parameters) settles below half the FB-only error earlier than the conventional (5), with
// alpha = 0.5 and with alpha = 3; alpha = 3 is faster than 0.5 for both, and its proposed
// residual error is closer to 0.
TEST(NoguchiCh3, Sec3_3_Figs9to14_ProposedFasterAndCloserToZero) {
  const auto r = runAll({law(k33, "fb_only"), law(k33, "fel_gradient"), law(k33, "pit_fel"),
                         law(k33a3, "fel_gradient"), law(k33a3, "pit_fel")});
  const double fb = r[0].finalRms(5.0);
  const double lvl = 0.5 * fb;
  const double tg05 = r[1].settleTime(lvl, 5.0), tp05 = r[2].settleTime(lvl, 5.0);
  // alpha = 3 is below half the FB level from the first window on: compare at 30 %.
  const double tg3 = r[3].settleTime(0.3 * fb, 5.0), tp3 = r[4].settleTime(0.3 * fb, 5.0);
  const double tg3h = r[3].settleTime(lvl, 5.0), tp3h = r[4].settleTime(lvl, 5.0);
  report("sec3_3.fb_only.rms", fb);
  report("sec3_3.alpha0.5.gradient.final_rms", r[1].finalRms(5.0));
  report("sec3_3.alpha0.5.pit.final_rms", r[2].finalRms(5.0));
  report("sec3_3.alpha3.gradient.final_rms", r[3].finalRms(5.0));
  report("sec3_3.alpha3.pit.final_rms", r[4].finalRms(5.0));
  report("sec3_3.alpha0.5.gradient.t_half_fb", tg05);
  report("sec3_3.alpha0.5.pit.t_half_fb", tp05);
  report("sec3_3.alpha3.gradient.t_half_fb", tg3h);
  report("sec3_3.alpha3.pit.t_half_fb", tp3h);
  report("sec3_3.alpha3.gradient.t_30pct_fb", tg3);
  report("sec3_3.alpha3.pit.t_30pct_fb", tp3);
  for (size_t i = 1; i < r.size(); ++i) {
    EXPECT_FALSE(r[i].diverged);
    EXPECT_LT(r[i].finalRms(5.0), lvl) << r[i].spec.file << " " << r[i].law;
  }
  EXPECT_LT(tp05, tg05);
  EXPECT_LT(tp3, tg3);
  EXPECT_LT(tg3h, tg05);
  EXPECT_LT(tp3h, tp05);
  EXPECT_LT(r[4].finalRms(5.0), 0.5 * r[3].finalRms(5.0));
  EXPECT_LT(r[4].finalRms(5.0), r[2].finalRms(5.0));
}

// Sec. 3.3, Figs. 15–16: with the PE multisine and alpha = 3, PIT-FEL's (H, J)
// converge to the true values (1, 8, 3) of eq. (37). The figures show 0–80 s; within 1 % takes
// far longer — we report the time after which every parameter stays within 1 %.
TEST(NoguchiCh3, Sec3_3_Figs15to16_PeRunReachesTrueValues) {
  RunSpec s{"noguchi_3_3_multisine.yaml", {"compensator.law=pit_fel"}};
  const RunOut o = run(s);
  Mat th0(1, 3);
  th0 << 1, 8, 3;
  double t_in = -1.0;
  for (const auto& p : o.theta) {
    const double d = ((p.second - th0).array() / th0.array()).abs().maxCoeff();
    if (d >= 0.01) t_in = -1.0;
    else if (t_in < 0.0) t_in = p.first;
  }
  report("sec3_3.multisine.t_within_1pct", t_in);
  report("sec3_3.multisine.final_H", o.finalTheta()(0, 0));
  report("sec3_3.multisine.final_J1", o.finalTheta()(0, 1));
  report("sec3_3.multisine.final_J2", o.finalTheta()(0, 2));
  report("sec3_3.multisine.dist_at_80s", ((o.thetaAt(80.0) - th0).array() / th0.array()).abs().maxCoeff());
  EXPECT_FALSE(o.diverged);
  ASSERT_GT(t_in, 0.0) << "never stayed within 1 % of (1, 8, 3)";
  EXPECT_LT(t_in, o.horizon);
  EXPECT_GT(t_in, 80.0);  // not within the 80 s the Sec. 3.3 figures plot
  // At 80 s the parameters are still far (> 10 %) from the true values.
  EXPECT_GT(((o.thetaAt(80.0) - th0).array() / th0.array()).abs().maxCoeff(), 0.1);
}

// Sec. 3.3, Figs. 17–18: derivative feedback K_d = 4 improves the error accuracy of
// PIT-FEL (same multisine, alpha = 3, 80 s).
TEST(NoguchiCh3, Sec3_3_Fig18_DerivativeFeedbackImproves) {
  const auto r = runAll({RunSpec{"noguchi_3_3_derivative.yaml", {}},
                         RunSpec{"noguchi_3_3_multisine.yaml", {}, 80.0}});
  report("sec3_3.derivative.final_rms", r[0].finalRms(5.0));
  report("sec3_3.no_derivative.final_rms", r[1].finalRms(5.0));
  EXPECT_FALSE(r[0].diverged);
  EXPECT_LT(r[0].finalRms(5.0), r[1].finalRms(5.0));
}

// Sec. 3.4.2, Figs. 20–31: model car. FB only does not track; conventional (5
// parameters) and proposed (3) both track with converging parameters at similar speed, and
// |x0|, |u| stay below pi/6.
TEST(NoguchiCh3, Sec3_4_2_CarBothTrackSimilarSpeedWithinLinearRange) {
  const char* f = "noguchi_3_4_2_car.yaml";
  const auto r = runAll({law(f, "fb_only"), law(f, "fel_gradient"), law(f, "pit_fel")});
  const double fb = r[0].finalRms(5.0);
  const double tg = r[1].settleTime(0.1 * fb, 5.0), tp = r[2].settleTime(0.1 * fb, 5.0);
  report("sec3_4_2.fb_only.rms", fb);
  report("sec3_4_2.gradient.t_10pct_fb", tg);
  report("sec3_4_2.pit.t_10pct_fb", tp);
  report("sec3_4_2.gradient.final_rms", r[1].finalRms(5.0));
  report("sec3_4_2.pit.final_rms", r[2].finalRms(5.0));
  report("sec3_4_2.pit.max_abs_x0", r[2].max_abs_x0);
  report("sec3_4_2.pit.max_abs_u", r[2].max_abs_u);
  report("sec3_4_2.gradient.max_abs_x0", r[1].max_abs_x0);
  report("sec3_4_2.gradient.max_abs_u", r[1].max_abs_u);
  EXPECT_GT(fb, 0.1);  // FB only: error of the order of the reference (0.25 m)
  ASSERT_TRUE(std::isfinite(tg));
  ASSERT_TRUE(std::isfinite(tp));
  EXPECT_NEAR(tp / tg, 1.0, 0.2);
  for (size_t i = 1; i < 3; ++i) {
    EXPECT_LT(r[i].max_abs_x0, M_PI / 6);
    EXPECT_LT(r[i].max_abs_u, M_PI / 6);
    EXPECT_LT(r[i].thetaDrift(0.9 * r[i].horizon), 0.01 * r[i].finalTheta().cwiseAbs().maxCoeff());
  }
}

// Sec. 3.4.4, Figs. 33–37: coupled carts, alpha = 100. Conventional (20 parameters)
// converges. DOES NOT HOLD for the proposed (12 parameters): with alpha = 100 its gradient law
// diverges here (at Ts = 1 ms and 0.5 ms alike); with alpha = 30 it converges. The gradient law
// has no convergence guarantee without the PR condition (Ch. 2, eq. (6); Ch. 3 keeps that law
// and gives no convergence analysis), and the high-frequency gain of the PD (227) drives the
// u_fb teaching signal hard.
TEST(NoguchiCh3, Sec3_4_4_CartsConventionalConvergesProposedDivergesAtAlpha100) {
  const char* f = "noguchi_3_4_4_carts.yaml";
  const auto r = runAll({law(f, "fb_only"), law(f, "fel_gradient"), law(f, "pit_fel"),
                         RunSpec{f, {"compensator.law=pit_fel", "compensator.laws.pit_fel.alpha=30"}}});
  const double fb = r[0].finalRms(5.0);
  report("sec3_4_4.fb_only.rms", fb);
  report("sec3_4_4.gradient.final_rms", r[1].finalRms(5.0));
  report("sec3_4_4.gradient.t_10pct_fb", r[1].settleTime(0.1 * fb, 5.0));
  report("sec3_4_4.pit_alpha100.final_rms", r[2].finalRms(5.0));
  report("sec3_4_4.pit_alpha100.max_abs_u", r[2].max_abs_u);
  report("sec3_4_4.pit_alpha30.final_rms", r[3].finalRms(5.0));
  report("sec3_4_4.pit_alpha30.t_10pct_fb", r[3].settleTime(0.1 * fb, 5.0));
  EXPECT_GT(fb, 0.1);
  EXPECT_TRUE(std::isfinite(r[1].settleTime(0.1 * fb, 5.0)));
  EXPECT_TRUE(r[2].diverged || r[2].finalRms(5.0) > 2.0 * fb);
  EXPECT_TRUE(std::isfinite(r[3].settleTime(0.1 * fb, 5.0)));
}
