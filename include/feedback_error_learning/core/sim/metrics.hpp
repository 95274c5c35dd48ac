// SPDX-License-Identifier: BSD-3-Clause
/// @file metrics.hpp
/// Error metrics over a sampled signal history (the samples are held over Ts).
#pragma once

#include <cmath>
#include <cstddef>
#include <new>
#include <string>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

/// The allocator of the per-step histories. A long run's histories are tens of MB written
/// once, front to back, one step at a time: with 4 KiB pages every 512th value of a signal
/// takes a page fault (on a virtual machine a first touch of a page costs microseconds, more
/// than the rest of the step), so buffers of 1 MiB and more are 2 MiB aligned and advised as
/// transparent huge pages (Linux madvise; elsewhere, or when the kernel declines, ordinary
/// pages). Smaller buffers come from operator new.
void* historyAllocate(std::size_t bytes);
void historyDeallocate(void* p, std::size_t bytes) noexcept;
template <class T>
struct HistoryAllocator {
  using value_type = T;
  HistoryAllocator() = default;
  template <class U>
  HistoryAllocator(const HistoryAllocator<U>&) {}
  T* allocate(std::size_t n) {
    if (n > static_cast<std::size_t>(-1) / sizeof(T)) throw std::bad_alloc();
    return static_cast<T*>(historyAllocate(n * sizeof(T)));
  }
  void deallocate(T* p, std::size_t n) noexcept { historyDeallocate(p, n * sizeof(T)); }
  /// Construction as std::allocator's; without a value an entry is default-initialised (left
  /// unwritten), so a resize() would not touch the pages (push() uses push_back: a value).
  template <class U>
  void construct(U* p) noexcept {
    ::new (static_cast<void*>(p)) U;
  }
  template <class U, class... A>
  void construct(U* p, A&&... a) {
    ::new (static_cast<void*>(p)) U(static_cast<A&&>(a)...);
  }
  template <class U>
  bool operator==(const HistoryAllocator<U>&) const { return true; }
  template <class U>
  bool operator!=(const HistoryAllocator<U>&) const { return false; }
};

/// One metric request, e.g. {name: "l2", kind: kL2, signal: "e", channel: -1 (all)}.
struct MetricSpec {
  /// kSteadyStateMaxAbs: max |signal| after the settling time (band) in [from, to), or over
  /// the second half of the window if it never settles (Morita's "max steady-state error").
  /// kPeak: the signed sample of largest magnitude in [from, to) (Morita Tables 7.1/7.2).
  enum class Kind { kL2, kRms, kMaxAbs, kSettlingTime, kFinalValue, kSteadyStateMaxAbs, kPeak };
  std::string name;
  Kind kind = Kind::kL2;
  std::string signal = "e";  ///< a trace signal: e, u_fb, u_ff, u, y, w, r, fb_reference
  int channel = -1;          ///< -1: Euclidean norm over channels
  double from = 0.0;         ///< window start [s]
  double to = -1.0;          ///< window end [s]; < 0 means the horizon
  double band = 0.0;         ///< settling band (|signal| <= band), kSettlingTime / kSteadyStateMaxAbs
  double scale = 1.0;        ///< the result is multiplied by this (e.g. 180/pi for degrees; not for times)
  void validate() const;
  static Kind parseKind(const std::string& s);
  static std::string kindName(Kind k);
};

namespace metrics_detail {
/// The window [from, to) as sample indices, before clamping to the run: k0 (first sample) and
/// end (one past the last; SIZE_MAX when to < 0). The batch (SignalHistory) and the streaming
/// (MetricAccumulator) code share it so that both select the same samples.
void windowIndices(double from, double to, double Ts, bool points, size_t& k0, size_t& end);
/// |v| in the metric's sense over m values: |v[channel]| or the Euclidean norm (summed in order).
/// Inline: the metric streams call it every step.
inline double magnitude(const double* v, int m, int channel) {
  if (channel >= 0) return std::abs(v[channel]);
  double s = 0.0;
  for (int i = 0; i < m; ++i) s += v[i] * v[i];
  return std::sqrt(s);
}
}  // namespace metrics_detail

