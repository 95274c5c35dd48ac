// SPDX-License-Identifier: BSD-3-Clause
// The compensator node's checkpoints (compensator_node.hpp): the active law's learned
// parameters and the compensator's dynamic state (Compensator::state(): the prefilter's, the
// law's filters and gain matrices, the step counters) with the step they are for, written to
// <parameter_dir>/<checkpoint.name> every checkpoint.period of sim time and at shutdown,
// atomically (parameter_file.hpp: version 3, with a checksum). Not written while the divergence
// guard is tripped, so the file on disk is the last good one.
#include <algorithm>
#include <cmath>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/ros/compensator_node.hpp"

namespace fel {
namespace graph {

void CompensatorNode::parseCheckpoint(const config::ConfigNode& n) {
  std::string base = nh_.getNamespace();
  const auto slash = base.find_last_of('/');
  if (slash != std::string::npos) base = base.substr(slash + 1);
  if (base.empty()) base = "fel";
  double period = 5.0;
  std::string name = base + "_checkpoint.json";
  if (n.defined()) {
    n.allowKeys({"period", "name", "on_shutdown"});
    period = n.get("period", period);
    if (!(period >= 0.0) || !std::isfinite(period)) n["period"].fail("must be >= 0 [s of sim time] (0: no periodic checkpoint)");
    name = n.get("name", name.c_str());
    n.optional("name").wrap([&] {
      try {
        config::checkPlainName(name, "checkpoint.name");
      } catch (const std::runtime_error& e) {
        throw Error(e.what());
      }
      return 0;
    });
    checkpoint_on_shutdown_ = n.get("on_shutdown", checkpoint_on_shutdown_);
  }
  checkpoint_steps_ = period > 0.0 ? std::max(1ULL, static_cast<unsigned long long>(std::llround(period / sim_.Ts))) : 0;
  checkpoint_path_ = parameter_dir_ + "/" + name;
}

void CompensatorNode::writeCheckpoint(const char* why) {
  if (comp_.guardTripped()) return;  // the file keeps the last good parameters
  const std::map<std::string, Mat> blocks = comp_.active().parameters();
  if (blocks.empty()) return;  // fb_only: nothing learned
  try {
    config::makeDirs(parameter_dir_);
    // the state after the update of step last_update_: the state of step last_update_ + 1
    const StateBlocks state = comp_.state();
    config::saveParameters(checkpoint_path_, comp_.activeId(), blocks, &state,
                           static_cast<long long>(comp_.steps()));
    ++checkpoints_written_;
    ROS_DEBUG("%s: %s checkpoint of %s at step %llu: %s", pnh_.getNamespace().c_str(), why, comp_.activeId().c_str(),
              last_update_, checkpoint_path_.c_str());
  } catch (const std::exception& e) {
    ROS_ERROR_THROTTLE(10.0, "%s: %s checkpoint not written: %s", pnh_.getNamespace().c_str(), why, e.what());
  }
}

void CompensatorNode::rejoin(unsigned long long k) {
  // The loop is running without us (respawned, or started late): the scheduled events before
  // step k are applied as the run applied them, then the checkpoint (the last good parameters of
  // the process that died) is loaded into its law, and learning goes on from step k.
  // The checkpoint's dynamic state (version 3 files: the prefilter's, the law's filters and
  // gain) is restored when its law is the one in force at k; the prefilter then steps over the
  // steps from the checkpoint's to k with the reference computed here (the reference is a
  // function of t alone), so that w_k is the uninterrupted run's. Without a state, the
  // prefilter steps from rest (its state at step 0) over steps 0 .. k - 1 the same way.
  auto advance = [this, k](unsigned long long from) {
    ReferenceSample r;
    for (unsigned long long j = from; j < k; ++j) {
      reference_.sampleInto(static_cast<double>(j) * sim_.Ts, r);
      comp_.skipStep(r);
    }
  };
  const std::string from_rest = "the law's filters start from rest, the prefilter advanced from rest over steps 0 to " +
                                std::to_string(k);
  applyEventsThrough(static_cast<long long>(k) - 1);
  comp_.applyPending();  // a switch the events queued is in force before the state is restored
  next_ = k;
  last_update_ = k;
  resumed_at_ = k;
  std::string law;
  try {
    StateBlocks state;
    long long at = -1;
    const auto blocks = config::loadParameters(checkpoint_path_, &law, &state, &at);
    if (!comp_.hasLaw(law)) throw std::runtime_error("law '" + law + "' is not configured");
    if (law != comp_.activeId()) comp_.requestLaw(law, false);  // in force from step k's output
    comp_.law(law).setParameters(blocks);
    resumed_from_ = checkpoint_path_;
    std::string restored = "no state in the file (version 1 or 2): " + from_rest;
    bool have_state = false;
    if (!state.empty() && at >= 0 && static_cast<unsigned long long>(at) <= k && law == comp_.activeId()) {
      try {
        comp_.setState(state);  // after setParameters: the gain's matrices exactly as saved
        have_state = true;
        advance(static_cast<unsigned long long>(at));
        resumed_state_at_ = static_cast<unsigned long long>(at);
        restored = "state of step " + std::to_string(at) + " restored, the prefilter advanced over the " +
                   std::to_string(k - static_cast<unsigned long long>(at)) + " steps to " + std::to_string(k);
      } catch (const std::exception& e) {
        restored = std::string("state not restored (") + e.what() + "): " + from_rest;
      }
    } else if (!state.empty()) {
      restored = "state not restored (of step " + std::to_string(at) + ", law " + law +
                 "; the law in force is " + comp_.activeId() + "): " + from_rest;
    }
    if (!have_state) advance(0);
    ROS_WARN("%s: rejoining a running loop at step %llu: learned parameters of law %s loaded from the checkpoint %s; "
             "%s; learning resumes from them", pnh_.getNamespace().c_str(), k, law.c_str(), checkpoint_path_.c_str(),
             restored.c_str());
  } catch (const std::exception& e) {
    advance(0);
    ROS_WARN("%s: rejoining a running loop at step %llu without a checkpoint (%s): the law starts from its configured "
             "parameters; %s", pnh_.getNamespace().c_str(), k, e.what(), from_rest.c_str());
  }
  publishStatus();
}

}  // namespace graph
}  // namespace fel
