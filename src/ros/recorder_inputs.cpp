// SPDX-License-Identifier: BSD-3-Clause
// The recorder's input checks (recorder_node.hpp): every message is checked before the trace or
// the summary uses it; the refusal counts of every node go into summary.json (input_faults).
#include <ros/subscribe_options.h>

#include "feedback_error_learning/ros/recorder_node.hpp"

namespace fel {
namespace graph {

namespace msg = feedback_error_learning;

namespace {
const char* const kCheckingNodes[] = {"plant", "reference", "feedback_controller", "compensator"};

InputFault first(std::initializer_list<InputFault> fs) {
  for (InputFault f : fs)
    if (f != InputFault::kNone) return f;
  return InputFault::kNone;
}
}  // namespace

void RecorderNode::subscribeInputFaults() {
  input_.init(nh_, pnh_, "recorder");
  for (const char* node : kCheckingNodes) {
    const std::string name(node);
    ros::SubscribeOptions ops;
    ops.initByFullCallbackType<const ros::MessageEvent<msg::InputFaults const>&>(
        name + "/input_faults", 100, [this, name](const ros::MessageEvent<msg::InputFaults const>& ev) {
          if (input_.fromNode(ev.getPublisherName(), name.c_str())) node_faults_[name] = ev.getConstMessage();
        });
    subs_.push_back(nh_.subscribe(ops));
  }
}

InputFault RecorderNode::checkRowStep(unsigned long long step, bool buffered) const {
  const unsigned long long last = sim_.numSteps() ? sim_.numSteps() - 1 : 0;
  if (!lockstep_ && step < next_row_) return InputFault::kNone;  // realtime: late, not a fault
  return checkStep(step, next_row_, last, buffered);
}

InputFault RecorderNode::check(const msg::Reference& m) const {
  return first({checkVector(m.r, m_), checkVector(m.r_dot, m_, true), checkVector(m.r_ddot, m_, true),
                checkRowStep(m.step, refs_.count(m.step) > 0)});
}

InputFault RecorderNode::check(const msg::PlantOutput& m) const {
  return first({checkVector(m.y, m_), checkVector(m.y_dot, m_, true), checkVector(m.x, nx_, true),
                checkRowStep(m.step, ys_.count(m.step) > 0)});
}

InputFault RecorderNode::check(const msg::FeedforwardCommand& m) const {
  // realtime rows may use an older feedforward: those are kept (assemble drops them in time)
  return first({checkVector(m.fb_reference, m_), checkVector(m.fb_reference_dot, m_, true),
                checkVector(m.u_ff, n_in_), checkVector(m.w, m_), checkRowStep(m.step, ffs_.count(m.step) > 0)});
}

InputFault RecorderNode::check(const msg::FeedbackCommand& m) const {
  return first({checkVector(m.e, m_), checkVector(m.u_fb, n_in_), checkVector(m.u, n_in_), checkVector(m.y, m_),
                checkRowStep(m.step, fbs_.count(m.step) > 0)});
}

InputFault RecorderNode::check(const msg::LearningStatus& m) const {
  // Theta is theta_rows x theta_cols: a mismatch would be read out of bounds in the summary.
  const unsigned long long n = static_cast<unsigned long long>(m.theta_rows) * m.theta_cols;
  return n == m.theta.size() ? InputFault::kNone : InputFault::kLength;
}

InputFault RecorderNode::check(const msg::LoopStatus& m) const {
  if (m.num_steps != sim_.numSteps()) return InputFault::kLength;  // not this experiment's horizon
  if (m.steps > m.num_steps || m.step > m.num_steps) return InputFault::kFuture;
  return InputFault::kNone;
}

nlohmann::json RecorderNode::inputFaultsJson() const {
  nlohmann::json j = nlohmann::json::object();
  unsigned long long total = 0;
  for (const auto& kv : node_faults_) {
    const msg::InputFaults& f = *kv.second;
    nlohmann::json n = nlohmann::json::object();
    for (size_t i = 0; i < f.topic.size() && i < f.cause.size() && i < f.count.size(); ++i)
      n[f.topic[i]][f.cause[i]] = f.count[i];
    j[kv.first] = n;
    total += f.total;
  }
  const InputCounts own = input_.counts();
  nlohmann::json n = nlohmann::json::object();
  for (const auto& kv : own.refusedTable())
    for (int c = 0; c < kNumInputFaults; ++c)
      if (kv.second[static_cast<size_t>(c)])
        n[kv.first][inputFaultName(static_cast<InputFault>(c))] = kv.second[static_cast<size_t>(c)];
  j["recorder"] = n;
  total += own.refusedTotal();
  j["total"] = total;
  return j;
}

}  // namespace graph
}  // namespace fel
