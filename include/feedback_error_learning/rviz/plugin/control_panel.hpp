// SPDX-License-Identifier: BSD-3-Clause
/// @file control_panel.hpp
/// rviz panel `feedback_error_learning/Control`: lists the laws configured under
/// <ns>/compensator/laws, switches the active law (optionally reset), freezes / resumes
/// learning, resets the active law, saves and loads its parameters, through the compensator's
/// services, and logs each service's answer (with the step from which a change holds). The
/// calls run on a worker thread, so a slow answer never blocks rviz. The request logic is
/// ControlLogic (control_logic.hpp, unit-tested).
#pragma once

#include <ros/ros.h>
#include <rviz/panel.h>

#include <condition_variable>
#include <deque>
#include <mutex>
#include <thread>

#include "feedback_error_learning/LearningStatus.h"
#include "feedback_error_learning/rviz/control_logic.hpp"

class QComboBox;
class QCheckBox;
class QLabel;
class QLineEdit;
class QPlainTextEdit;

namespace fel {
namespace rviz_plugin {

class ControlPanel : public rviz::Panel {
  Q_OBJECT
 public:
  explicit ControlPanel(QWidget* parent = nullptr);
  ~ControlPanel() override;
  void onInitialize() override;
  void load(const rviz::Config& config) override;
  void save(rviz::Config config) const override;

 private Q_SLOTS:
  void refresh();
  void onSwitch();
  void onFreeze();
  void onResume();
  void onReset();
  void onSave();
  void onLoad();
  void log(const QString& line);
  void showStatus(const QString& text);

 private:
  void submit(const ServiceRequest& req);
  void worker();
  ServiceAnswer call(const ServiceRequest& req);
  std::string ns() const;

  ControlLogic logic_;
  QLineEdit* ns_edit_;
  QComboBox* law_box_;
  QCheckBox* reset_box_;
  QLineEdit* file_edit_;
  QLabel* status_label_;
  QPlainTextEdit* log_;
  ros::NodeHandle nh_;
  ros::Subscriber status_sub_;

  std::mutex m_;
  std::condition_variable cv_;
  std::deque<ServiceRequest> queue_;
  bool stop_ = false;
  std::thread thread_;
};

}  // namespace rviz_plugin
}  // namespace fel
