// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the metrics on signals with known values.
#include <gtest/gtest.h>

#include <cmath>

#include "feedback_error_learning/core/sim/metrics.hpp"

using namespace fel;

namespace {
SignalHistory history(int channels, double Ts, double T, const std::function<Vec(double)>& f) {
  SignalHistory h(channels, Ts);
  const auto n = static_cast<size_t>(std::llround(T / Ts));
  for (size_t k = 0; k < n; ++k) h.push(f(k * Ts));
  return h;
}
}  // namespace

TEST(Metrics, L2RmsMaxOfConstantAndSine) {
  const double Ts = 1e-3;
  const SignalHistory c = history(1, Ts, 4.0, [](double) { return Vec::Constant(1, -3.0); });
  EXPECT_NEAR(c.l2(0.0, 4.0), 3.0 * 2.0, 1e-12);            // sqrt(9 * 4)
  EXPECT_NEAR(c.l2(1.0, 2.0), 3.0, 1e-12);                  // window [1, 2)
  EXPECT_NEAR(c.rms(0.5, 3.5), 3.0, 1e-12);
  EXPECT_NEAR(c.maxAbs(0.0, -1.0), 3.0, 0.0);
  // A sine of amplitude A over whole periods: RMS A/sqrt(2), L2 A sqrt(T/2), max A.
  const SignalHistory s = history(1, Ts, 10.0, [](double t) { return Vec::Constant(1, 2.0 * std::sin(2 * M_PI * t / 2.5)); });
  EXPECT_NEAR(s.rms(0.0, 10.0), 2.0 / std::sqrt(2.0), 1e-9);
  EXPECT_NEAR(s.l2(0.0, 10.0), 2.0 * std::sqrt(5.0), 1e-9);
  EXPECT_NEAR(s.maxAbs(0.0, 10.0), 2.0, 1e-5);
  // Two channels: the Euclidean norm over channels, or one channel.
  const SignalHistory v = history(2, Ts, 1.0, [](double) { return (Vec(2) << 3.0, 4.0).finished(); });
  EXPECT_NEAR(v.rms(0.0, 1.0, -1), 5.0, 1e-12);
  EXPECT_NEAR(v.rms(0.0, 1.0, 1), 4.0, 1e-12);
  EXPECT_NEAR(v.maxAbs(0.0, 1.0, 0), 3.0, 0.0);
}

// Settling time = last exit from the band, measured from `from`: for e^{-t} and band 0.05 it is
// ln 20 (to one period), for a signal that never leaves the band 0, for one that ends outside
// the window length.
TEST(Metrics, SettlingTime) {
  const double Ts = 1e-3;
  const SignalHistory e = history(1, Ts, 10.0, [](double t) { return Vec::Constant(1, std::exp(-t)); });
  EXPECT_NEAR(e.settlingTime(0.0, 10.0, 0.05), std::log(20.0), Ts);
  EXPECT_NEAR(e.settlingTime(1.0, 10.0, 0.05), std::log(20.0) - 1.0, Ts);
  EXPECT_DOUBLE_EQ(e.settlingTime(5.0, 10.0, 0.05), 0.0);
  EXPECT_NEAR(e.settlingTime(0.0, 2.0, 0.05), 2.0, 1e-12);  // not settled in [0, 2)
  MetricSpec bad{"st", MetricSpec::Kind::kSettlingTime, "e", -1, 0.0, -1.0, 0.0};
  EXPECT_THROW(bad.validate(), Error);  // band > 0 required
  MetricSpec win{"w", MetricSpec::Kind::kL2, "e", -1, 2.0, 1.0, 0.0};
  EXPECT_THROW(win.validate(), Error);  // to > from
  EXPECT_THROW(MetricSpec::parseKind("mean"), Error);
}
