// SPDX-License-Identifier: BSD-3-Clause
/// @file reconfigure_server.hpp
/// A dynamic_reconfigure server whose parameter set is built at run time: the active law's
/// learning gains (which change with the law) and the feedback controller's gains, with the
/// ranges of the blocks' own validation (TunableGain). It speaks dynamic_reconfigure's protocol
/// — the `set_parameters` service (dynamic_reconfigure/Reconfigure) and the latched
/// `parameter_descriptions` / `parameter_updates` topics under its namespace — so
/// `dynamic_reconfigure.client`, `rosrun dynamic_reconfigure dynparam` and rqt_reconfigure talk
/// to it as to any other server.
///
/// Why not a .cfg file and dynamic_reconfigure::Server<T>: a .cfg fixes the parameters at
/// build time, while here they depend on the law and the controller of the experiment (and
/// change when the law is switched); and Server<T> clamps an out-of-range value silently, while
/// a refused value must leave the gain unchanged and say why. (Code generation from a .cfg does
/// work with Debian's dynamic_reconfigure 1.7.3 in this catkin build: see doc/design.md §7.)
///
/// Every request is answered with the configuration in force afterwards; the read-only string
/// parameter `status` says what was applied, from which step, or why it was refused.
#pragma once

#include <dynamic_reconfigure/Config.h>
#include <dynamic_reconfigure/Reconfigure.h>
#include <ros/ros.h>

#include <functional>
#include <map>
#include <mutex>
#include <string>
#include <vector>

#include "feedback_error_learning/core/tunable.hpp"

namespace fel {
namespace graph {

class ReconfigureServer {
 public:
  /// A parameter: a double (or int, `range.integer`) gain, or a bool (learning on/off).
  struct Param {
    std::string name;
    enum class Type { kDouble, kInt, kBool } type = Type::kDouble;
    double value = 0.0;  ///< bools: 0 / 1
    GainRange range;
    std::string description;
    static Param gain(const TunableGain& g);
  };
  /// Handles the requested changes (name -> value; bools 0 / 1) in the service thread and
  /// returns the status text and the parameters in force afterwards (accepted changes shown
  /// with their new values, also while they wait for their step).
  using Handler = std::function<std::pair<std::string, std::vector<Param>>(const std::map<std::string, double>& changes)>;

  /// Advertises under `nh`'s namespace (e.g. /fel/compensator/learning); the service is served
  /// on `nh`'s callback queue.
  ReconfigureServer(ros::NodeHandle nh, Handler handler);
  /// Publishes the description (when the parameter set changed) and the values in force.
  void publish(const std::vector<Param>& params, const std::string& status);

 private:
  bool onSet(dynamic_reconfigure::Reconfigure::Request& req, dynamic_reconfigure::Reconfigure::Response& res);
  dynamic_reconfigure::Config values(const std::vector<Param>& ps, const std::string& status) const;

  ros::NodeHandle nh_;
  Handler handler_;
  std::mutex m_;  // publish() from the data thread and the service thread
  std::string status_;
  std::vector<std::string> described_;  // names of the last published description
  ros::Publisher descr_pub_, update_pub_;
  ros::ServiceServer srv_;
};

}  // namespace graph
}  // namespace fel
