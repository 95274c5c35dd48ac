// SPDX-License-Identifier: BSD-3-Clause
/// @file factory.hpp
/// Experiment YAML -> core blocks. The top-level keys are the node names (plant, reference,
/// feedback_controller, compensator, recorder) plus simulation (DESIGN §5). Each section is
/// parsed by the registered factory of its `type`; plants, controllers, reference channels and
/// learning laws register themselves (see registerPlant & co.), so a new block adds a file and
/// touches no switch statement.
#pragma once

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/core/engine.hpp"
#include "feedback_error_learning/core/transfer_function.hpp"

namespace fel {
namespace config {

/// What a law factory knows about the loop it is built for.
struct LawContext {
  double Ts = 1e-3;
  int channels = 1;          ///< reference / plant output channels m
  int inputs = 1;            ///< plant inputs
  const Prefilter* prefilter = nullptr;
  const Plant* plant = nullptr;                 ///< for laws that need e.g. true values
  const FeedbackController* controller = nullptr;
  const Reference* reference = nullptr;
  ConfigNode plant_cfg, controller_cfg, reference_cfg;  ///< the raw sections
};

using PlantFactory = std::function<std::unique_ptr<Plant>(const ConfigNode&)>;
using ControllerFactory =
    std::function<std::unique_ptr<FeedbackController>(const ConfigNode&, double Ts, int channels)>;
using ReferenceFactory = std::function<std::unique_ptr<ReferenceChannel>(const ConfigNode&)>;
using LawFactory = std::function<std::unique_ptr<LearningLaw>(const ConfigNode&, const LawContext&)>;

/// Registration (call from a static initializer in the file that implements the block).
bool registerPlant(const std::string& type, PlantFactory f);
bool registerController(const std::string& type, ControllerFactory f);
bool registerReference(const std::string& type, ReferenceFactory f);
bool registerLaw(const std::string& id, LawFactory f);
std::vector<std::string> plantTypes();
std::vector<std::string> controllerTypes();
std::vector<std::string> referenceTypes();
std::vector<std::string> lawIds();

/// Shared parsers.
TransferFunction parseTf(const ConfigNode& n);  ///< {num: [...], den: [...]} or a number
/// A TF matrix: a SISO spec, {diag: [spec, ...]} or a list of rows of specs. A SISO spec with
/// `broadcast` > 1 becomes the diagonal broadcast x broadcast matrix.
TfMatrix parseTfMatrix(const ConfigNode& n, int broadcast = 1);
StateSpace parseSs(const ConfigNode& n);        ///< {A, B, C, D?}
Integrator parseIntegrator(const ConfigNode& n);
/// `discretization: zoh | foh` of a controller (absent: zoh).
Hold parseHold(const ConfigNode& n);

std::unique_ptr<Plant> makePlant(const ConfigNode& n);
std::unique_ptr<FeedbackController> makeController(const ConfigNode& n, double Ts, int channels);
Reference makeReference(const ConfigNode& n);
Compensator makeCompensator(const ConfigNode& n, const LawContext& ctx);
SimulationParams makeSimulationParams(const ConfigNode& n);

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
