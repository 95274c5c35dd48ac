// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/rviz/control_logic.hpp"

#include <algorithm>

namespace fel {
namespace rviz_plugin {

namespace {
bool plainName(const std::string& n, std::string& why) {
  if (n.empty()) why = "give a file name";
  else if (n.find('/') != std::string::npos) why = "'" + n + "' is not a plain file name (no '/': files live in compensator.parameter_dir)";
  else if (n == "." || n == ".." || n.find("..") != std::string::npos) why = "'" + n + "' is not a plain file name (no '..')";
  else return true;
  return false;
}
}  // namespace

std::vector<std::string> configuredLaws(const std::vector<std::string>& keys) {
  std::vector<std::string> v = keys;
  if (std::find(v.begin(), v.end(), "fb_only") == v.end()) v.push_back("fb_only");
  std::sort(v.begin(), v.end());
  v.erase(std::unique(v.begin(), v.end()), v.end());
  return v;
}

void ControlLogic::setLaws(std::vector<std::string> laws) { laws_ = configuredLaws(laws); }

bool ControlLogic::switchLaw(const std::string& law, bool reset, ServiceRequest& req, std::string& refusal) const {
  if (std::find(laws_.begin(), laws_.end(), law) == laws_.end()) {
    std::string list;
    for (const auto& l : laws_) list += (list.empty() ? "" : ", ") + l;
    refusal = "law '" + law + "' is not configured under compensator.laws (configured: " + list + ")";
    return false;
  }
  req = ServiceRequest();
  req.kind = ServiceRequest::Kind::kSetLaw;
  req.service = "compensator/set_learning_law";
  req.law = law;
  req.reset = reset;
  return true;
}

ServiceRequest ControlLogic::setLearning(bool enable) const {
  ServiceRequest r;
  r.kind = ServiceRequest::Kind::kSetLearning;
  r.service = "compensator/set_learning_enabled";
  r.enable = enable;
  return r;
}

ServiceRequest ControlLogic::resetLaw() const {
  ServiceRequest r;
  r.kind = ServiceRequest::Kind::kReset;
  r.service = "compensator/reset";
  return r;
}

bool ControlLogic::save(const std::string& name, ServiceRequest& req, std::string& refusal) const {
  if (!plainName(name, refusal)) return false;
  req = ServiceRequest();
  req.kind = ServiceRequest::Kind::kSave;
  req.service = "compensator/save_parameters";
  req.name = name;
  return true;
}

bool ControlLogic::load(const std::string& name, ServiceRequest& req, std::string& refusal) const {
  if (!plainName(name, refusal)) return false;
  req = ServiceRequest();
  req.kind = ServiceRequest::Kind::kLoad;
  req.service = "compensator/load_parameters";
  req.name = name;
  return true;
}

std::string ControlLogic::describe(const ServiceRequest& req, const ServiceAnswer& a) {
  std::string what = req.service.substr(req.service.find_last_of('/') + 1);
  switch (req.kind) {
    case ServiceRequest::Kind::kSetLaw: what += " " + req.law + (req.reset ? " (reset)" : ""); break;
    case ServiceRequest::Kind::kSetLearning: what += req.enable ? " on" : " off"; break;
    case ServiceRequest::Kind::kSave:
    case ServiceRequest::Kind::kLoad: what += " " + req.name; break;
    case ServiceRequest::Kind::kReset: break;
  }
  if (!a.called) return what + ": not sent: " + a.message;
  std::string s = what + (a.success ? ": OK: " : ": REFUSED: ") + a.message;
  if (!a.path.empty()) s += " [" + a.path + "]";
  return s;
}

}  // namespace rviz_plugin
}  // namespace fel
