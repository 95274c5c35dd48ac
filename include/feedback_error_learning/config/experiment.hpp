// SPDX-License-Identifier: BSD-3-Clause
/// @file experiment.hpp
/// Experiment YAML -> core blocks (DESIGN §5): the top-level keys are the node names (plant,
/// reference, feedback_controller, compensator, recorder) plus simulation. Each section is built
/// by the registered factory of its `type` (registry.hpp). fel_sim and every ROS node build
/// their sections with these functions, so a bad key is reported the same way everywhere.
#pragma once

#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>

#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/laws/compensator.hpp"
#include "feedback_error_learning/core/sim/engine.hpp"

namespace fel {
namespace config {

/// The `plant` section, with its generic `disturbance`.
std::unique_ptr<Plant> makePlant(const ConfigNode& n);
/// The `feedback_controller` section for `channels` loop channels (optionally wrapped by a
/// `disturbance_observer`).
std::unique_ptr<FeedbackController> makeController(const ConfigNode& n, double Ts, int channels);
/// makeController for `plant`, checking that the controller maps the plant's outputs to its
/// inputs. @throws ConfigError at `n` otherwise.
std::unique_ptr<FeedbackController> makeControllerFor(const ConfigNode& n, double Ts, const Plant& plant);
/// The `reference` section: one channel, or `channels: [...]`.
Reference makeReference(const ConfigNode& n);
Compensator makeCompensator(const ConfigNode& n, const LawContext& ctx);
SimulationParams makeSimulationParams(const ConfigNode& n);
/// `simulation.decimation` (>= 1; default 1).
int parseDecimation(const ConfigNode& simulation);
/// Scheduled events must name things that exist: plant parameters of `plant` (value in range)
/// and, when `compensator` / `controller` are given, configured laws and the laws' and the
/// controller's run-time gains (value accepted by their validation, on a copy). Checked at
/// load time, not at t. @throws ConfigError naming simulation.events[i].
void checkEvents(const ConfigNode& simulation, const SimulationParams& sim, const Plant& plant,
                 const Compensator* compensator = nullptr, const FeedbackController* controller = nullptr);

/// The simulation.events entry of an event (the form makeSimulationParams parses), with t
/// written so that it reads back to the same step; `source` (optional) says who made it (e.g.
/// dynamic_reconfigure). The recorder appends the live changes of a ROS run this way.
YAML::Node eventYaml(const ScheduledEvent& e, const std::string& source = "");

/// A whole experiment, parsed and validated before anything runs.
struct Experiment {
  std::string name;
  YAML::Node yaml;  ///< the resolved configuration (after overrides)
  SimulationParams sim;
  std::string mode = "lockstep";
  int decimation = 1;
  std::unique_ptr<Plant> plant;
  Reference reference;
  std::unique_ptr<FeedbackController> controller;
  Compensator compensator;
  /// A fresh Simulation over copies of the blocks (the Experiment stays reusable).
  Simulation makeSimulation() const;
};

/// @throws ConfigError naming the key on any bad key or value.
Experiment loadExperiment(const YAML::Node& root, const std::string& name);

}  // namespace config
}  // namespace fel
