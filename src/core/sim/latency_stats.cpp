// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/sim/latency_stats.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

double LatencyStats::upperEdge(int i) {
  return kLow * std::pow(10.0, static_cast<double>(i + 1) / kBinsPerDecade);
}

int LatencyStats::binOf(double s) {
  if (!(s > kLow)) return 0;  // also NaN
  const int i = static_cast<int>(std::floor(std::log10(s / kLow) * kBinsPerDecade));
  return std::clamp(i, 0, kBins - 1);
}

void LatencyStats::record(double s) {
  if (!(s > 0.0)) s = 0.0;
  ++bins_[static_cast<std::size_t>(binOf(s))];
  ++n_;
  sum_ += s;
  max_ = std::max(max_, s);
}

double LatencyStats::quantile(double q) const {
  if (n_ == 0) return 0.0;
  const double want = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(n_));
  const auto rank = static_cast<std::uint64_t>(std::max(want, 1.0));
  if (rank >= n_) return max_;
  std::uint64_t seen = 0;
  for (int i = 0; i < kBins; ++i) {
    seen += bins_[static_cast<std::size_t>(i)];
    if (seen >= rank) return std::min(upperEdge(i), max_);
  }
  return max_;
}

std::uint64_t LatencyStats::countAbove(double s) const {
  std::uint64_t c = 0;
  for (int i = binOf(s) + 1; i < kBins; ++i) c += bins_[static_cast<std::size_t>(i)];
  return c;
}

}  // namespace fel
