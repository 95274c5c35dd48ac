// SPDX-License-Identifier: BSD-3-Clause
// The streaming metrics (MetricAccumulator) against the batch ones (SignalHistory): the same
// result bit for bit, for every kind, over random signals, edge windows and runs that end
// before, inside or after the window.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>

#include "feedback_error_learning/core/sim/engine.hpp"
#include "feedback_error_learning/core/sim/metric_accumulator.hpp"

using namespace fel;

namespace {
using Kind = MetricSpec::Kind;
const Kind kKinds[] = {Kind::kL2,          Kind::kRms,   Kind::kMaxAbs, Kind::kSettlingTime, Kind::kFinalValue,
                       Kind::kSteadyStateMaxAbs, Kind::kPeak};

uint64_t bits(double x) {
  uint64_t b;
  std::memcpy(&b, &x, sizeof b);
  return b;
}

// Bitwise equal (any NaN equals any NaN: both code paths produce the same quiet NaN, but the
// sign of a NaN is not part of the contract).
::testing::AssertionResult same(double batch, double stream) {
  if ((std::isnan(batch) && std::isnan(stream)) || bits(batch) == bits(stream)) return ::testing::AssertionSuccess();
  return ::testing::AssertionFailure() << "batch " << batch << " (0x" << std::hex << bits(batch) << ") stream "
                                       << stream << " (0x" << bits(stream) << ")";
}

// A random signal: a decaying oscillation plus noise, with stretches inside the band, exact
// zeros, values exactly on the band and (rarely) a NaN or an infinity.
struct Signal {
  std::mt19937_64 rng;
  int channels;
  double band;
  bool specials;
  explicit Signal(uint64_t seed, int m, double b, bool sp) : rng(seed), channels(m), band(b), specials(sp) {}
  Vec next(size_t k) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    std::uniform_int_distribution<int> pick(0, 99);
    Vec v(channels);
    for (int i = 0; i < channels; ++i) {
      const int p = pick(rng);
      const double env = std::exp(-0.02 * static_cast<double>(k));
      if (p < 8) v(i) = 0.0;
      else if (p < 12) v(i) = (p % 2 ? band : -band);
      else if (specials && p == 12) v(i) = std::numeric_limits<double>::quiet_NaN();
      else if (specials && p == 13) v(i) = -std::numeric_limits<double>::infinity();
      else if (p < 50) v(i) = 0.5 * band * u(rng);
      else v(i) = (3.0 * env + 0.2) * u(rng) * 10.0 * band;
    }
    return v;
  }
};

void compareOne(const MetricSpec& spec, int channels, double Ts, double horizon, SignalHistory::Samples kind,
                size_t n, uint64_t seed, bool specials, const std::string& what) {
  SignalHistory h(channels, Ts, 0, kind);
  MetricAccumulator a(spec, channels, Ts, horizon, kind);
  Signal sig(seed, channels, spec.band > 0 ? spec.band : 0.1, specials);
  for (size_t k = 0; k <= n; ++k) {
    // compare after every prefix (the run may end at any step)
    std::string nb, na;
    const double b = runMetric(h, spec, horizon, false, nb);
    const double s = runMetric(a, false, na);
    ASSERT_TRUE(same(b, s)) << what << " kind " << MetricSpec::kindName(spec.kind) << " after " << k
                            << " samples, from " << spec.from << " to " << spec.to << " Ts " << Ts << " ch "
                            << spec.channel;
    ASSERT_EQ(nb, na) << what;
    ASSERT_EQ(h.samplesIn(spec.from, spec.to < 0 ? horizon : spec.to), a.samplesInWindow()) << what;
    if (k == n) break;
    const Vec v = sig.next(k);
    h.push(v);
    a.push(v);
  }
  std::string note;
  EXPECT_TRUE(std::isinf(runMetric(a, true, note)));  // diverged: +inf, as the batch
}
}  // namespace

TEST(MetricAccumulator, EqualsTheBatchMetricsBitForBitOnRandomSignalsAndEdgeWindows) {
  std::mt19937_64 rng(20261222);
  const double Tss[] = {1e-3, 0.1, 0.3, 1.0 / 3.0, 0.05};
  int cases = 0;
  for (int rep = 0; rep < 40; ++rep) {
    for (Kind kind : kKinds) {
      for (auto samples : {SignalHistory::Samples::kHeld, SignalHistory::Samples::kPoints}) {
        const double Ts = Tss[rep % 5];
        const size_t n = 30 + static_cast<size_t>(rep % 7) * 11;  // 30 .. 96 samples
        const double T = static_cast<double>(n) * Ts;
        std::uniform_real_distribution<double> u(0.0, 1.0);
        const int channels = 1 + rep % 3;
        MetricSpec s;
        s.name = "m";
        s.kind = kind;
        s.channel = (rep % 4 == 0) ? 0 : (rep % 4 == 1 && channels > 1) ? channels - 1 : -1;
        s.band = 0.1;
        s.scale = (rep % 5 == 0) ? 180.0 / M_PI : 1.0;
        // windows: whole run, on the grid, off the grid, one sample, beyond the run, before it
        switch (rep % 8) {
          case 0: s.from = 0.0; s.to = -1.0; break;
          case 1: s.from = 5 * Ts; s.to = 17 * Ts; break;
          case 2: s.from = u(rng) * 0.5 * T; s.to = s.from + (0.1 + u(rng)) * 0.5 * T; break;
          case 3: s.from = 3 * Ts; s.to = 4 * Ts; break;                  // one sample
          case 4: s.from = 1.5 * T; s.to = 2.0 * T; break;                // after the run: absent
          case 5: s.from = 0.5 * T; s.to = 3.0 * T; break;                // beyond the run's end
          case 6: s.from = 0.0; s.to = 0.4 * Ts; break;                   // inside the first period
          case 7: s.from = 0.25 * T; s.to = -1.0; break;
        }
        const double horizon = (rep % 3 == 0) ? T : (rep % 3 == 1) ? 0.6 * T : 2.0 * T;
        compareOne(s, channels, Ts, horizon, samples, n, 1000 + static_cast<uint64_t>(rep), rep % 6 == 5,
                   "rep " + std::to_string(rep));
        ++cases;
      }
    }
  }
  EXPECT_EQ(cases, 40 * 7 * 2);
}

