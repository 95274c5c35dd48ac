// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/plugin/plot_display.hpp"

#include <pluginlib/class_list_macros.hpp>
#include <rviz/properties/float_property.h>
#include <rviz/properties/int_property.h>
#include <rviz/properties/string_property.h>

#include <map>
#include <stdexcept>

#include "feedback_error_learning/FeedbackCommand.h"
#include "feedback_error_learning/FeedforwardCommand.h"
#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/LoopStatus.h"
#include "feedback_error_learning/PlantOutput.h"
#include "feedback_error_learning/Reference.h"
#include "feedback_error_learning/rviz/plugin/dock_placement.hpp"
#include "feedback_error_learning/rviz/plugin/plot_widget.hpp"

namespace fel {
namespace rviz_plugin {

namespace msg = feedback_error_learning;

namespace {

// The numeric fields of the loop messages (doc/ros_api.md, "Plotting"): an array field takes
// an index, a scalar field none.
bool pick(const std::vector<double>& a, int i, double& v) {
  if (i < 0 || i >= static_cast<int>(a.size())) return false;
  v = a[static_cast<size_t>(i)];
  return true;
}
template <typename T>
bool scalar(T x, int i, double& v) {
  v = static_cast<double>(x);
  return i < 0;
}
#define FEL_ARRAY(name) if (f == #name) return pick(m.name, i, v);
#define FEL_SCALAR(name) if (f == #name) return scalar(m.name, i, v);

bool field(const msg::Reference& m, const std::string& f, int i, double& v) {
  FEL_SCALAR(step) FEL_ARRAY(r) FEL_ARRAY(r_dot) FEL_ARRAY(r_ddot) return false;
}
bool field(const msg::PlantOutput& m, const std::string& f, int i, double& v) {
  FEL_SCALAR(step) FEL_ARRAY(y) FEL_ARRAY(y_dot) FEL_ARRAY(x) return false;
}
bool field(const msg::FeedforwardCommand& m, const std::string& f, int i, double& v) {
  FEL_SCALAR(step) FEL_ARRAY(fb_reference) FEL_ARRAY(fb_reference_dot) FEL_ARRAY(u_ff) FEL_ARRAY(w) return false;
}
bool field(const msg::FeedbackCommand& m, const std::string& f, int i, double& v) {
  FEL_SCALAR(step) FEL_ARRAY(e) FEL_ARRAY(u_fb) FEL_ARRAY(u) FEL_ARRAY(y) FEL_SCALAR(ff_step) return false;
}
bool field(const msg::LearningStatus& m, const std::string& f, int i, double& v) {
  FEL_SCALAR(step) FEL_SCALAR(updates) FEL_ARRAY(theta) FEL_SCALAR(e_rms) FEL_SCALAR(u_fb_rms)
  FEL_SCALAR(epsilon_norm) FEL_SCALAR(theta_norm) FEL_ARRAY(gains) return false;
}
bool field(const msg::LoopStatus& m, const std::string& f, int i, double& v) {
  FEL_SCALAR(step) FEL_SCALAR(steps) FEL_SCALAR(wall_seconds) FEL_SCALAR(late_inputs) FEL_SCALAR(max_input_delay)
  return false;
}
#undef FEL_ARRAY
#undef FEL_SCALAR

template <typename M>
ros::Subscriber subscribeCurves(ros::NodeHandle& nh, const std::string& topic, std::vector<PlotDisplay::Curve*> curves) {
  return nh.subscribe<M>(topic, 200, [curves](const typename M::ConstPtr& m) {
    const double t = m->header.stamp.toSec();
    for (PlotDisplay::Curve* c : curves) {
      double v;
      if (field(*m, c->path.field, c->path.index, v)) c->series.add(t, v);
    }
  }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
}

std::string suffix(const std::string& topic) {
  const auto a = topic.find_last_of('/');
  if (a == std::string::npos || a == 0) return topic;
  const auto b = topic.find_last_of('/', a - 1);
  return topic.substr(b == std::string::npos ? 0 : b + 1);
}

const QColor kColors[] = {QColor(80, 160, 255), QColor(255, 120, 60), QColor(90, 210, 110), QColor(230, 200, 60),
                          QColor(200, 110, 230), QColor(120, 220, 220)};

}  // namespace

PlotDisplay::PlotDisplay() {
  ns_property_ = new rviz::StringProperty("Namespace", "/fel", "The experiment's namespace.", this, SLOT(subscribe()));
  fields_property_ = new rviz::StringProperty(
      "Fields", "feedback_controller/command/e[0], compensator/feedforward/u_ff[0], feedback_controller/command/u_fb[0]",
      "Numeric fields to plot, as <topic>/<field>[<index>] relative to the namespace (doc/ros_api.md).", this,
      SLOT(subscribe()));
  window_property_ = new rviz::FloatProperty("Window", 10.0, "Sliding window [s of sim time].", this, SLOT(updateWindow()));
  window_property_->setMin(0.01f);
  points_property_ = new rviz::IntProperty("Points", 500, "Samples kept per curve and window (thinning).", this,
                                           SLOT(updateWindow()));
  points_property_->setMin(2);
}

PlotDisplay::~PlotDisplay() { unsubscribe(); }

void PlotDisplay::onInitialize() {
  widget_ = new PlotWidget();
  setAssociatedWidget(widget_);
  placeDockLater(widget_, Qt::BottomDockWidgetArea, Qt::Horizontal, 210);
}

void PlotDisplay::onEnable() { subscribe(); }
void PlotDisplay::onDisable() { unsubscribe(); }

void PlotDisplay::reset() {
  rviz::Display::reset();
  for (auto& c : curves_) c->series.clear();
}

void PlotDisplay::unsubscribe() {
  for (auto& s : subs_) s.shutdown();
  subs_.clear();
}

void PlotDisplay::updateWindow() {
  for (auto& c : curves_) {
    c->series.setWindow(window_property_->getFloat());
    c->series.setMaxPoints(static_cast<size_t>(points_property_->getInt()));
  }
  if (widget_) widget_->setWindow(window_property_->getFloat());
}

void PlotDisplay::subscribe() {
  unsubscribe();
  curves_.clear();
  if (!isEnabled()) return;
  std::vector<FieldPath> paths;
  try {
    paths = parseFieldPaths(fields_property_->getStdString());
    setStatus(rviz::StatusProperty::Ok, "Fields", QString("%1 curve(s)").arg(paths.size()));
  } catch (const std::invalid_argument& e) {
    setStatus(rviz::StatusProperty::Error, "Fields", e.what());
  }
  std::map<std::string, std::vector<Curve*>> by_topic;
  std::vector<PlotWidget::Curve> wc;
  for (const auto& p : paths) {
    curves_.push_back(std::make_unique<Curve>(
        Curve{p, PlotSeries(window_property_->getFloat(), static_cast<size_t>(points_property_->getInt()))}));
    by_topic[p.resolvedTopic(ns_property_->getStdString())].push_back(curves_.back().get());
    wc.push_back({QString::fromStdString(p.text()), kColors[(wc.size()) % 6], &curves_.back()->series});
  }
  for (const auto& kv : by_topic) {
    const std::string s = suffix(kv.first);
    if (s == "reference/output") subs_.push_back(subscribeCurves<msg::Reference>(update_nh_, kv.first, kv.second));
    else if (s == "plant/output") subs_.push_back(subscribeCurves<msg::PlantOutput>(update_nh_, kv.first, kv.second));
    else if (s == "compensator/feedforward") subs_.push_back(subscribeCurves<msg::FeedforwardCommand>(update_nh_, kv.first, kv.second));
    else if (s == "feedback_controller/command") subs_.push_back(subscribeCurves<msg::FeedbackCommand>(update_nh_, kv.first, kv.second));
    else if (s == "compensator/status") subs_.push_back(subscribeCurves<msg::LearningStatus>(update_nh_, kv.first, kv.second));
    else if (s == "plant/loop_status") subs_.push_back(subscribeCurves<msg::LoopStatus>(update_nh_, kv.first, kv.second));
    else
      setStatus(rviz::StatusProperty::Error, "Fields",
                QString::fromStdString(kv.first + ": not a loop topic (reference/output, plant/output, "
                                                  "compensator/feedforward, feedback_controller/command, "
                                                  "compensator/status, plant/loop_status)"));
  }
  if (widget_) {
    widget_->setWindow(window_property_->getFloat());
    widget_->setCurves(wc);
  }
}

void PlotDisplay::update(float wall_dt, float) {
  since_paint_ += wall_dt;
  if (widget_ && since_paint_ > 0.1f) {  // 10 Hz is enough for a plot
    widget_->update();
    since_paint_ = 0.0f;
  }
}

}  // namespace rviz_plugin
}  // namespace fel

PLUGINLIB_EXPORT_CLASS(fel::rviz_plugin::PlotDisplay, rviz::Display)
