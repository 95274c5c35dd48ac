// SPDX-License-Identifier: BSD-3-Clause
/// @file control_logic.hpp
/// What the rviz control panel (fel_rviz/Control) asks the compensator, without Qt or ROS (so
/// that it is unit-tested): it turns a button into a request for one of the compensator's
/// services, refuses locally what the service would refuse anyway (a law that is not
/// configured, a file name with a path), and words each answer for the panel's log.
#pragma once

#include <string>
#include <vector>

namespace fel {
namespace rviz_plugin {

/// One call of a compensator service (relative to the experiment's namespace).
struct ServiceRequest {
  enum class Kind { kSetLaw, kSetLearning, kReset, kSave, kLoad } kind = Kind::kSetLaw;
  std::string service;  ///< "compensator/set_learning_law", ...
  std::string law;      ///< kSetLaw
  bool reset = false;   ///< kSetLaw: start the law from its initial parameters
  bool enable = true;   ///< kSetLearning
  std::string name;     ///< kSave / kLoad: plain file name
};

/// A service's answer (the fields the panel shows).
struct ServiceAnswer {
  bool called = false;   ///< false: the service could not be reached (message says why)
  bool success = false;
  std::string message;
  std::string active_law;            ///< set_learning_law
  unsigned long long effective_step = 0;
  std::string path;                  ///< save / load
};

class ControlLogic {
 public:
  /// The laws configured under compensator.laws (fb_only is always there).
  void setLaws(std::vector<std::string> laws);
  const std::vector<std::string>& laws() const { return laws_; }
  /// false (and `refusal` says why) when `law` is not configured.
  bool switchLaw(const std::string& law, bool reset, ServiceRequest& req, std::string& refusal) const;
  ServiceRequest setLearning(bool enable) const;
  ServiceRequest resetLaw() const;
  /// false (and `refusal`) unless `name` is a plain file name (no '/', not '..', not empty).
  bool save(const std::string& name, ServiceRequest& req, std::string& refusal) const;
  bool load(const std::string& name, ServiceRequest& req, std::string& refusal) const;
  /// One line for the panel's log: "set_learning_law pit_fel: OK: law pit_fel from step 1200".
  static std::string describe(const ServiceRequest& req, const ServiceAnswer& a);

 private:
  std::vector<std::string> laws_{"fb_only"};
};

/// The law ids among the keys of the compensator.laws map plus fb_only, sorted.
std::vector<std::string> configuredLaws(const std::vector<std::string>& keys);

}  // namespace rviz_plugin
}  // namespace fel
