// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <new>

#if defined(__linux__)
#include <sys/mman.h>
#endif

namespace fel {

namespace {
constexpr std::size_t kHugePage = std::size_t{2} << 20;
constexpr std::size_t kHugeFrom = std::size_t{1} << 20;  // bytes: at most half a huge page wasted
}  // namespace

void* historyAllocate(std::size_t bytes) {
  if (bytes < kHugeFrom) return ::operator new(bytes);
  const std::size_t rounded = (bytes + kHugePage - 1) / kHugePage * kHugePage;
  void* p = nullptr;
  if (posix_memalign(&p, kHugePage, rounded) != 0) throw std::bad_alloc();
#if defined(__linux__) && defined(MADV_HUGEPAGE)
  madvise(p, rounded, MADV_HUGEPAGE);  // advice only: a refusal leaves ordinary pages
#endif
  return p;
}

void historyDeallocate(void* p, std::size_t bytes) noexcept {
  if (bytes < kHugeFrom) ::operator delete(p);
  else std::free(p);
}

void MetricSpec::validate() const {
  require(!name.empty(), "simulation.metrics: every metric needs a name");
  require(from >= 0.0, "simulation.metrics." + name + ".from: must be >= 0");
  require(to < 0.0 || to > from, "simulation.metrics." + name + ".to: must be > from");
  require(channel >= -1, "simulation.metrics." + name + ".channel: must be >= 0 (or -1 for the norm)");
  require(std::isfinite(scale), "simulation.metrics." + name + ".scale: must be finite");
  require((kind != Kind::kSettlingTime && kind != Kind::kSteadyStateMaxAbs) || band > 0.0,
          "simulation.metrics." + name + ".band: a settling-time metric needs band > 0");
}

MetricSpec::Kind MetricSpec::parseKind(const std::string& s) {
  if (s == "l2") return Kind::kL2;
  if (s == "rms") return Kind::kRms;
  if (s == "max_abs") return Kind::kMaxAbs;
  if (s == "settling_time") return Kind::kSettlingTime;
  if (s == "final_value") return Kind::kFinalValue;
  if (s == "steady_state_max_abs") return Kind::kSteadyStateMaxAbs;
  if (s == "peak") return Kind::kPeak;
  throw Error("unknown metric kind '" + s +
              "' (expected l2, rms, max_abs, settling_time, final_value, steady_state_max_abs, peak)");
}

std::string MetricSpec::kindName(Kind k) {
  switch (k) {
    case Kind::kL2: return "l2";
    case Kind::kRms: return "rms";
    case Kind::kMaxAbs: return "max_abs";
    case Kind::kSettlingTime: return "settling_time";
    case Kind::kFinalValue: return "final_value";
    case Kind::kSteadyStateMaxAbs: return "steady_state_max_abs";
    case Kind::kPeak: return "peak";
  }
  return "?";
}

SignalHistory::SignalHistory(int channels, double Ts, size_t reserve, Samples kind)
    : m_(channels), Ts_(Ts), kind_(kind) {
  // Sized, not only reserved: push() writes into it (the allocator leaves new entries
  // uninitialised, so pages are touched only as samples arrive); entries from n_ * m_ on are
  // not samples.
  data_.resize((reserve + (kind == Samples::kPoints ? 1 : 0)) * static_cast<size_t>(std::max(channels, 0)));
  single_capacity_ = m_ == 1 ? data_.size() : 0;
}

void SignalHistory::grow(size_t entries) {
  data_.resize(std::max(entries, 2 * data_.size()));
  single_capacity_ = m_ == 1 ? data_.size() : 0;
}

namespace metrics_detail {
void windowIndices(double from, double to, double Ts, bool points, size_t& k0, size_t& end) {
  // Sample k covers [k Ts, (k+1) Ts); a small epsilon makes window edges exact multiples of Ts.
  // Point samples: k Ts in [from, to], i.e. [k0, k1) with k1 = floor(to / Ts) + 1.
  k0 = static_cast<size_t>(std::max(0.0, std::ceil(from / Ts - 1e-9)));
  const double e = points ? std::floor(to / Ts + 1e-9) + 1.0 : std::ceil(to / Ts - 1e-9);
  end = to < 0 ? std::numeric_limits<size_t>::max() : static_cast<size_t>(std::max(0.0, e));
}

}  // namespace metrics_detail

double SignalHistory::magnitude(size_t k, int channel) const {
  return metrics_detail::magnitude(&data_[k * static_cast<size_t>(m_)], m_, channel);
}

void SignalHistory::window(double from, double to, size_t& k0, size_t& k1) const {
  size_t end;
  metrics_detail::windowIndices(from, to, Ts_, kind_ == Samples::kPoints, k0, end);
  k1 = std::min(n_, end);
  if (k0 > k1) k0 = k1;
}

size_t SignalHistory::samplesIn(double from, double to) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  return k1 - k0;
}

