// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/metric_accumulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {

namespace {
const char* const kSignals[] = {"r", "w", "fb_reference", "u_ff", "e", "u_fb", "u", "y"};
}  // namespace

MetricAccumulator::MetricAccumulator(const MetricSpec& spec, int channels, double Ts, double horizon,
                                     SignalHistory::Samples kind)
    : spec_(spec),
      m_(channels),
      Ts_(Ts),
      to_(spec.to < 0 ? horizon : spec.to),
      points_(kind == SignalHistory::Samples::kPoints),
      buf_(static_cast<size_t>(std::max(channels, 0)), 0.0) {
  require(spec.channel < channels, "simulation.metrics." + spec.name + ".channel: the signal '" + spec.signal +
                                       "' has " + std::to_string(channels) + " channels");
  metrics_detail::windowIndices(spec_.from, to_, Ts_, points_, k0_, end_);
  span_ = end_ > k0_ ? end_ - k0_ : 0;
  if (spec_.kind == MetricSpec::Kind::kSteadyStateMaxAbs) half_.resize(1024);  // no allocation per step
  tail_start_ = startIndex(spec_.from + 0.0);  // never outside the band: the whole window
  using K = MetricSpec::Kind;
  if (!points_ && (spec_.kind == K::kL2 || spec_.kind == K::kRms)) simple_ = Simple::kSum;
  if (!points_ && spec_.kind == K::kMaxAbs) simple_ = Simple::kMax;
}

size_t MetricAccumulator::startIndex(double start) const {
  size_t k0, end;
  metrics_detail::windowIndices(start, to_, Ts_, points_, k0, end);
  return k0;
}

size_t MetricAccumulator::halfStart(size_t k1) const {
  const double len = static_cast<double>(k1 - k0_) * Ts_;  // as SignalHistory::steadyStateMaxAbs
  return startIndex(spec_.from + 0.5 * len);
}

void MetricAccumulator::pushShort(const Vec& v) {
  for (int i = 0; i < m_; ++i) buf_[static_cast<size_t>(i)] = i < v.size() ? v(i) : 0.0;
  push(buf_.data());
}

void MetricAccumulator::pushHalf(size_t k, double v) {
  if (std::isnan(v)) {  // the batch max restarts after a NaN (its comparison is false)
    half_head_ = half_size_ = 0;
    half_nan_ = true;
    half_nan_k_ = k;
  } else {
    while (half_size_ > 0 && half(half_size_ - 1).v <= v) --half_size_;
    if (half_size_ == half_.size()) {  // full: double the ring, in order from its head
      std::vector<Entry> bigger(2 * half_.size());
      for (size_t i = 0; i < half_size_; ++i) bigger[i] = half(i);
      half_.swap(bigger);
      half_head_ = 0;
    }
    half_[(half_head_ + half_size_) & (half_.size() - 1)] = {k, v};
    ++half_size_;
  }
  const size_t s = halfStart(k + 1);  // the second half's start only moves forward
  while (half_size_ > 0 && half(0).k < s) {
    half_head_ = (half_head_ + 1) & (half_.size() - 1);
    --half_size_;
  }
}

void MetricAccumulator::pushGeneral(const double* v) {
  using K = MetricSpec::Kind;
  const size_t k = n_++;
  const int ch = spec_.channel;
  if (spec_.kind == K::kFinalValue) {  // the last sample before the window's end (from ignored)
    if (k < end_) final_ = ch >= 0 ? v[ch] : magnitudeAt(v);
    return;
  }
  const double mag = magnitudeAt(v);
  if (spec_.kind == K::kSteadyStateMaxAbs) ring_[k % 4] = {k, mag};
  if (k < k0_ || k >= end_) return;
  switch (spec_.kind) {
    case K::kL2:
    case K::kRms:
      if (!points_) {
        s_ += mag * mag;
      } else if (k == k0_) {
        first_mag_ = mag;
        s_ += 0.5 * mag * mag;
        s_last_ = s_;
      } else {  // the same products as the batch trapezoid, in the same order
        s_last_ = s_ + 0.5 * mag * mag;
        s_ += 1.0 * mag * mag;
      }
      break;
    case K::kMaxAbs:
      if (!(mag <= max_)) max_ = mag;
      break;
    case K::kSettlingTime:
      if (!(mag <= spec_.band)) {
        any_out_ = true;
        last_out_ = k;
      }
      break;
    case K::kPeak:
      if (!(mag <= best_)) {
        best_ = mag;
        peak_ = ch >= 0 ? v[ch] : mag;
      }
      break;
    case K::kSteadyStateMaxAbs:
      if (!(mag <= spec_.band)) {
        any_out_ = true;
        last_out_ = k;
        // Settled after this sample: the batch takes the max over [from + ts, to), ts = (k+1-k0) Ts.
        tail_start_ = startIndex(spec_.from + static_cast<double>(k + 1 - k0_) * Ts_);
        tail_max_ = 0.0;
        if (tail_start_ + 3 < k) throw Error("metrics: steady-state window starts before the last samples kept");
        for (size_t j = std::max(tail_start_, k >= 3 ? k - 3 : 0); j <= k; ++j) {
          const Entry& e = ring_[j % 4];
          if (!(e.v <= tail_max_)) tail_max_ = e.v;
        }
        // The second half's max matters only if the run ends outside the band; then that last
        // sample exceeds every sample inside it, so only the samples outside are queued.
        pushHalf(k, mag);
      } else if (k >= tail_start_) {
        if (!(mag <= tail_max_)) tail_max_ = mag;
      }
      break;
    case K::kFinalValue: break;
  }
}

