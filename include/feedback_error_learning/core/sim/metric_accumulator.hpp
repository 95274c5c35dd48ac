// SPDX-License-Identifier: BSD-3-Clause
/// @file metric_accumulator.hpp
/// Streaming error metrics: the value SignalHistory::evaluate() gives, computed sample by sample
/// without keeping the per-step history (constant memory, see MetricAccumulator).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "feedback_error_learning/core/sim/metrics.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {

struct StepSignals;

/// One MetricSpec evaluated as the samples arrive. The window [from, to) ('to < 0': the horizon)
/// is fixed at construction; the run may end anywhere (before, inside or after the window).
/// value() equals SignalHistory::evaluate(spec, horizon) over the same samples bit for bit: the
/// same samples are selected (metrics_detail::windowIndices), the sums are formed in the same
/// order and the maxima by the same comparisons (so a NaN sample behaves as in the batch code).
///
/// Memory is constant except for kSteadyStateMaxAbs, which keeps the maxima of the window's
/// second half in a monotone queue (the run's end, hence that half, is not known in advance):
/// one entry per sample that is larger than every later one and outside the band, i.e. it grows
/// only while the signal stays outside the band and keeps decreasing. The queue's 1024 entries
/// (16 KiB) are reserved at construction; a push allocates only when they are all in use.
class MetricAccumulator {
 public:
  MetricAccumulator(const MetricSpec& spec, int channels, double Ts, double horizon,
                    SignalHistory::Samples kind = SignalHistory::Samples::kHeld);
  /// One sample (channels beyond v.size() are 0, as SignalHistory::push).
  void push(const Vec& v) {
    if (v.size() >= m_) push(v.data());
    else pushShort(v);
  }
  /// `channels` values. Held samples of l2, rms and max_abs (the default metrics) take an
  /// inline path: the same operations as the general one (pushGeneral).
  void push(const double* v) {
    if (simple_ == Simple::kNo) {
      pushGeneral(v);
      return;
    }
    const size_t k = n_++;
    if (k - k0_ >= span_) return;  // outside [k0_, end_) (k < k0_ wraps around)
    addMagnitude(magnitudeAt(v));
  }
  /// True when push() takes the inline path (held l2, rms, max_abs): then push(v) is
  /// pushMagnitude(magnitudeOf(v)), which lets accumulators of the same signal and channel
  /// share one magnitude (MetricSet::push).
  bool simple() const { return simple_ != Simple::kNo; }
  double magnitudeOf(const double* v) const { return magnitudeAt(v); }
  /// push() of a sample of magnitude `mag`. @pre simple()
  void pushMagnitude(double mag) {
    const size_t k = n_++;
    if (k - k0_ >= span_) return;
    addMagnitude(mag);
  }
  size_t size() const { return n_; }
  int channels() const { return m_; }
  double Ts() const { return Ts_; }
  double windowEnd() const { return to_; }  ///< the window's end [s] (the horizon if spec.to < 0)
  const MetricSpec& spec() const { return spec_; }
  /// Samples of the run inside the window (SignalHistory::samplesIn).
  size_t samplesInWindow() const;
  /// SignalHistory::evaluate(spec, horizon) of the samples pushed so far.
  double value() const;

 private:
  struct Entry {
    size_t k;
    double v;
  };
  void pushShort(const Vec& v);
  void addMagnitude(double mag) {
    if (simple_ == Simple::kSum) s_ += mag * mag;
    else if (!(mag <= max_)) max_ = mag;
  }
  void pushGeneral(const double* v);
  enum class Simple { kNo, kSum, kMax };  // held l2 / rms: kSum, held max_abs: kMax  // fewer entries than channels: the rest are 0
  double l2Unscaled() const;
  double magnitudeAt(const double* v) const { return metrics_detail::magnitude(v, m_, spec_.channel); }
  size_t startIndex(double start) const;  // first sample of the window [start, to)
  size_t halfStart(size_t k1) const;      // first sample of the window's second half
  void pushHalf(size_t k, double v);
  const Entry& half(size_t i) const { return half_[(half_head_ + i) & (half_.size() - 1)]; }

  MetricSpec spec_;
  int m_;
  double Ts_, to_;
  bool points_;
  Simple simple_ = Simple::kNo;
  size_t k0_ = 0, end_ = 0, n_ = 0;
  size_t span_ = 0;  // end_ - k0_, 0 for an empty window
  std::vector<double> buf_;
  // sums (kL2, kRms): s_ over the window (points: the end weighted 1), s_last_ the same with
  // the last sample weighted 1/2 (the trapezoidal sum if that sample is the window's last).
  double s_ = 0.0, s_last_ = 0.0, first_mag_ = 0.0;
  double max_ = 0.0;                       // kMaxAbs
  double best_ = 0.0, peak_ = 0.0;         // kPeak
  double final_ = 0.0;                     // kFinalValue
  bool any_out_ = false;                   // settling: a sample outside the band seen
  size_t last_out_ = 0;                    // its index (the last one)
  // kSteadyStateMaxAbs: the max from tail_start_ on (the batch's window after the settling
  // time, re-started at every sample outside the band), the last few magnitudes for that
  // restart, and the monotone queue of the second half.
  size_t tail_start_ = 0;
  double tail_max_ = 0.0;
  Entry ring_[4] = {};
  std::vector<Entry> half_;  // a ring (capacity a power of 2, reserved up front, doubled when full)
  size_t half_head_ = 0, half_size_ = 0;
  bool half_nan_ = false;
  size_t half_nan_k_ = 0;
};

/// A metric as a run reports it, from an accumulator (as runMetric over a SignalHistory).
double runMetric(const MetricAccumulator& a, bool diverged, std::string& note);

/// The metrics of a run (simulation.metrics) over the trace signals of each step; what the
/// engine and the ROS recorder both use, so that they report the same numbers.
class MetricSet {
 public:
  MetricSet() = default;
  /// `inputs` is the width of u_ff, u_fb and u, `outputs` that of the other signals.
  /// @throws Error naming the metric whose signal is not a trace signal.
  MetricSet(const std::vector<MetricSpec>& specs, int outputs, int inputs, double Ts, double horizon,
            SignalHistory::Samples kind = SignalHistory::Samples::kHeld);
  void push(const StepSignals& s);
  /// (name, runMetric) in the order of the specs; the notes of absent metrics by name.
  void report(bool diverged, std::vector<std::pair<std::string, double>>& metrics,
              std::map<std::string, std::string>& notes) const;
  size_t size() const { return acc_.size(); }
  const MetricAccumulator& at(size_t i) const { return acc_[i]; }

 private:
  std::vector<MetricAccumulator> acc_;
  std::vector<const Vec StepSignals::*> signal_;  ///< the field each accumulator reads
  /// Accumulator i takes the magnitude of accumulator i - 1 (both simple(), the same signal,
  /// channel and width: the same number).
  std::vector<char> share_prev_;
};

}  // namespace fel