/// A per-step history of one vector signal.
///
/// What a sample stands for decides the integrals: a sampled run's signals are held over the
/// period (sample k covers [k Ts, (k+1) Ts): left sums), a continuous run's samples are point
/// values v(k Ts) of continuous signals, the end point included (the L2 and RMS integrals
/// by the trapezoidal rule over [from, to], samples k Ts in [from, to] for the others).
class SignalHistory {
 public:
  enum class Samples { kHeld, kPoints };
  SignalHistory() = default;
  SignalHistory(int channels, double Ts, size_t reserve = 0, Samples kind = Samples::kHeld);
  /// Appends one sample (missing trailing entries are 0). Inline, into storage sized ahead
  /// (the reserve of the constructor, doubled when full): a few stores per step.
  void push(const Vec& v) {
    if (n_ < single_capacity_ && v.size() >= 1) {  // one channel: one store
      data_[n_++] = v.data()[0];
      return;
    }
    const size_t m = static_cast<size_t>(m_), o = n_ * m;
    if (o + m > data_.size()) grow(o + m);
    double* d = data_.data() + o;
    const double* s = v.data();
    const Eigen::Index n = v.size();
    if (n >= m_) {
      for (size_t i = 0; i < m; ++i) d[i] = s[i];
    } else {
      for (size_t i = 0; i < m; ++i) d[i] = static_cast<Eigen::Index>(i) < n ? s[i] : 0.0;
    }
    ++n_;
  }
  size_t size() const { return n_; }
  int channels() const { return m_; }
  double Ts() const { return Ts_; }
  double at(size_t k, int ch) const { return data_[k * static_cast<size_t>(m_) + static_cast<size_t>(ch)]; }
  /// |v_k| in the metric's sense: |v_k[channel]| or the Euclidean norm over channels.
  double magnitude(size_t k, int channel) const;

  Samples samples() const { return kind_; }
  /// sqrt(sum |v_k|^2 Ts) over the window [from, to) (Noguchi's ||e||_{L2,[0,T]}); for point
  /// samples the trapezoidal rule over [from, to].
  double l2(double from, double to, int channel = -1) const;
  double rms(double from, double to, int channel = -1) const;
  double maxAbs(double from, double to, int channel = -1) const;
  /// Settling time measured from `from`: the time after `from` of the last sample in
  /// [from, to) outside the band, plus Ts; 0 if always inside; (to - from) if the last sample is
  /// outside (not settled within the window).
  double settlingTime(double from, double to, double band, int channel = -1) const;
  /// See MetricSpec::Kind::kSteadyStateMaxAbs.
  double steadyStateMaxAbs(double from, double to, double band, int channel = -1) const;
  /// Signed value of the sample with the largest |v| in [from, to) (channel >= 0, or the norm).
  double peak(double from, double to, int channel = -1) const;
  double evaluate(const MetricSpec& spec, double horizon) const;
  /// Number of samples in the window [from, to) (to < 0: to the end).
  size_t samplesIn(double from, double to) const;

 private:
  void window(double from, double to, size_t& k0, size_t& k1) const;
  void grow(size_t entries);  // data_ to at least `entries` (doubling)
  int m_ = 0;
  double Ts_ = 0.0;
  Samples kind_ = Samples::kHeld;
  size_t n_ = 0;
  std::vector<double, HistoryAllocator<double>> data_;
  size_t single_capacity_ = 0;  // data_.size() with one channel, else 0 (push's one-store test)
};

/// A metric as a run reports it (the engine and the ROS recorder alike): +inf when the run
/// diverged; NaN, "absent", with the reason in `note`, when its window holds no sample of the
/// run (e.g. the last 20 s of a 5-s run), so that an empty window is never mistaken for a
/// perfect 0; otherwise h.evaluate(spec, horizon) and an empty note.
double runMetric(const SignalHistory& h, const MetricSpec& spec, double horizon, bool diverged,
                 std::string& note);

}  // namespace fel