size_t MetricAccumulator::samplesInWindow() const {
  const size_t k1 = std::min(n_, end_);
  return k1 - std::min(k0_, k1);
}

double MetricAccumulator::l2Unscaled() const {
  const size_t k1 = std::min(n_, end_), k0 = std::min(k0_, k1);
  if (points_) return k1 < k0 + 2 ? 0.0 : std::sqrt(s_last_ * Ts_);
  return std::sqrt(s_ * Ts_);
}

double MetricAccumulator::value() const {
  using K = MetricSpec::Kind;
  const size_t k1 = std::min(n_, end_), k0 = std::min(k0_, k1);
  const double sc = spec_.scale;
  switch (spec_.kind) {
    case K::kL2: return sc * l2Unscaled();
    case K::kRms: {
      if (k1 == k0) return sc * 0.0;
      const double l = l2Unscaled();
      if (points_)
        return sc * (k1 < k0 + 2 ? first_mag_ : l / std::sqrt(static_cast<double>(k1 - k0 - 1) * Ts_));
      return sc * (l / std::sqrt(static_cast<double>(k1 - k0) * Ts_));
    }
    case K::kMaxAbs: return sc * max_;
    case K::kSettlingTime:
      if (k1 == k0 || !any_out_) return 0.0;
      return static_cast<double>((last_out_ + 1 == k1 ? k1 : last_out_ + 1) - k0) * Ts_;
    case K::kFinalValue: return std::min(n_, end_) == 0 ? 0.0 : sc * final_;
    case K::kPeak: return sc * peak_;
    case K::kSteadyStateMaxAbs: {
      if (k1 == k0) return sc * 0.0;
      const double ts =
          !any_out_ ? 0.0 : static_cast<double>((last_out_ + 1 == k1 ? k1 : last_out_ + 1) - k0) * Ts_;
      const double len = static_cast<double>(k1 - k0) * Ts_;
      if (ts < len) return sc * tail_max_;
      const size_t s = halfStart(k1);  // never settled: the second half
      if (half_nan_ && half_nan_k_ >= s)
        return half_nan_k_ + 1 == k1 ? sc * std::numeric_limits<double>::quiet_NaN() : sc * half(0).v;
      for (size_t i = 0; i < half_size_; ++i)
        if (half(i).k >= s) return sc * half(i).v;
      return sc * 0.0;
    }
  }
  return 0.0;
}

double runMetric(const MetricAccumulator& a, bool diverged, std::string& note) {
  note.clear();
  if (diverged) return std::numeric_limits<double>::infinity();
  if (a.samplesInWindow() == 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "absent: the window [%g, %g) s holds no sample of the run [0, %g) s",
                  a.spec().from, a.windowEnd(), static_cast<double>(a.size()) * a.Ts());
    note = buf;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return a.value();
}

MetricSet::MetricSet(const std::vector<MetricSpec>& specs, int outputs, int inputs, double Ts, double horizon,
                     SignalHistory::Samples kind) {
  for (const auto& s : specs) {
    int idx = -1;
    for (int i = 0; i < 8; ++i)
      if (s.signal == kSignals[i]) idx = i;
    if (idx < 0) throw Error("simulation.metrics." + s.name + ".signal: no history for signal '" + s.signal + "'");
    const int width = (s.signal == "u_ff" || s.signal == "u_fb" || s.signal == "u") ? inputs : outputs;
    acc_.emplace_back(s, width, Ts, horizon, kind);
    static const Vec StepSignals::* const kField[] = {nullptr, &StepSignals::w, &StepSignals::fb_reference,
                                                       &StepSignals::u_ff, &StepSignals::e, &StepSignals::u_fb,
                                                       &StepSignals::u, &StepSignals::y};
    signal_.push_back(kField[idx]);  // r (index 0) is s.ref.r: null here
    const size_t i = acc_.size() - 1;
    share_prev_.push_back(i > 0 && acc_[i].simple() && acc_[i - 1].simple() && signal_[i] == signal_[i - 1] &&
                          acc_[i].spec().channel == acc_[i - 1].spec().channel &&
                          acc_[i].channels() == acc_[i - 1].channels());
  }
}

void MetricSet::push(const StepSignals& s) {
  MetricAccumulator* a = acc_.data();
  const Vec StepSignals::* const* f = signal_.data();
  const char* share = share_prev_.data();
  double mag = 0.0;  // the last simple accumulator's magnitude
  for (size_t i = 0, n = acc_.size(); i < n; ++i) {
    const Vec& v = f[i] ? s.*f[i] : s.ref.r;
    if (!a[i].simple() || v.size() < a[i].channels()) {
      a[i].push(v);
      continue;
    }
    // Magnitudes are pure functions of the sample: taken once for a group of accumulators
    // (the default l2, rms and max_abs of e), outside the windows too.
    if (!share[i]) mag = a[i].magnitudeOf(v.data());
    a[i].pushMagnitude(mag);
  }
}

void MetricSet::report(bool diverged, std::vector<std::pair<std::string, double>>& metrics,
                       std::map<std::string, std::string>& notes) const {
  for (const auto& a : acc_) {
    std::string note;
    metrics.emplace_back(a.spec().name, runMetric(a, diverged, note));
    if (!note.empty()) notes[a.spec().name] = note;
  }
}

}  // namespace fel
