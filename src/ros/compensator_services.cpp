// SPDX-License-Identifier: BSD-3-Clause
// The compensator node's services and live tuning (compensator_node.hpp): each request is
// validated in the service thread under the lock and applied before the next step.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "feedback_error_learning/LiveEvent.h"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/ros/compensator_node.hpp"
#include "feedback_error_learning/ros/conversions.hpp"
#include "feedback_error_learning/ros/param_bridge.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

// ---------------------------------------------------------------------------------------------
// Services: validated here (service thread, under the lock), applied before the next step.
// ---------------------------------------------------------------------------------------------
bool CompensatorNode::onSetLaw(msg::SetLearningLaw::Request& req, msg::SetLearningLaw::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  res.active_law = comp_.activeId();
  res.effective_step = next_;
  res.success = false;
  if (!comp_.hasLaw(req.law)) {
    const auto known = config::lawIds();
    if (std::find(known.begin(), known.end(), req.law) == known.end())
      res.message = "unknown law '" + req.law + "' (known: " + config::joinNames(known) + ")";
    else
      res.message = "law '" + req.law + "' is not configured under compensator.laws (configured: " +
                    config::joinNames(comp_.lawIds()) + ")";
    return true;
  }
  const std::string gain = comp_.law(req.law).status().gain_type;
  if (!req.gain_type.empty() && req.gain_type != gain) {
    res.message = "law '" + req.law + "' is configured with gain type '" + gain + "'; '" + req.gain_type +
                  "' would need compensator.laws." + req.law + " configured with it (gain types are "
                  "not switched at run time)";
    return true;
  }
  comp_.requestLaw(req.law, req.reset);  // applied by the next output(): between two steps
  const std::string law = req.law;
  const bool reset = req.reset;
  pending_.push_back([this, law, reset] { publishEvent("law", law, "", 0.0, reset, "set_learning_law"); });
  res.success = true;
  res.active_law = req.law;
  res.message = "law " + req.law + (req.reset ? " (reset)" : "") + " from step " + std::to_string(next_);
  ROS_INFO("%s: set_learning_law: %s", pnh_.getNamespace().c_str(), res.message.c_str());
  return true;
}

bool CompensatorNode::onSetEnabled(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  const bool on = req.data;
  pending_.push_back([this, on] {
    comp_.setLearningEnabled(on);
    publishEvent("learning_enabled", "", "", on ? 1.0 : 0.0, false, "set_learning_enabled");
  });
  pending_enabled_ = on ? 1 : 0;
  res.success = true;
  res.message = std::string("learning ") + (on ? "enabled" : "frozen") + " from step " + std::to_string(next_);
  return true;
}

bool CompensatorNode::onReset(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::lock_guard<std::mutex> lock(m_);
  const std::string id = comp_.activeId();
  pending_.push_back([this, id] {
    comp_.resetLaw(id);
    publishEvent("reset_law", id, "", 0.0, false, "reset");
  });
  res.success = true;
  res.message = "law " + id + " reset to its initial parameters at step " + std::to_string(next_);
  return true;
}

bool CompensatorNode::onSave(msg::SaveParameters::Request& req, msg::SaveParameters::Response& res) {
  res.success = false;
  std::string law;
  std::map<std::string, Mat> blocks;
  try {
    config::checkPlainName(req.name, "save_parameters: name");
    {
      std::lock_guard<std::mutex> lock(m_);  // a snapshot between two steps
      law = comp_.activeId();
      blocks = comp_.active().parameters();
    }
    if (blocks.empty()) {
      res.message = "the active law '" + law + "' has no learned parameters to save";
      return true;
    }
    config::makeDirs(parameter_dir_);
    res.path = parameter_dir_ + "/" + req.name;
    config::saveParameters(res.path, law, blocks);  // atomic: temporary file + rename
  } catch (const std::exception& e) {
    res.message = e.what();
    return true;
  }
  res.success = true;
  res.message = "saved " + std::to_string(blocks.size()) + " parameter block(s) of law " + law;
  return true;
}

bool CompensatorNode::onLoad(msg::LoadParameters::Request& req, msg::LoadParameters::Response& res) {
  res.success = false;
  try {
    config::checkPlainName(req.name, "load_parameters: name");
    res.path = parameter_dir_ + "/" + req.name;
    std::string law;
    const auto blocks = config::loadParameters(res.path, &law);
    std::lock_guard<std::mutex> lock(m_);
    if (!comp_.hasLaw(law)) {
      res.message = res.path + ": law '" + law + "' is not configured (configured: " + config::joinNames(comp_.lawIds()) + ")";
      return true;
    }
    comp_.law(law).clone()->setParameters(blocks);  // validate on a copy: sizes, names
    const std::string file = res.path;
    pending_.push_back([this, law, blocks, file] {
      comp_.law(law).setParameters(blocks);
      publishEvent("load_parameters", law, file, 0.0, false, "load_parameters");
    });
    res.message = "loaded " + std::to_string(blocks.size()) + " block(s) into law " + law + " from step " +
                  std::to_string(next_);
  } catch (const std::exception& e) {
    res.message = e.what();
    return true;
  }
  res.success = true;
  return true;
}

