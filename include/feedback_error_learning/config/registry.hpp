// SPDX-License-Identifier: BSD-3-Clause
/// @file registry.hpp
/// The block registry: every plant, feedback controller, reference channel and learning law
/// registers a factory under its YAML `type` (or law id) with one call in its domain's file in
/// src/config/blocks/ (plants.cpp, controllers.cpp, references.cpp, laws.cpp, linear_laws.cpp,
/// neural_laws.cpp), so a new block adds code there and touches no switch statement
/// (doc/extending.md).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/laws/learning_law.hpp"
#include "feedback_error_learning/core/laws/prefilter.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/references/reference.hpp"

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
};

using PlantFactory = std::function<std::unique_ptr<Plant>(const ConfigNode&)>;
using ControllerFactory =
    std::function<std::unique_ptr<FeedbackController>(const ConfigNode&, double Ts, int channels)>;
using ReferenceFactory = std::function<std::unique_ptr<ReferenceChannel>(const ConfigNode&)>;
using LawFactory = std::function<std::unique_ptr<LearningLaw>(const ConfigNode&, const LawContext&)>;

/// Registration (call from a static initializer in the block's file under src/config/blocks/).
bool registerPlant(const std::string& type, PlantFactory f);
bool registerController(const std::string& type, ControllerFactory f);
bool registerReference(const std::string& type, ReferenceFactory f);
bool registerLaw(const std::string& id, LawFactory f);
std::vector<std::string> plantTypes();
std::vector<std::string> controllerTypes();
std::vector<std::string> referenceTypes();
std::vector<std::string> lawIds();

/// The factory registered under the string at `type_node`. @throws ConfigError at that node
/// ("unknown plant type 'x' (expected one of: ...)"), also when two blocks registered the name.
const PlantFactory& plantFactory(const ConfigNode& type_node);
const ControllerFactory& controllerFactory(const ConfigNode& type_node);
const ReferenceFactory& referenceFactory(const ConfigNode& type_node);
const LawFactory& lawFactory(const ConfigNode& id_node);

/// "a, b, c".
std::string joinNames(const std::vector<std::string>& v);

}  // namespace config
}  // namespace fel
