// SPDX-License-Identifier: BSD-3-Clause
/// @file latency_stats.hpp
/// Latency statistics of a realtime loop without allocation per sample: a fixed histogram of
/// logarithmic bins (20 per decade from 1 us to 10 s), the exact maximum, the mean and the count.
/// Quantiles are read from the histogram: the upper edge of the bin holding the q-th sample, so
/// a reported p99 is never below the true one and at most 12.2 % (one bin) above it.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

namespace fel {

class LatencyStats {
 public:
  static constexpr int kBinsPerDecade = 20;
  static constexpr double kLow = 1e-6;   ///< [s] lower edge of the first bin; smaller samples count in bin 0
  static constexpr int kDecades = 7;     ///< 1 us ... 10 s; larger samples count in the last bin
  static constexpr int kBins = kBinsPerDecade * kDecades;

  /// Records one latency [s]; negative samples (a clock that woke early) count as 0.
  void record(double seconds);
  std::uint64_t count() const { return n_; }
  double max() const { return max_; }
  double mean() const { return n_ ? sum_ / static_cast<double>(n_) : 0.0; }
  /// The q-quantile (0 < q <= 1) as the upper edge of its bin [s]; the exact maximum for the
  /// sample that is the largest; 0 without samples.
  double quantile(double q) const;
  /// Number of samples above `seconds` (exact at bin edges, otherwise the bins above it).
  std::uint64_t countAbove(double seconds) const;
  void reset() { *this = LatencyStats(); }
  /// Upper edge of bin i [s].
  static double upperEdge(int i);
  static int binOf(double seconds);

 private:
  std::array<std::uint64_t, kBins> bins_{};
  std::uint64_t n_ = 0;
  double sum_ = 0.0, max_ = 0.0;
};

}  // namespace fel