// ---------------------------------------------------------------------------------------------
// Live tuning (dynamic_reconfigure ~learning) and the record of every run-time change.
// ---------------------------------------------------------------------------------------------
std::vector<ReconfigureServer::Param> CompensatorNode::tuningParams() const {
  std::vector<ReconfigureServer::Param> ps;
  for (const auto& g : comp_.active().gains()) {
    ReconfigureServer::Param p = ReconfigureServer::Param::gain(g);
    for (const auto& pg : pending_gains_)
      if (pg.law == comp_.activeId() && pg.name == g.name) p.value = pg.value;
    ps.push_back(p);
  }
  ReconfigureServer::Param on;
  on.name = "learning_enabled";
  on.type = ReconfigureServer::Param::Type::kBool;
  on.value = pending_enabled_ >= 0 ? pending_enabled_ : (comp_.learningEnabled() ? 1.0 : 0.0);
  on.description = "learn (true) or use what was learned (false)";
  ps.push_back(on);
  return ps;
}

std::pair<std::string, std::vector<ReconfigureServer::Param>> CompensatorNode::onTune(
    const std::map<std::string, double>& changes) {
  std::lock_guard<std::mutex> lock(m_);
  std::string status;
  auto say = [&status](const std::string& s) { status += (status.empty() ? "" : "; ") + s; };
  const std::string law = comp_.activeId();
  const std::string from = " from step " + std::to_string(next_);
  if (next_ >= n_) {
    say("refused: the run has finished (step " + std::to_string(next_) + ")");
    return {status, tuningParams()};
  }
  // Validate on a copy of the law with the changes already accepted for this step.
  auto probe = comp_.law(law).clone();
  for (const auto& pg : pending_gains_)
    if (pg.law == law) probe->setGain(pg.name, pg.value);
  for (const auto& kv : changes) {
    const std::string& name = kv.first;
    const double v = kv.second;
    if (name == "status") continue;
    if (name == "learning_enabled") {
      const bool on = v != 0.0;
      const bool now = pending_enabled_ >= 0 ? pending_enabled_ != 0 : comp_.learningEnabled();
      if (on == now) continue;
      pending_.push_back([this, on] {
        comp_.setLearningEnabled(on);
        publishEvent("learning_enabled", "", "", on ? 1.0 : 0.0, false, "dynamic_reconfigure");
      });
      pending_enabled_ = on ? 1 : 0;
      say(std::string("learning ") + (on ? "on" : "frozen") + from);
      continue;
    }
    double current = std::nan("");
    for (const auto& g : probe->gains())
      if (g.name == name) current = g.value;
    if (current == v) continue;  // unchanged: nothing to apply or record
    try {
      probe->setGain(name, v);
    } catch (const std::exception& e) {
      say("refused " + name + " = " + numberText(v) + ": " + e.what());
      ROS_WARN("%s: learning: refused %s = %g: %s", pnh_.getNamespace().c_str(), name.c_str(), v, e.what());
      continue;
    }
    pending_gains_.push_back({law, name, v});
    pending_.push_back([this, law, name, v] {
      comp_.law(law).setGain(name, v);
      publishEvent("law_parameter", law, name, v, false, "dynamic_reconfigure");
    });
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", v);
    say(law + "." + name + " = " + buf + from);
  }
  if (status.empty()) status = "no change";
  ROS_INFO("%s: learning: %s", pnh_.getNamespace().c_str(), status.c_str());
  return {status, tuningParams()};
}

void CompensatorNode::publishEvent(const std::string& kind, const std::string& law, const std::string& name,
                                   double value, bool reset, const std::string& source) {
  msg::LiveEventPtr e(new msg::LiveEvent);
  e->header.stamp = stampOf(next_, sim_.Ts);
  e->step = next_;
  e->kind = kind;
  e->law = law;
  e->name = name;
  e->value = value;
  e->reset = reset;
  e->source = source;
  events_pub_.publish(e);
  if (kind == "law_parameter" || kind == "learning_enabled")
    tuning_->publish(tuningParams(), kind == "law_parameter" ? law + "." + name + " in force from step " +
                                                                   std::to_string(next_)
                                                             : std::string("learning ") + (value != 0.0 ? "on" : "frozen") +
                                                                   " from step " + std::to_string(next_));
}

bool CompensatorNode::onListLaws(msg::ListLaws::Request&, msg::ListLaws::Response& res) {
  std::lock_guard<std::mutex> lock(m_);  // a snapshot between two steps
  res.step = next_;
  res.active_law = comp_.activeId();
  res.learning_enabled = comp_.learningEnabled();
  for (const auto& id : comp_.lawIds()) {
    const LearningLaw& law = comp_.law(id);
    const LawStatus st = law.status();
    msg::LawDescription d;
    d.id = id;
    d.active = id == res.active_law;
    d.gain_type = st.gain_type;
    d.updates = st.updates;
    d.num_parameters = static_cast<uint32_t>(st.theta.size());
    std::string gains;
    for (const TunableGain& g : law.gains()) {  // the run-time gains of live tuning (core/tunable.hpp)
      d.gain_keys.push_back(g.name);
      d.gain_values.push_back(g.value);
      d.gain_ranges.push_back(g.range.text());
      d.gain_descriptions.push_back(g.description);
      gains += (gains.empty() ? "" : ", ") + g.name + " = " + numberText(g.value);
    }
    res.message += (res.message.empty() ? "" : "\n") + id + (d.active ? " (active)" : "") +
                   (st.gain_type.empty() ? "" : ": gain " + st.gain_type) +
                   (gains.empty() ? "" : (st.gain_type.empty() ? ": " : ", ") + gains) + "; " +
                   std::to_string(d.num_parameters) + " parameters, " + std::to_string(d.updates) + " updates";
    res.laws.push_back(d);
  }
  return true;
}

}  // namespace graph
}  // namespace fel
