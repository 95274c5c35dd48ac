// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the reference channels: sine, step, sum of sines, square, M-sequence
// (control textbook Sec. 7.2.3).
#include <gtest/gtest.h>

#include <cmath>
#include <numeric>

#include "feedback_error_learning/core/references/m_sequence.hpp"
#include "feedback_error_learning/core/references/multisine.hpp"
#include "feedback_error_learning/core/references/reference.hpp"
#include "feedback_error_learning/core/references/sine.hpp"
#include "feedback_error_learning/core/references/square.hpp"
#include "feedback_error_learning/core/references/step.hpp"


using namespace fel;

namespace {

// Central differences of r and r' against the analytic r' and r''.
void expectDerivativesMatch(const ReferenceChannel& c, double t0, double t1) {
  const double h = 1e-5;
  for (double t = t0; t < t1; t += 0.137) {
    double rp, rdp, rddp, rm, rdm, rddm, r, rd, rdd;
    c.sample(t + h, rp, rdp, rddp);
    c.sample(t - h, rm, rdm, rddm);
    c.sample(t, r, rd, rdd);
    EXPECT_NEAR((rp - rm) / (2 * h), rd, 1e-6 * (1 + std::abs(rd))) << c.type() << " t=" << t;
    EXPECT_NEAR((rdp - rdm) / (2 * h), rdd, 1e-5 * (1 + std::abs(rdd))) << c.type() << " t=" << t;
  }
}

double value(const ReferenceChannel& c, double t) {
  double r, rd, rdd;
  c.sample(t, r, rd, rdd);
  return r;
}

}  // namespace

TEST(References, SineAndSumOfSinesDerivativesMatchFiniteDifferences) {
  SineReference::Params sp;
  sp.amplitude = 0.25;
  sp.frequency = 0.2;
  sp.phase = 0.3;
  sp.offset = 0.1;
  expectDerivativesMatch(SineReference(sp), 0.0, 10.0);
  // Noguchi Figs. 15-16: r = sin(2 pi t/3) + sin(2 pi t/4) + sin(2 pi t/5).
  MultisineReference::Params p;
  p.components = {{1.0, 1.0 / 3, 0.0}, {1.0, 0.25, 0.0}, {1.0, 0.2, 0.0}};
  const MultisineReference s(p);
  expectDerivativesMatch(s, 0.0, 10.0);
  const double t = 1.7;
  EXPECT_NEAR(value(s, t), std::sin(2 * M_PI * t / 3) + std::sin(2 * M_PI * t / 4) + std::sin(2 * M_PI * t / 5), 1e-14);
  double r, rd, rdd;
  s.peaks(r, rd, rdd);
  EXPECT_DOUBLE_EQ(r, 3.0);
  EXPECT_NEAR(rd, 2 * M_PI * (1.0 / 3 + 0.25 + 0.2), 1e-12);
  p.components.clear();
  EXPECT_THROW(MultisineReference{p}, Error);
  p.components = {{1.0, -1.0, 0.0}};
  EXPECT_THROW(MultisineReference{p}, Error);
}

TEST(References, StepValuesAndPeaks) {
  StepReference::Params p;
  p.amplitude = 2.0;
  p.time = 1.5;
  p.offset = -0.5;
  const StepReference s(p);
  double r, rd, rdd;
  s.sample(1.4999, r, rd, rdd);
  EXPECT_DOUBLE_EQ(r, -0.5);
  s.sample(1.5, r, rd, rdd);
  EXPECT_DOUBLE_EQ(r, 1.5);
  EXPECT_DOUBLE_EQ(rd, 0.0);
  EXPECT_DOUBLE_EQ(rdd, 0.0);
  s.peaks(r, rd, rdd);
  EXPECT_DOUBLE_EQ(r, 1.5);
  p.time = -1.0;
  EXPECT_THROW(StepReference{p}, Error);
  p.time = 0.0;
  p.amplitude = INFINITY;
  EXPECT_THROW(StepReference{p}, Error);
}

// The square wave (core/laws/fel_references.hpp): +amplitude for the first `duty` of each
// period from t = delay, -amplitude for the rest.
TEST(References, SquareWaveDefinition) {
  SquareReference::Params p;
  p.amplitude = 0.5;
  p.period = 2.0;
  const SquareReference sq(p);
  // Duty 0.5: amplitude sign(sin(2 pi t/T)).
  for (double t = 0.01; t < 6.0; t += 0.0731) {
    const double s = std::sin(2 * M_PI * t / 2.0);
    if (std::abs(s) < 1e-6) continue;
    EXPECT_DOUBLE_EQ(value(sq, t), s > 0 ? 0.5 : -0.5) << t;
  }
  EXPECT_DOUBLE_EQ(value(sq, 0.0), 0.5);  // starts high
  // Duty 0.25, delay 0.5 s, offset 1: the mean over a period is offset + amplitude (2 duty - 1).
  p.duty = 0.25;
  p.delay = 0.5;
  p.offset = 1.0;
  const SquareReference q(p);
  double mean = 0.0;
  const int n = 20000;
  for (int k = 0; k < n; ++k) mean += value(q, 2.0 * k / n) / n;
  EXPECT_NEAR(mean, 1.0 + 0.5 * (2 * 0.25 - 1), 1e-3);
  EXPECT_DOUBLE_EQ(value(q, 0.4), 0.5);  // before the delayed high phase: low
  EXPECT_DOUBLE_EQ(value(q, 0.6), 1.5);
  double r, rd, rdd;
  q.sample(0.6, r, rd, rdd);
  EXPECT_DOUBLE_EQ(rd, 0.0);
  EXPECT_DOUBLE_EQ(rdd, 0.0);
  q.peaks(r, rd, rdd);
  EXPECT_DOUBLE_EQ(r, 1.5);
  p.duty = 1.0;
  EXPECT_THROW(SquareReference{p}, Error);
  p.duty = 0.5;
  p.period = 0.0;
  EXPECT_THROW(SquareReference{p}, Error);
}