// The steady-state max on signals built to hit its branches: settles inside the window, never
// settles (the second half, with a decreasing tail outside the band), never leaves the band.
TEST(MetricAccumulator, SteadyStateMaxOverItsBranchesEqualsTheBatch) {
  const double Ts = 0.01, band = 0.05;
  for (int shape = 0; shape < 3; ++shape) {
    MetricSpec s{"ss", Kind::kSteadyStateMaxAbs, "e", -1, 0.0, -1.0, band};
    SignalHistory h(1, Ts);
    MetricAccumulator a(s, 1, Ts, 10.0);
    for (size_t k = 0; k < 1000; ++k) {
      const double t = static_cast<double>(k) * Ts;
      const double v = shape == 0 ? std::exp(-t) * std::cos(7 * t) : shape == 1 ? 1.0 - 0.05 * t : 0.01 * std::sin(t);
      h.push(Vec::Constant(1, v));
      a.push(Vec::Constant(1, v));
      ASSERT_TRUE(same(h.evaluate(s, 10.0), a.value())) << "shape " << shape << " k " << k;
    }
  }
}

// MetricSet (what the engine and the recorder use) reports what runMetric over the histories
// reports, absent windows with the same note.
TEST(MetricAccumulator, MetricSetReportsAsTheEngineOverHistories) {
  const double Ts = 0.001;
  std::vector<MetricSpec> specs;
  specs.push_back({"l2_e", Kind::kL2, "e", -1, 0.0, -1.0, 0.0});
  specs.push_back({"rms_u", Kind::kRms, "u", 0, 0.1, 0.2, 0.0});
  specs.push_back({"last20", Kind::kMaxAbs, "y", -1, 380.0, 400.0, 0.0});
  specs.push_back({"peak_w", Kind::kPeak, "w", 1, 0.0, -1.0, 0.0});
  MetricSet set(specs, 2, 1, Ts, 0.5);
  std::vector<SignalHistory> hs = {SignalHistory(2, Ts), SignalHistory(1, Ts), SignalHistory(2, Ts),
                                   SignalHistory(2, Ts)};
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  for (int k = 0; k < 500; ++k) {
    StepSignals st;
    st.ref.r = Vec::Constant(2, g(rng));
    st.w = (Vec(2) << g(rng), g(rng)).finished();
    st.fb_reference = st.w;
    st.u_ff = Vec::Constant(1, g(rng));
    st.e = (Vec(2) << g(rng), g(rng)).finished();
    st.u_fb = st.u_ff;
    st.u = Vec::Constant(1, g(rng));
    st.y = (Vec(2) << g(rng), g(rng)).finished();
    set.push(st);
    hs[0].push(st.e);
    hs[1].push(st.u);
    hs[2].push(st.y);
    hs[3].push(st.w);
  }
  std::vector<std::pair<std::string, double>> got;
  std::map<std::string, std::string> notes;
  set.report(false, got, notes);
  ASSERT_EQ(got.size(), specs.size());
  for (size_t i = 0; i < specs.size(); ++i) {
    std::string note;
    const double want = runMetric(hs[i], specs[i], 0.5, false, note);
    EXPECT_EQ(got[i].first, specs[i].name);
    EXPECT_TRUE(same(want, got[i].second)) << specs[i].name;
    EXPECT_EQ(notes.count(specs[i].name) ? notes[specs[i].name] : "", note);
  }
  EXPECT_EQ(notes.size(), 1u);  // last20 lies after the 0.5-s run
  MetricSpec bad{"x", Kind::kL2, "q", -1, 0.0, -1.0, 0.0};
  EXPECT_THROW(MetricSet({bad}, 1, 1, Ts, 1.0), Error);
}

// A signal that stays outside the band and keeps decreasing fills the steady-state queue with
// every sample of the second half: past its 1024 reserved entries it grows (the ring doubles,
// in order) and the value stays the batch's.
TEST(MetricAccumulator, SteadyStateQueueGrowsPastItsReserveAndStaysExact) {
  const double Ts = 1e-3;
  MetricSpec s{"ss", Kind::kSteadyStateMaxAbs, "e", -1, 0.0, -1.0, 0.01};
  SignalHistory h(1, Ts);
  MetricAccumulator a(s, 1, Ts, 10.0);
  for (size_t k = 0; k < 6000; ++k) {
    const double v = 2.0 - 1e-4 * static_cast<double>(k) + (k % 1500 == 0 ? 0.5 : 0.0);
    h.push(Vec::Constant(1, v));
    a.push(Vec::Constant(1, v));
    if (k % 97 == 0 || k > 5990) ASSERT_TRUE(same(h.evaluate(s, 10.0), a.value())) << "k " << k;
  }
}
