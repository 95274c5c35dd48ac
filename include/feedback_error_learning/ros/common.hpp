// SPDX-License-Identifier: BSD-3-Clause
/// @file common.hpp
/// Shared pieces of the ROS adapters (DESIGN §4): experiment parameters from the parameter
/// server as YAML (so the config factories, and their path-aware errors, are reused verbatim),
/// the graph options of simulation.lockstep / simulation.realtime, the start-up gate that keeps
/// lockstep lossless, message <-> Eigen conversions, and the node main.
///
/// Namespace fel::graph, never fel::ros (inside it ros::NodeHandle would resolve wrongly).
#pragma once

#include <ros/ros.h>
#include <yaml-cpp/yaml.h>

#include <exception>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <vector>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace graph {

/// The top-level experiment sections (DESIGN §5); each node reads the ones it needs.
extern const char* const kSections[];

/// XmlRpc -> YAML. Doubles are written with the shortest representation that reads back to the
/// same double (and always look like a double, so `asInt` rejects 1.0 as fel_sim does); strings
/// are tagged as quoted scalars. @throws std::runtime_error for base64 / date-time values.
YAML::Node xmlRpcToYaml(XmlRpc::XmlRpcValue& v);

/// The experiment tree: `own` (the node's role, e.g. "plant") is read from the node's private
/// namespace `pnh`, every other section in `sections` from the experiment namespace `nh`.
/// A section absent from the parameter server is absent from the result (so the factories
/// report "<section>: missing" exactly as fel_sim does).
YAML::Node readExperiment(const ros::NodeHandle& nh, const ros::NodeHandle& pnh,
                          const std::string& own, const std::vector<std::string>& sections);

/// Changes the process's working directory to the launch-level parameter
/// `graph/working_directory`, if set, so that relative paths in the experiment YAML (e.g. a law's
/// weights_file) mean what they mean for fel_sim run from the repository root. Called first by
/// every adapter; in a nodelet manager all nodelets agree on it. @throws std::runtime_error.
void enterWorkingDirectory(const ros::NodeHandle& nh);

/// True (and `last` := now) when at least `period_s` of wall time has passed since `last`: the
/// adapters' 1 Hz diagnostics throttle.
inline bool wallPeriodDue(ros::WallTime& last, double period_s) {
  const ros::WallTime now = ros::WallTime::now();
  if ((now - last).toSec() < period_s) return false;
  last = now;
  return true;
}

/// Options of the node graph, from simulation.mode, simulation.lockstep, simulation.realtime
/// and the launch-level `graph/nodes` parameter.
struct GraphOptions {
  std::string mode = "lockstep";   ///< lockstep | realtime
  int reference_window = 100;      ///< lockstep & realtime: the reference runs this many steps ahead of the plant
  double startup_timeout = 120.0;  ///< [s wall] waiting for the graph's connections before failing
  double stall_warning = 5.0;      ///< [s wall] lockstep: a step waiting longer is reported (WARN)
  int compensator_timeout = 20;    ///< [steps] realtime: no fresh u_ff for this long -> FB only
  std::vector<std::string> nodes;  ///< graph/nodes: the nodes taking part (for the start-up gate)
  /// @throws config::ConfigError naming simulation.lockstep.<key> / simulation.realtime.<key>.
  static GraphOptions parse(const config::ConfigNode& simulation, const ros::NodeHandle& nh);
  bool lockstep() const { return mode == "lockstep"; }
  bool has(const std::string& node) const;
};

/// Makes lockstep lossless however the nodes start up: a data topic is published only once
/// each of its consumers (plant/output -> feedback_controller, reference, recorder;
/// reference/output -> compensator, recorder; compensator/feedforward -> feedback_controller,
/// recorder; feedback_controller/command -> plant, compensator, recorder), among the nodes of
/// graph/nodes, can receive it. A message is lost only when sent before a subscriber is there.
/// A consumer in another process counts once its subscriber link is connected (roscpp's
/// subscriber-status callback names it); a consumer in this process (a nodelet in the same
/// manager, whose subscriptions roscpp merges into one link) counts once it has announced
/// itself with announceLocal() and the process has a link. Extra subscribers (rostopic echo, a
/// test) never open the gate early, because consumers are identified by name.
class PublishGate {
 public:
  /// The connect callback to pass to advertise() for the publisher of `topic` (a key above)
  /// in namespace `ns`.
  ros::SubscriberStatusCallback track(const std::string& topic, const std::string& ns,
                                      const std::vector<std::string>& nodes);
  /// True once every tracked publisher can reach all its consumers (latches: stays true).
  bool open();
  /// "plant/output: waiting for /fel/recorder" for what is still missing.
  std::string waiting();

 private:
  struct Pub {
    std::string topic;
    std::vector<std::string> consumers;  // full node names
    std::set<std::string> connected;     // subscriber node names seen by the connect callback
  };
  std::mutex m_;
  std::vector<std::shared_ptr<Pub>> pubs_;
  bool open_ = false;
};

/// Records that node `full_name` (e.g. "/fel/recorder") lives in this process and has created
/// all its subscriptions (called at the end of each adapter's constructor).
void announceLocal(const std::string& full_name);
bool isLocal(const std::string& full_name);
/// ns + "/" + name, for ns "/" too.
std::string fullName(const std::string& ns, const std::string& name);

inline Vec toVec(const std::vector<double>& v) {
  return v.empty() ? Vec() : Vec(Eigen::Map<const Vec>(v.data(), static_cast<Eigen::Index>(v.size())));
}
inline std::vector<double> toStd(const Vec& v) { return std::vector<double>(v.data(), v.data() + v.size()); }
/// Header stamp of step k: t_k = k Ts (the sim time every node agrees on).
inline ros::Time stampOf(unsigned long long k, double Ts) { return ros::Time(static_cast<double>(k) * Ts); }

/// True when a step's signals left the run (engine.cpp's divergence test).
bool diverged(const Vec& e, const Vec& u, const Vec& y, double bound);

/// A checked plain file name: not empty, no '/', no "..". @throws std::runtime_error otherwise.
void checkPlainName(const std::string& name, const char* what);
/// mkdir -p. @throws std::runtime_error naming the directory.
void makeDirs(const std::string& dir);
/// `path` with a leading "~/" expanded to $HOME.
std::string expandHome(const std::string& path);

/// main() of a node: builds the adapter T(nh, pnh) and spins; a bad parameter (or any error
/// while starting) prints "<node>: error: <message>" and exits with 2, like fel_sim.
template <typename T>
int runNode(int argc, char** argv, const char* name) {
  ros::init(argc, argv, name);
  ros::NodeHandle nh, pnh("~");
  try {
    T node(nh, pnh);
    ros::spin();
  } catch (const std::exception& e) {
    // rosconsole prints FATAL to stderr; the message names the parameter (see readExperiment).
    ROS_FATAL("%s: error: %s", ros::this_node::getName().c_str(), e.what());
    return 2;
  }
  return 0;
}

}  // namespace graph
}  // namespace fel
