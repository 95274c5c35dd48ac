// SPDX-License-Identifier: BSD-3-Clause
// The compensator node's checkpoints (compensator_node.hpp): the active law's learned
// parameters written to <parameter_dir>/<checkpoint.name> every checkpoint.period of sim time
// and at shutdown, atomically (parameter_file.hpp: versioned, with a checksum). Not written
// while the divergence guard is tripped, so the file on disk is the last good one.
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
    // parameter_file.hpp's format with the step of the parameters ("step", covered by the
    // checksum; the loader does not read it): what a reader of the file needs to place it.
    nlohmann::json j = config::parametersToJson(comp_.activeId(), blocks);
    j["step"] = last_update_;
    j["checksum"] = config::parameterChecksum(j);
    config::writeFileAtomic(checkpoint_path_, j.dump(1) + "\n");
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
  applyEventsThrough(static_cast<long long>(k) - 1);
  next_ = k;
  last_update_ = k;
  resumed_at_ = k;
  std::string law;
  try {
    const auto blocks = config::loadParameters(checkpoint_path_, &law);
    if (!comp_.hasLaw(law)) throw std::runtime_error("law '" + law + "' is not configured");
    if (law != comp_.activeId()) comp_.requestLaw(law, false);  // in force from step k's output
    comp_.law(law).setParameters(blocks);
    resumed_from_ = checkpoint_path_;
    ROS_WARN("%s: rejoining a running loop at step %llu: learned parameters of law %s loaded from the checkpoint %s; "
             "learning resumes from them", pnh_.getNamespace().c_str(), k, law.c_str(), checkpoint_path_.c_str());
  } catch (const std::exception& e) {
    ROS_WARN("%s: rejoining a running loop at step %llu without a checkpoint (%s): the law starts from its configured "
             "parameters", pnh_.getNamespace().c_str(), k, e.what());
  }
  publishStatus();
}

}  // namespace graph
}  // namespace fel
