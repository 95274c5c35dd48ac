// SPDX-License-Identifier: BSD-3-Clause
/// @file plot_display.hpp
/// rviz display `feedback_error_learning/Plot`: live curves of chosen numeric fields of the
/// loop topics over a sliding window of sim time, in a panel beside the 3-D view (the display's
/// associated widget). Properties: Namespace (the experiment's, e.g. /fel), Fields (paths as
/// rostopic names them, e.g. `feedback_controller/command/e[0], compensator/feedforward/u_ff[0]`;
/// doc/ros_api.md lists them), Window [s], Points (per window).
#pragma once

#include <ros/ros.h>
#include <rviz/display.h>

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/rviz/field_path.hpp"
#include "feedback_error_learning/rviz/plot_buffer.hpp"

namespace rviz {
class StringProperty;
class FloatProperty;
class IntProperty;
}  // namespace rviz

namespace fel {
namespace rviz_plugin {

class PlotWidget;

class PlotDisplay : public rviz::Display {
  Q_OBJECT
 public:
  PlotDisplay();
  ~PlotDisplay() override;

  /// One plotted field; `sample(msg)` fills the series from a message of its topic.
  struct Curve {
    FieldPath path;
    PlotSeries series;
  };

 protected:
  void onInitialize() override;
  void onEnable() override;
  void onDisable() override;
  void update(float wall_dt, float ros_dt) override;
  void reset() override;

 private Q_SLOTS:
  void subscribe();
  void updateWindow();

 private:
  void unsubscribe();
  rviz::StringProperty* ns_property_;
  rviz::StringProperty* fields_property_;
  rviz::FloatProperty* window_property_;
  rviz::IntProperty* points_property_;
  PlotWidget* widget_ = nullptr;
  std::vector<std::unique_ptr<Curve>> curves_;
  std::vector<ros::Subscriber> subs_;
  float since_paint_ = 0.0f;
};

}  // namespace rviz_plugin
}  // namespace fel
