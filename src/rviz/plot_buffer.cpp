// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/plot_buffer.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace fel {
namespace rviz_plugin {

PlotSeries::PlotSeries(double window, std::size_t max_points) : window_(1.0), max_points_(2) {
  setWindow(window);
  setMaxPoints(max_points);
}

void PlotSeries::setWindow(double window) {
  if (!(window > 0.0) || !std::isfinite(window)) throw std::invalid_argument("plot window: must be > 0 [s]");
  window_ = window;
  if (!points_.empty()) {
    const double t0 = points_.back().first - window_;
    while (!points_.empty() && points_.front().first < t0) points_.pop_front();
  }
}

void PlotSeries::setMaxPoints(std::size_t max_points) {
  if (max_points < 2) throw std::invalid_argument("plot points: must be >= 2");
  max_points_ = max_points;
}

bool PlotSeries::add(double t, double v) {
  if (!std::isfinite(t)) return false;
  if (!points_.empty() && t < points_.back().first) points_.clear();  // a new run
  // One sample per bin of window / max_points (the first that falls into it): no drift.
  const double spacing = window_ / static_cast<double>(max_points_);
  if (!points_.empty() && std::floor(t / spacing) == std::floor(points_.back().first / spacing)) return false;
  points_.emplace_back(t, v);
  const double t0 = t - window_;
  while (!points_.empty() && points_.front().first < t0) points_.pop_front();
  return true;
}

void PlotSeries::clear() { points_.clear(); }

bool PlotSeries::range(double& lo, double& hi) const {
  bool any = false;
  for (const auto& p : points_) {
    if (!std::isfinite(p.second)) continue;
    lo = any ? std::min(lo, p.second) : p.second;
    hi = any ? std::max(hi, p.second) : p.second;
    any = true;
  }
  return any;
}

}  // namespace rviz_plugin
}  // namespace fel