double SignalHistory::l2(double from, double to, int channel) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  if (kind_ == Samples::kPoints) {
    // Trapezoidal rule over the samples in [from, to] (the window's ends on the grid).
    if (k1 < k0 + 2) return 0.0;
    double s = 0.0;
    for (size_t k = k0; k < k1; ++k) {
      const double v = magnitude(k, channel);
      s += (k == k0 || k + 1 == k1 ? 0.5 : 1.0) * v * v;
    }
    return std::sqrt(s * Ts_);
  }
  double s = 0.0;
  for (size_t k = k0; k < k1; ++k) {
    const double v = magnitude(k, channel);
    s += v * v;
  }
  return std::sqrt(s * Ts_);
}

double SignalHistory::rms(double from, double to, int channel) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  if (k1 == k0) return 0.0;
  const double l = l2(from, to, channel);
  if (kind_ == Samples::kPoints) return k1 < k0 + 2 ? magnitude(k0, channel) : l / std::sqrt(static_cast<double>(k1 - k0 - 1) * Ts_);
  return l / std::sqrt(static_cast<double>(k1 - k0) * Ts_);
}

double SignalHistory::maxAbs(double from, double to, int channel) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  double m = 0.0;
  for (size_t k = k0; k < k1; ++k) {
    const double v = magnitude(k, channel);
    if (!(v <= m)) m = v;  // NaN propagates
  }
  return m;
}

double SignalHistory::settlingTime(double from, double to, double band, int channel) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  if (k1 == k0) return 0.0;
  for (size_t k = k1; k-- > k0;) {
    if (!(magnitude(k, channel) <= band)) {
      if (k + 1 == k1) return static_cast<double>(k1 - k0) * Ts_;  // not settled in the window
      return static_cast<double>(k + 1 - k0) * Ts_;
    }
  }
  return 0.0;
}

double SignalHistory::steadyStateMaxAbs(double from, double to, double band, int channel) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  if (k1 == k0) return 0.0;
  const double ts = settlingTime(from, to, band, channel);
  const double len = static_cast<double>(k1 - k0) * Ts_;
  // Settled: the max after the last exit from the band; never settled: the second half.
  const double start = ts < len ? from + ts : from + 0.5 * len;
  return maxAbs(start, to, channel);
}

double SignalHistory::peak(double from, double to, int channel) const {
  size_t k0, k1;
  window(from, to, k0, k1);
  double best = 0.0, val = 0.0;
  for (size_t k = k0; k < k1; ++k) {
    const double v = magnitude(k, channel);
    if (!(v <= best)) {
      best = v;
      val = channel >= 0 ? at(k, channel) : v;
    }
  }
  return val;
}

double SignalHistory::evaluate(const MetricSpec& s, double horizon) const {
  const double to = s.to < 0 ? horizon : s.to;
  switch (s.kind) {
    case MetricSpec::Kind::kL2: return s.scale * l2(s.from, to, s.channel);
    case MetricSpec::Kind::kRms: return s.scale * rms(s.from, to, s.channel);
    case MetricSpec::Kind::kMaxAbs: return s.scale * maxAbs(s.from, to, s.channel);
    case MetricSpec::Kind::kSettlingTime: return settlingTime(s.from, to, s.band, s.channel);
    case MetricSpec::Kind::kFinalValue: {
      size_t k0, k1;
      window(s.from, to, k0, k1);
      if (k1 == 0) return 0.0;
      return s.scale * (s.channel >= 0 ? at(k1 - 1, s.channel) : magnitude(k1 - 1, -1));
    }
    case MetricSpec::Kind::kSteadyStateMaxAbs:
      return s.scale * steadyStateMaxAbs(s.from, to, s.band, s.channel);
    case MetricSpec::Kind::kPeak: return s.scale * peak(s.from, to, s.channel);
  }
  return 0.0;
}

double runMetric(const SignalHistory& h, const MetricSpec& s, double horizon, bool diverged,
                 std::string& note) {
  note.clear();
  if (diverged) return std::numeric_limits<double>::infinity();
  const double to = s.to < 0 ? horizon : s.to;
  if (h.samplesIn(s.from, to) == 0) {
    char buf[160];
    std::snprintf(buf, sizeof buf, "absent: the window [%g, %g) s holds no sample of the run [0, %g) s",
                  s.from, to, static_cast<double>(h.size()) * h.Ts());
    note = buf;
    return std::numeric_limits<double>::quiet_NaN();
  }
  return h.evaluate(s, horizon);
}

}  // namespace fel
