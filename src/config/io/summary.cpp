// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/summary.hpp"

#include "feedback_error_learning/config/io/json.hpp"

namespace fel {
namespace config {

nlohmann::json summaryJson(const std::string& experiment, const SimulationResult& r,
                           const YAML::Node& config, double wall_seconds) {
  nlohmann::json j;
  j["experiment"] = experiment;
  j["diverged"] = r.diverged;
  j["diverged_at"] = r.diverged ? nlohmann::json(r.diverged_at) : nlohmann::json(nullptr);
  j["steps"] = r.steps;
  j["wall_seconds"] = wall_seconds;
  nlohmann::json m = nlohmann::json::object();
  // An absent metric (its window held no sample of the run) is null, with the reason beside.
  nlohmann::json notes = nlohmann::json::object();
  for (const auto& kv : r.metrics) {
    const auto note = r.metric_notes.find(kv.first);
    m[kv.first] = note != r.metric_notes.end() ? nlohmann::json(nullptr) : numberJson(kv.second);
    if (note != r.metric_notes.end()) notes[kv.first] = note->second;
  }
  j["metrics"] = m;
  j["metric_notes"] = notes;
  nlohmann::json st;
  st["law"] = r.final_status.law;
  st["gain_type"] = r.final_status.gain_type;
  st["learning_enabled"] = r.final_status.learning_enabled;
  st["updates"] = r.final_status.updates;
  st["theta"] = matrixJson(r.final_status.theta);
  j["final_status"] = st;
  if (!r.solver.stepper.empty()) {
    // simulation.integrator: continuous: the solver's work.
    nlohmann::json so;
    so["stepper"] = r.solver.stepper;
    so["steps"] = r.solver.steps;
    so["rhs_evaluations"] = r.solver.rhs_evaluations;
    so["jacobians"] = r.solver.jacobians;
    so["segments"] = r.solver.segments;
    so["fastest_mode"] = r.solver.fastest_mode;
    j["solver"] = so;
  }
  nlohmann::json trips = nlohmann::json::array();
  for (const auto& t : r.guard_trips)
    trips.push_back({{"step", t.step}, {"t", t.t}, {"law", t.law}, {"cause", t.cause}});
  j["guard_trips"] = trips;
  j["config"] = yamlToJson(config);
  return j;
}

}  // namespace config
}  // namespace fel
