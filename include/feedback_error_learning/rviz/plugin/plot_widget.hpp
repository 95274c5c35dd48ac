// SPDX-License-Identifier: BSD-3-Clause
/// @file plot_widget.hpp
/// The Qt widget of the plot display: curves over a sliding window of sim time, a legend with
/// each curve's latest value, autoscaled y.
#pragma once

#include <QColor>
#include <QString>
#include <QWidget>

#include <vector>

#include "feedback_error_learning/rviz/plot_buffer.hpp"

namespace fel {
namespace rviz_plugin {

class PlotWidget : public QWidget {
  Q_OBJECT
 public:
  struct Curve {
    QString label;
    QColor color;
    const PlotSeries* series = nullptr;
  };
  explicit PlotWidget(QWidget* parent = nullptr);
  void setCurves(std::vector<Curve> curves);
  void setWindow(double seconds) { window_ = seconds; }
  QSize sizeHint() const override { return QSize(420, 220); }

 protected:
  void paintEvent(QPaintEvent*) override;

 private:
  std::vector<Curve> curves_;
  double window_ = 10.0;
};

}  // namespace rviz_plugin
}  // namespace fel