// Textbook Sec. 7.2.3, eq. (7.19): p = 3, q = 1, seed 1,0,0 gives 1001110 1001110 ...
TEST(MSequence_Textbook_7_2_3, BookExampleP3Q1) {
  const auto b = MSequenceReference::generate(3, 1, 0b100, 14);
  const std::vector<std::uint8_t> expected{1, 0, 0, 1, 1, 1, 0, 1, 0, 0, 1, 1, 1, 0};
  EXPECT_EQ(b, expected);
}

// Every default (p, q) (our tap table; the book has only p = 3) gives the full period 2^p - 1 of
// textbook Sec. 7.2.3, 2^(p-1) ones (balance), longest run p, and (p = 7) the two-valued
// periodic autocorrelation N / -1 of the +/-1 sequence.
TEST(MSequence_Textbook_7_2_3, PeriodBalanceRunsAndAutocorrelation) {
  for (int p : {2, 3, 4, 5, 6, 7, 9, 10, 11, 15}) {
    MSequenceReference::Params mp;
    mp.bits = p;
    mp.taps = MSequenceReference::defaultTaps(p);
    mp.hold = 0.01;
    const MSequenceReference m(mp);
    const std::size_t N = (std::size_t{1} << p) - 1;
    ASSERT_EQ(m.period(), N) << "p=" << p;
    const auto& b = m.bits();
    const std::size_t ones = std::accumulate(b.begin(), b.end(), std::size_t{0});
    EXPECT_EQ(ones, std::size_t{1} << (p - 1)) << "p=" << p;
    // Longest run (cyclic) = p (the ones), every window of p bits is distinct and nonzero.
    std::size_t longest = 0, run = 0;
    for (std::size_t j = 0; j < 2 * N; ++j) {
      run = (j > 0 && b[j % N] == b[(j - 1) % N]) ? run + 1 : 1;
      longest = std::max(longest, run);
    }
    EXPECT_EQ(longest, static_cast<std::size_t>(p)) << "p=" << p;
    // Generated beyond a period, the sequence repeats exactly.
    const auto twice = MSequenceReference::generate(p, mp.taps, 1u << (p - 1), 2 * N);
    for (std::size_t j = 0; j < N; ++j) ASSERT_EQ(twice[j], twice[j + N]);
    if (p == 7) {
      for (std::size_t lag = 0; lag < N; ++lag) {
        long acc = 0;
        for (std::size_t j = 0; j < N; ++j) acc += (b[j] ? 1 : -1) * (b[(j + lag) % N] ? 1 : -1);
        EXPECT_EQ(acc, lag == 0 ? static_cast<long>(N) : -1L) << "lag=" << lag;
      }
    }
  }
}

TEST(MSequence_Textbook_7_2_3, HoldMappingAndPreconditions) {
  MSequenceReference::Params mp;
  mp.bits = 5;
  mp.taps = 2;
  mp.hold = 0.05;
  mp.amplitude = 0.3;
  mp.offset = 1.0;
  mp.seed = 0b10110;
  const MSequenceReference m(mp);
  const auto expected = MSequenceReference::generate(5, 2, 0b10110, 70);
  for (std::size_t j = 0; j < 70; ++j) {
    // Sample in the middle and exactly at the start of bit j (t = j hold).
    for (double t : {(j + 0.5) * 0.05, j * 0.05}) {
      double r, rd, rdd;
      m.sample(t, r, rd, rdd);
      EXPECT_DOUBLE_EQ(r, expected[j] ? 1.3 : 0.7) << "j=" << j << " t=" << t;
      EXPECT_DOUBLE_EQ(rd, 0.0);
      EXPECT_DOUBLE_EQ(rdd, 0.0);
    }
  }
  double r, rd, rdd;
  m.peaks(r, rd, rdd);
  EXPECT_DOUBLE_EQ(r, 1.3);
  // x^4 + x^2 + 1 = (x^2 + x + 1)^2 is not primitive: rejected, naming the taps.
  MSequenceReference::Params bad;
  bad.bits = 4;
  bad.taps = 2;
  try {
    MSequenceReference m2(bad);
    FAIL() << "expected an Error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("reference.taps"), std::string::npos) << e.what();
  }
  bad = MSequenceReference::Params{};
  bad.bits = 1;
  EXPECT_THROW(MSequenceReference{bad}, Error);
  bad.bits = 25;
  EXPECT_THROW(MSequenceReference{bad}, Error);
  bad = MSequenceReference::Params{};
  bad.taps = 7;
  EXPECT_THROW(MSequenceReference{bad}, Error);
  bad = MSequenceReference::Params{};
  bad.hold = 0.0;
  EXPECT_THROW(MSequenceReference{bad}, Error);
  bad = MSequenceReference::Params{};
  bad.seed = 128;  // >= 2^7
  EXPECT_THROW(MSequenceReference{bad}, Error);
  EXPECT_THROW(MSequenceReference::defaultTaps(8), Error);
}
