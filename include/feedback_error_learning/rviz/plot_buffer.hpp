// SPDX-License-Identifier: BSD-3-Clause
/// @file plot_buffer.hpp
/// The data of one curve of the rviz plot display (fel_rviz/Plot): (t, value) samples over a
/// sliding window of sim time, thinned on the way in so that a 1 kHz loop topic keeps at most
/// about `max_points` samples per window (the first sample of each bin of window / max_points
/// seconds is kept). No Qt, no ROS: unit-tested.
#pragma once

#include <cstddef>
#include <deque>
#include <utility>

namespace fel {
namespace rviz_plugin {

class PlotSeries {
 public:
  /// @throws std::invalid_argument unless window > 0 and max_points >= 2.
  explicit PlotSeries(double window = 10.0, std::size_t max_points = 500);
  void setWindow(double window);
  void setMaxPoints(std::size_t max_points);
  double window() const { return window_; }
  std::size_t maxPoints() const { return max_points_; }

  /// Adds the sample (t, v); returns true when it is kept (not thinned out). A time before the
  /// latest kept one (a new run on the same topic) starts the series afresh. Samples older than
  /// the window (t_latest - window) are dropped.
  bool add(double t, double v);
  void clear();
  const std::deque<std::pair<double, double>>& points() const { return points_; }
  bool empty() const { return points_.empty(); }
  /// The time of the latest kept sample (0 when empty).
  double latest() const { return points_.empty() ? 0.0 : points_.back().first; }
  /// The smallest and largest kept value; false when empty.
  bool range(double& lo, double& hi) const;

 private:
  double window_;
  std::size_t max_points_;
  std::deque<std::pair<double, double>> points_;
};

}  // namespace rviz_plugin
}  // namespace fel
