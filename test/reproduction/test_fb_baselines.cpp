// SPDX-License-Identifier: BSD-3-Clause
// FB-only baselines of Noguchi (2011): Fig. 8 (Sec. 3.3), the model car (Sec. 3.4.2, Fig. 20)
// and the coupled carts (Sec. 3.4.4, Fig. 33), run from the experiment files themselves; and
// the step-size refinement of DESIGN §3 (Ts -> Ts/10 changes the L2 metric by < 1 %).
#include <gtest/gtest.h>

#include <cmath>
#include <complex>
#include <thread>

#include "feedback_error_learning/config/experiment.hpp"

using namespace fel;
using namespace fel::config;

namespace {

YAML::Node experiment(const std::string& name) {
  return loadYamlFile(std::string(FEL_SOURCE_DIR) + "/config/experiments/" + name + ".yaml");
}

struct RunResult {
  std::unique_ptr<Simulation> sim;
  SimulationResult result;
  double metric(const std::string& name) const {
    for (const auto& kv : result.metrics)
      if (kv.first == name) return kv.second;
    ADD_FAILURE() << "no metric " << name;
    return NAN;
  }
};

RunResult run(const YAML::Node& y) {
  const Experiment ex = loadExperiment(y, "test");
  RunResult r;
  r.sim = std::make_unique<Simulation>(ex.makeSimulation());
  r.result = r.sim->run();
  EXPECT_FALSE(r.result.diverged);
  return r;
}

YAML::Node withTs(YAML::Node y, double Ts) {
  YAML::Node c = YAML::Clone(y);
  c["simulation"]["Ts"] = Ts;
  return c;
}

}  // namespace

// Noguchi §3.3 Fig. 8: with K = 20 only, y does not reach w's amplitude.
// Tested (a) at DC (a ratio the thesis does not print; it follows from its P and K): a
// constant r gives y/w -> 20/32 = 0.625; and (b) for the figure's sine of period 5 s (the
// reference of Figs. 8-14 is not stated; the experiment file uses period 5 s), the
// steady-state amplitude ratio equals
// |T(j w)| = |20/((j w)^2 + 7 j w + 32)| = 0.6316 at w = 2 pi/5.
TEST(Noguchi_3_3_Fig8, FbOnlyAmplitudeRatio) {
  YAML::Node dc = experiment("noguchi_3_3_fb_only");
  dc["reference"] = YAML::Load("{type: constant, value: 1.0}");
  dc["simulation"]["horizon"] = 20.0;
  const RunResult d = run(dc);
  const SignalHistory& y = d.sim->history("y");
  const SignalHistory& w = d.sim->history("w");
  const size_t last = y.size() - 1;
  EXPECT_NEAR(y.at(last, 0) / w.at(last, 0), 0.625, 1e-6);

  const RunResult s = run(experiment("noguchi_3_3_fb_only"));
  const double ratio = s.metric("max_abs_y_last20s") / s.metric("max_abs_w_last20s");
  const double om = 2 * M_PI / 5.0;
  const double T = 20.0 / std::abs(std::complex<double>(32.0 - om * om, 7.0 * om));
  EXPECT_NEAR(ratio, T, 2e-3 * T) << "measured " << ratio << ", |T(jw)| = " << T;
  EXPECT_LT(ratio, 0.7);  // far from tracking (ratio 1)
}

// Noguchi §3.4.2 Fig. 20: the model car 9/s^2 with PD 0.1 + 0.1 s/(0.01 s + 1) does not track
// w = 25/(s+5)^2 r: over the last reference period the RMS error exceeds half of w's RMS
// (measured: 1.20 x).
TEST(Noguchi_3_4_2_Fig20, CarFbOnlyDoesNotTrack) {
  const RunResult r = run(experiment("noguchi_3_4_2_car_fb_only"));
  const double e = r.metric("rms_e_last_period"), w = r.metric("rms_w_last_period");
  EXPECT_GT(w, 0.15);  // w itself is ~0.25 amplitude (W(j 2 pi/5) ~ 0.94)
  EXPECT_GT(e, 0.5 * w) << "rms e " << e << " vs rms w " << w;
}

// Noguchi §3.4.4 Fig. 33: the coupled carts with PD 2 + 2.25 s/(0.01 s + 1) per channel do not
// track: over the last common period (20 s) each channel's RMS error is more than 10 % of that
// channel's RMS w (measured: 15 % and 21 %).
TEST(Noguchi_3_4_4_Fig33, CartsFbOnlyDoNotTrack) {
  const RunResult r = run(experiment("noguchi_3_4_4_carts_fb_only"));
  const SignalHistory& w = r.sim->history("w");
  const SignalHistory& e = r.sim->history("e");
  for (int ch = 0; ch < 2; ++ch) {
    const double rw = w.rms(20.0, 40.0, ch), re = e.rms(20.0, 40.0, ch);
    EXPECT_GT(rw, 0.4) << "channel " << ch;
    EXPECT_GT(re, 0.1 * rw) << "channel " << ch << ": rms e " << re << " vs rms w " << rw;
  }
}

