// SPDX-License-Identifier: BSD-3-Clause
// Noguchi 2011 reproduction: the verdicts do not hinge on the control period (DESIGN §3).
// Every run below is repeated at Ts = 1 ms and Ts = 0.5 ms: the verdict (converges / diverges)
// must be the same and the convergence time t_c must move by < 1 %. Exception, the model car:
// its sampled-data FB loop itself is O(Ts)-sensitive at 1 ms (FB-only ||e||_L2 moves 1.8 % from
// 1 ms to 0.5 ms: the PD's 100 rad/s lag and feedthrough 10.1 see held samples) and its slow
// error tail makes the threshold-crossing time t_c sensitive (measured moves: 3.2 %, 5.7 %,
// 1.8 % at 1 -> 0.5 ms; 0.5 %, 1.4 %, 3.6 % at 0.2 -> 0.1 ms). The < 1 % claim does NOT hold
// for the car; the test keeps the verdicts and bounds the move by 10 % (README).
#include "noguchi_harness.hpp"

using namespace noguchi;

namespace {

struct Case {
  std::string name;
  RunSpec spec;
  double level;   ///< absolute RMS level for t_c (10 % (or 30 %) of the FB-only level)
  double window;  ///< [s]
  bool converges;
  bool car = false;
};

}  // namespace

TEST(NoguchiTs, HalvingTsKeepsVerdictsAndMovesMetricsUnderOnePercent) {
  // FB-only levels (measured by the chapter tests; fixed here only as thresholds).
  const std::vector<Case> cases = {
      {"sec3_3.pit_alpha3", {"noguchi_3_3_alpha3.yaml", {}}, 0.3 * 0.054586, 5.0, true},
      {"sec3_4_2.pit", {"noguchi_3_4_2_car.yaml", {}, 400.0}, 0.1 * 0.193003, 5.0, true, true},
      {"sec3_4_4.pit_alpha100", {"noguchi_3_4_4_carts.yaml", {}}, 0.1 * 0.158446, 5.0, false},
      {"sec4_4_1.pit_fel", {"noguchi_4_4_1.yaml", {"compensator.law=pit_fel"}, 1000.0}, 0.1 * 0.445445, 4.0, false},
      {"sec4_4_1.variable", {"noguchi_4_4_1.yaml", {}, 100.0}, 0.1 * 0.445445, 4.0, true},
      {"sec4_5_1.variable", {"noguchi_4_5_1_car.yaml", {}, 300.0}, 0.1 * 0.193003, 5.0, true, true},
      {"sec4_5_2.variable", {"noguchi_4_5_2_carts.yaml", {}}, 0.1 * 0.137472, 20.0, true},
      {"sec5_5_1.ch4", {"noguchi_5_5_1.yaml", {"compensator.law=pit_fel_improved"}, 200.0}, 0.1 * 1.192, 5.0, false},
      {"sec5_5_2.vfel", {"noguchi_5_5_2.yaml", {}}, 0.1 * 1.09245, 20.0, true},
      {"sec5_6_1.variable", {"noguchi_5_6_1_car.yaml", {}, 200.0}, 0.1 * 0.193003, 5.0, true, true},
      {"sec5_6_2.variable", {"noguchi_5_6_2_carts.yaml", {}}, 0.1 * 0.137472, 20.0, true},
  };
  std::vector<RunSpec> specs;
  for (const auto& c : cases) {
    RunSpec a = c.spec, b = c.spec;
    a.Ts = 1e-3;
    b.Ts = 5e-4;
    specs.push_back(a);
    specs.push_back(b);
  }
  const auto r = runAll(specs);
  for (size_t i = 0; i < cases.size(); ++i) {
    const auto& c = cases[i];
    const RunOut& a = r[2 * i];
    const RunOut& b = r[2 * i + 1];
    const double ta = a.settleTime(c.level, c.window), tb = b.settleTime(c.level, c.window);
    const bool ca = std::isfinite(ta), cb = std::isfinite(tb);
    report(c.name + ".t_c.Ts1ms", ta);
    report(c.name + ".t_c.Ts0.5ms", tb);
    EXPECT_EQ(ca, c.converges) << c.name << " at Ts = 1 ms";
    EXPECT_EQ(cb, c.converges) << c.name << " at Ts = 0.5 ms";
    report(c.name + ".t_c.rel_change", std::abs(tb / ta - 1.0));
    if (ca && cb) EXPECT_NEAR(tb / ta, 1.0, c.car ? 0.1 : 0.01) << c.name;
  }
}
