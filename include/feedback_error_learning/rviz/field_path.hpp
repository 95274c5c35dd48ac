// SPDX-License-Identifier: BSD-3-Clause
/// @file field_path.hpp
/// A plotted scalar named by its path, as rostopic echo, rqt_plot and PlotJuggler name it:
/// `<topic>/<field>[<index>]`, e.g. `feedback_controller/command/e[0]` (relative to the
/// experiment's namespace) or `/fel/compensator/status/epsilon_norm` (absolute). The fields
/// of the loop messages are listed in doc/ros_api.md. No Qt, no ROS: unit-tested.
#pragma once

#include <string>
#include <vector>

namespace fel {
namespace rviz_plugin {

struct FieldPath {
  std::string topic;  ///< e.g. "feedback_controller/command" (or "/fel/...")
  std::string field;  ///< e.g. "e"
  int index = -1;     ///< array index, -1 for a scalar field
  /// The topic resolved in namespace `ns` ("/fel"): absolute topics stay as they are.
  std::string resolvedTopic(const std::string& ns) const;
  /// "topic/field[index]"
  std::string text() const;
};

/// @throws std::invalid_argument naming what is wrong (no topic, empty field, bad index).
FieldPath parseFieldPath(const std::string& path);
/// A list of paths separated by commas, semicolons or white space.
std::vector<FieldPath> parseFieldPaths(const std::string& list);

}  // namespace rviz_plugin
}  // namespace fel