// DESIGN §3: refining Ts ten-fold changes a baseline's L2 metric by less than 1 % (Fig. 8, the
// car and the carts; the runs go in parallel threads). The car and carts PD controllers use the
// triangle hold (discretization: foh); with zoh their L2 moves by 3.3 % and 3.7 % (see
// test/unit/test_foh.cpp for the mechanism: the filtered derivative acts as K_d (1 + Ts/2 tau)).
TEST(StepSizeRefinement, TenfoldSmallerTsChangesL2ByLessThanOnePercent) {
  const std::vector<std::string> names = {"noguchi_3_3_fb_only", "noguchi_3_4_2_car_fb_only",
                                          "noguchi_3_4_4_carts_fb_only"};
  std::vector<double> coarse(names.size()), fine(names.size());
  std::vector<std::thread> threads;
  for (size_t i = 0; i < names.size(); ++i) {
    threads.emplace_back([&, i] {
      const YAML::Node y = experiment(names[i]);
      const double Ts = y["simulation"]["Ts"].as<double>();
      coarse[i] = run(y).metric("l2_e");
      fine[i] = run(withTs(y, Ts / 10)).metric("l2_e");
    });
  }
  for (auto& t : threads) t.join();
  for (size_t i = 0; i < names.size(); ++i) {
    EXPECT_GT(coarse[i], 0.0) << names[i];
    EXPECT_LT(std::abs(fine[i] - coarse[i]), 0.01 * coarse[i])
        << names[i] << ": L2 " << coarse[i] << " at Ts, " << fine[i] << " at Ts/10";
    std::printf("[ refine   ] %s: L2 %.6g (Ts) vs %.6g (Ts/10), %.3g %%\n", names[i].c_str(), coarse[i],
                fine[i], 100.0 * std::abs(fine[i] - coarse[i]) / coarse[i]);
  }
}

// Textbook Sec. 5.2 / Sec. 6.3 (book (6.45)-(6.46)): the DOB rejects a step input disturbance on
// the rigid body without steady-state error, despite a 20 % nominal-inertia error; the PD alone
// keeps e = -d/K_p.
TEST(Textbook_5_4_Dob, RejectsStepInputDisturbanceOnRigidBody) {
  const YAML::Node y = experiment("textbook_5_4_dob_rigid_body");
  const RunResult with_dob = run(y);
  YAML::Node pd = YAML::Clone(y);
  pd["feedback_controller"].remove("disturbance_observer");
  const RunResult without = run(pd);
  const double e_pd = without.metric("max_abs_e_last_half_s");
  const double e_dob = with_dob.metric("max_abs_e_last_half_s");
  EXPECT_NEAR(e_pd, 0.5 / 20.0, 1e-4);
  EXPECT_LT(e_dob, 1e-2 * e_pd) << "with DOB " << e_dob << ", PD alone " << e_pd;
  EXPECT_LT(with_dob.metric("settling_time_after_disturbance"), 2.0);  // into 1 mm within 2 s (measured 0.58 s)
  std::printf("[ dob      ] |e| after 5.5 s: PD %.4g, PD+DOB %.3g; settling (1 mm) after the step %.3g s\n",
              e_pd, e_dob, with_dob.metric("settling_time_after_disturbance"));
}

// Textbook Sec. 6.4.1 / Sec. 6.4 (multi-DOF acceleration control): on the 2-link arm the
// interference H(q) q'' and the Coriolis terms are disturbances a per-joint DOB cancels: with
// the DOB the joint errors follow those of the decoupled nominal loop (J_n s^2 per joint, same
// PD), with the PD alone they deviate. Measured as the RMS over the last 5 s of
// e(t) - e_nominal(t).
TEST(Textbook_5_5_TwoLinkDob, DobMakesJointsBehaveLikeTheNominalModel) {
  const YAML::Node y = experiment("textbook_5_5_two_link_dob");
  YAML::Node pd = YAML::Clone(y);
  pd["feedback_controller"].remove("disturbance_observer");
  YAML::Node nominal = YAML::Clone(pd);
  nominal["plant"]["m2"] = 0.0;   // no end-effector mass: M = diag(J_m + m1 l^2)
  nominal["plant"]["J_m1"] = 0.05;  // = J_n - m1 l^2
  nominal["plant"]["J_m2"] = 0.05;
  const RunResult a = run(y), b = run(pd), n = run(nominal);
  const SignalHistory &ea = a.sim->history("e"), &eb = b.sim->history("e"), &en = n.sim->history("e");
  const size_t k0 = static_cast<size_t>(5.0 / 1e-3);
  double da = 0.0, db = 0.0;
  for (size_t k = k0; k < en.size(); ++k) {
    for (int ch = 0; ch < 2; ++ch) {
      da += std::pow(ea.at(k, ch) - en.at(k, ch), 2);
      db += std::pow(eb.at(k, ch) - en.at(k, ch), 2);
    }
  }
  da = std::sqrt(da / (en.size() - k0));
  db = std::sqrt(db / (en.size() - k0));
  const double rms_n = n.metric("rms_e_last5s");
  std::printf("[ 2-link   ] RMS(e - e_nominal): PD+DOB %.3g, PD %.3g (RMS e_nominal %.3g)\n", da, db, rms_n);
  EXPECT_GT(db, 0.1 * rms_n);   // the coupling is visible without the DOB
  EXPECT_LT(da, 0.2 * db);      // and mostly cancelled with it (measured: 0.13 x)
}
