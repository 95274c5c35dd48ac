// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/ros/step_times.hpp"

#include <cstdio>

namespace fel {
namespace graph {

std::string describeMicros(const LatencyStats& s) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "p50 %.1f us, p99 %.1f us, max %.1f us, mean %.1f us, n %llu", 1e6 * s.quantile(0.5),
                1e6 * s.quantile(0.99), 1e6 * s.max(), 1e6 * s.mean(), static_cast<unsigned long long>(s.count()));
  return buf;
}

}  // namespace graph
}  // namespace fel
