// SPDX-License-Identifier: BSD-3-Clause
/// @file dock_placement.hpp
/// Where the plugin's panels go in rviz's window when the configuration does not say (an rviz
/// configuration without a saved "QMainWindow State" puts every dock on the left, which leaves
/// the 3-D view no room): the plots below the 3-D view, side by side, the control panel on the
/// right. A dock the user moved away from the left (or a restored layout) stays where it is.
#pragma once

#include <Qt>

class QWidget;

namespace fel {
namespace rviz_plugin {

/// Moves the dock widget that holds `inner` from the left dock area to `area` (splitting the
/// area along `orientation` with the docks already there) and gives it `size` pixels across the
/// area (height for top/bottom, width for left/right). Runs once the event loop is back (after
/// rviz has loaded the configuration).
void placeDockLater(QWidget* inner, Qt::DockWidgetArea area, Qt::Orientation orientation, int size);

}  // namespace rviz_plugin
}  // namespace fel
