// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/plugin/control_panel.hpp"

#include <pluginlib/class_list_macros.hpp>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>

#include <QCheckBox>
#include <QComboBox>
#include <QGridLayout>
#include <QLabel>
#include <QLineEdit>
#include <QMetaObject>
#include <QPlainTextEdit>
#include <QPushButton>
#include <QVBoxLayout>

#include "feedback_error_learning/LoadParameters.h"
#include "feedback_error_learning/SaveParameters.h"
#include "feedback_error_learning/SetLearningLaw.h"
#include "feedback_error_learning/rviz/plugin/dock_placement.hpp"

namespace fel {
namespace rviz_plugin {

namespace msg = feedback_error_learning;

ControlPanel::ControlPanel(QWidget* parent) : rviz::Panel(parent) {
  auto* grid = new QGridLayout;
  grid->addWidget(new QLabel("Namespace"), 0, 0);
  ns_edit_ = new QLineEdit("/fel");
  grid->addWidget(ns_edit_, 0, 1);
  auto* refresh = new QPushButton("Refresh");
  grid->addWidget(refresh, 0, 2);
  grid->addWidget(new QLabel("Law"), 1, 0);
  law_box_ = new QComboBox;
  grid->addWidget(law_box_, 1, 1);
  auto* sw = new QPushButton("Switch");
  grid->addWidget(sw, 1, 2);
  reset_box_ = new QCheckBox("reset the law when switching");
  grid->addWidget(reset_box_, 2, 1, 1, 2);
  auto* freeze = new QPushButton("Freeze learning");
  auto* resume = new QPushButton("Resume learning");
  auto* reset = new QPushButton("Reset law");
  grid->addWidget(freeze, 3, 0);
  grid->addWidget(resume, 3, 1);
  grid->addWidget(reset, 3, 2);
  grid->addWidget(new QLabel("File"), 4, 0);
  file_edit_ = new QLineEdit("parameters.json");
  grid->addWidget(file_edit_, 4, 1);
  auto* save = new QPushButton("Save");
  auto* load = new QPushButton("Load");
  auto* io = new QGridLayout;
  io->addWidget(save, 0, 0);
  io->addWidget(load, 0, 1);
  grid->addLayout(io, 4, 2);
  status_label_ = new QLabel("active law: -");
  log_ = new QPlainTextEdit;
  log_->setReadOnly(true);
  log_->setMaximumBlockCount(200);
  auto* v = new QVBoxLayout;
  v->addLayout(grid);
  v->addWidget(status_label_);
  v->addWidget(log_);
  setLayout(v);
  connect(refresh, SIGNAL(clicked()), this, SLOT(refresh()));
  connect(ns_edit_, SIGNAL(editingFinished()), this, SLOT(refresh()));
  connect(sw, SIGNAL(clicked()), this, SLOT(onSwitch()));
  connect(freeze, SIGNAL(clicked()), this, SLOT(onFreeze()));
  connect(resume, SIGNAL(clicked()), this, SLOT(onResume()));
  connect(reset, SIGNAL(clicked()), this, SLOT(onReset()));
  connect(save, SIGNAL(clicked()), this, SLOT(onSave()));
  connect(load, SIGNAL(clicked()), this, SLOT(onLoad()));
  thread_ = std::thread(&ControlPanel::worker, this);
}

ControlPanel::~ControlPanel() {
  {
    std::lock_guard<std::mutex> lock(m_);
    stop_ = true;
  }
  cv_.notify_all();
  if (thread_.joinable()) thread_.join();
}

void ControlPanel::onInitialize() {
  refresh();
  placeDockLater(this, Qt::RightDockWidgetArea, Qt::Vertical, 300);
}

std::string ControlPanel::ns() const {
  std::string n = ns_edit_->text().trimmed().toStdString();
  if (n.empty() || n.front() != '/') n = "/" + n;
  while (n.size() > 1 && n.back() == '/') n.pop_back();
  return n;
}

void ControlPanel::refresh() {
  // The configured laws: the keys of <ns>/compensator/laws (fb_only is always there).
  std::vector<std::string> keys;
  XmlRpc::XmlRpcValue laws;
  if (ros::param::get(ns() + "/compensator/laws", laws) && laws.getType() == XmlRpc::XmlRpcValue::TypeStruct)
    for (auto& kv : laws) keys.push_back(kv.first);
  logic_.setLaws(keys);
  const QString current = law_box_->currentText();
  law_box_->clear();
  for (const auto& l : logic_.laws()) law_box_->addItem(QString::fromStdString(l));
  const int i = law_box_->findText(current);
  if (i >= 0) law_box_->setCurrentIndex(i);
  status_sub_ = nh_.subscribe<msg::LearningStatus>(ns() + "/compensator/status", 1, [this](const msg::LearningStatus::ConstPtr& m) {
    QString gains;
    for (size_t k = 0; k < m->gain_names.size() && k < m->gains.size(); ++k)
      gains += QString(" %1=%2").arg(QString::fromStdString(m->gain_names[k])).arg(m->gains[k], 0, 'g', 4);
    const QString text = QString("active law: %1%2, learning %3, step %4;%5")
                             .arg(QString::fromStdString(m->law))
                             .arg(m->gain_type.empty() ? "" : QString(" (%1)").arg(QString::fromStdString(m->gain_type)))
                             .arg(m->learning_enabled ? "on" : "frozen")
                             .arg(static_cast<qulonglong>(m->step))
                             .arg(gains);
    QMetaObject::invokeMethod(this, "showStatus", Qt::QueuedConnection, Q_ARG(QString, text));
  });
}

void ControlPanel::showStatus(const QString& text) { status_label_->setText(text); }

void ControlPanel::log(const QString& line) { log_->appendPlainText(line); }

void ControlPanel::submit(const ServiceRequest& req) {
  {
    std::lock_guard<std::mutex> lock(m_);
    queue_.push_back(req);
  }
  cv_.notify_all();
}

void ControlPanel::onSwitch() {
  ServiceRequest r;
  std::string why;
  if (logic_.switchLaw(law_box_->currentText().toStdString(), reset_box_->isChecked(), r, why)) submit(r);
  else log(QString::fromStdString("set_learning_law: refused here: " + why));
}
void ControlPanel::onFreeze() { submit(logic_.setLearning(false)); }
void ControlPanel::onResume() { submit(logic_.setLearning(true)); }
void ControlPanel::onReset() { submit(logic_.resetLaw()); }
void ControlPanel::onSave() {
  ServiceRequest r;
  std::string why;
  if (logic_.save(file_edit_->text().toStdString(), r, why)) submit(r);
  else log(QString::fromStdString("save_parameters: refused here: " + why));
}
void ControlPanel::onLoad() {
  ServiceRequest r;
  std::string why;
  if (logic_.load(file_edit_->text().toStdString(), r, why)) submit(r);
  else log(QString::fromStdString("load_parameters: refused here: " + why));
}

void ControlPanel::worker() {
  for (;;) {
    ServiceRequest req;
    {
      std::unique_lock<std::mutex> lock(m_);
      cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_) return;
      req = queue_.front();
      queue_.pop_front();
    }
    const ServiceAnswer a = call(req);
    QMetaObject::invokeMethod(this, "log", Qt::QueuedConnection,
                              Q_ARG(QString, QString::fromStdString(ControlLogic::describe(req, a))));
  }
}

ServiceAnswer ControlPanel::call(const ServiceRequest& req) {
  ServiceAnswer a;
  const std::string name = ns() + "/" + req.service;
  if (!ros::service::waitForService(name, ros::Duration(2.0))) {
    a.message = "service " + name + " is not advertised (is the experiment running in " + ns() + "?)";
    return a;
  }
  bool ok = false;
  switch (req.kind) {
    case ServiceRequest::Kind::kSetLaw: {
      msg::SetLearningLaw s;
      s.request.law = req.law;
      s.request.reset = req.reset;
      ok = ros::service::call(name, s);
      a.success = s.response.success;
      a.message = s.response.message;
      a.active_law = s.response.active_law;
      a.effective_step = s.response.effective_step;
      break;
    }
    case ServiceRequest::Kind::kSetLearning: {
      std_srvs::SetBool s;
      s.request.data = req.enable;
      ok = ros::service::call(name, s);
      a.success = s.response.success;
      a.message = s.response.message;
      break;
    }
    case ServiceRequest::Kind::kReset: {
      std_srvs::Trigger s;
      ok = ros::service::call(name, s);
      a.success = s.response.success;
      a.message = s.response.message;
      break;
    }
    case ServiceRequest::Kind::kSave: {
      msg::SaveParameters s;
      s.request.name = req.name;
      ok = ros::service::call(name, s);
      a.success = s.response.success;
      a.message = s.response.message;
      a.path = s.response.path;
      break;
    }
    case ServiceRequest::Kind::kLoad: {
      msg::LoadParameters s;
      s.request.name = req.name;
      ok = ros::service::call(name, s);
      a.success = s.response.success;
      a.message = s.response.message;
      a.path = s.response.path;
      break;
    }
  }
  a.called = ok;
  if (!ok) a.message = "the call to " + name + " failed";
  return a;
}

void ControlPanel::load(const rviz::Config& config) {
  rviz::Panel::load(config);
  QString v;
  if (config.mapGetString("Namespace", &v)) ns_edit_->setText(v);
  if (config.mapGetString("File", &v)) file_edit_->setText(v);
  refresh();
}

void ControlPanel::save(rviz::Config config) const {
  rviz::Panel::save(config);
  config.mapSetValue("Namespace", ns_edit_->text());
  config.mapSetValue("File", file_edit_->text());
}

}  // namespace rviz_plugin
}  // namespace fel

PLUGINLIB_EXPORT_CLASS(fel::rviz_plugin::ControlPanel, rviz::Panel)
