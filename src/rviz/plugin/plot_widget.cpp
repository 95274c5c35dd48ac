// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/plugin/plot_widget.hpp"

#include <QPainter>
#include <QPainterPath>

#include <algorithm>
#include <cmath>

namespace fel {
namespace rviz_plugin {

PlotWidget::PlotWidget(QWidget* parent) : QWidget(parent) {
  setMinimumSize(240, 140);
  setAutoFillBackground(true);
  QPalette p = palette();
  p.setColor(QPalette::Window, QColor(28, 30, 34));
  setPalette(p);
}

void PlotWidget::setCurves(std::vector<Curve> curves) {
  curves_ = std::move(curves);
  update();
}

void PlotWidget::paintEvent(QPaintEvent*) {
  QPainter g(this);
  g.setRenderHint(QPainter::Antialiasing, true);
  const QRectF area(52, 8, std::max(10, width() - 60), std::max(10, height() - 30 - 14 * static_cast<int>(curves_.size())));
  double t1 = 0.0, lo = 0.0, hi = 0.0;
  bool any = false;
  for (const auto& c : curves_) {
    if (!c.series || c.series->empty()) continue;
    double a, b;
    if (!c.series->range(a, b)) continue;
    t1 = any ? std::max(t1, c.series->latest()) : c.series->latest();
    lo = any ? std::min(lo, a) : a;
    hi = any ? std::max(hi, b) : b;
    any = true;
  }
  if (hi - lo < 1e-12) {
    const double m = any ? std::max(1e-9, std::abs(hi) * 0.1) : 1.0;
    lo -= m;
    hi += m;
  }
  const double pad = 0.05 * (hi - lo);
  lo -= pad;
  hi += pad;
  const double t0 = t1 - window_;
  auto X = [&](double t) { return area.left() + (t - t0) / window_ * area.width(); };
  auto Y = [&](double v) { return area.bottom() - (v - lo) / (hi - lo) * area.height(); };
  g.setPen(QColor(90, 90, 100));
  g.drawRect(area);
  g.setPen(QColor(200, 200, 200));
  QFont f = g.font();
  f.setPointSizeF(8.0);
  g.setFont(f);
  g.drawText(QPointF(2, area.top() + 10), QString::number(hi, 'g', 3));
  g.drawText(QPointF(2, area.bottom()), QString::number(lo, 'g', 3));
  g.drawText(QPointF(area.left(), area.bottom() + 12), QString("t = %1 s").arg(t0, 0, 'f', 1));
  g.drawText(QPointF(area.right() - 60, area.bottom() + 12), QString("%1 s").arg(t1, 0, 'f', 1));
  if (lo < 0.0 && hi > 0.0) {
    g.setPen(QPen(QColor(90, 90, 100), 1, Qt::DashLine));
    g.drawLine(QPointF(area.left(), Y(0.0)), QPointF(area.right(), Y(0.0)));
  }
  int row = 0;
  for (const auto& c : curves_) {
    g.setPen(QPen(c.color, 1.5));
    if (c.series && c.series->points().size() >= 2) {
      QPainterPath path;
      bool first = true;
      for (const auto& p : c.series->points()) {
        if (!std::isfinite(p.second)) continue;
        const QPointF q(X(p.first), Y(p.second));
        if (first) path.moveTo(q);
        else path.lineTo(q);
        first = false;
      }
      g.drawPath(path);
    }
    const QString last = (c.series && !c.series->empty()) ? QString::number(c.series->points().back().second, 'g', 4) : "-";
    g.drawText(QPointF(area.left(), area.bottom() + 26 + 14 * row++), c.label + " = " + last);
  }
}

}  // namespace rviz_plugin
}  // namespace fel
