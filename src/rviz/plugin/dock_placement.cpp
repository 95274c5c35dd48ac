// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/plugin/dock_placement.hpp"

#include <QDockWidget>
#include <QMainWindow>
#include <QPointer>
#include <QTimer>
#include <QWidget>

namespace fel {
namespace rviz_plugin {

void placeDockLater(QWidget* inner, Qt::DockWidgetArea area, Qt::Orientation orientation, int size) {
  QPointer<QWidget> w(inner);
  QTimer::singleShot(0, [w, area, orientation, size] {
    if (!w) return;
    QDockWidget* dock = nullptr;
    for (QWidget* p = w; p && !dock; p = p->parentWidget()) dock = qobject_cast<QDockWidget*>(p);
    if (!dock) return;
    auto* win = qobject_cast<QMainWindow*>(dock->parentWidget());
    if (!win || dock->isFloating() || win->dockWidgetArea(dock) != Qt::LeftDockWidgetArea) return;
    win->addDockWidget(area, dock, orientation);
    const Qt::Orientation across =
        (area == Qt::TopDockWidgetArea || area == Qt::BottomDockWidgetArea) ? Qt::Vertical : Qt::Horizontal;
    win->resizeDocks({dock}, {size}, across);
  });
}

}  // namespace rviz_plugin
}  // namespace fel
