// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/true_values.hpp"

#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/core/controllers/lti_controller.hpp"
#include "feedback_error_learning/core/plants/lti_plant.hpp"
#include "feedback_error_learning/core/plants/measurement_noise.hpp"
#include "feedback_error_learning/core/plants/model_car.hpp"
#include "feedback_error_learning/core/plants/parametric_lti_plant.hpp"

namespace fel {
namespace config {

TfMatrix linearPlantModel(const Experiment& ex) {
  const ConfigNode pc(ex.yaml["plant"], "plant");
  if (pc.has("tf")) return parseTfMatrix(pc["tf"]);  // the transfer matrix as written
  const Plant* plant = &withoutMeasurementNoise(*ex.plant);  // the model, not the sensor
  if (const auto* lti = dynamic_cast<const LtiPlant*>(plant)) return ssToTf(lti->params().ss);
  // The parametric LTI plants (coupled carts, two-inertia system) give their own model.
  if (const auto* par = dynamic_cast<const ParametricLtiPlant*>(plant)) return ssToTf(par->model());
  if (const auto* car = dynamic_cast<const ModelCarPlant*>(plant)) {
    // Linearisation (41)-(45): x0' = (v/l) u, x1' = v x0, y = x1  =>  P = (v^2/l) / s^2.
    const double v = car->params().v, l = car->params().l;
    return TfMatrix(TransferFunction(Polynomial::constant(v * v / l), Polynomial({1.0, 0.0, 0.0})));
  }
  pc["type"].fail("no linear model for plant type '" + ex.plant->type() + "' (true values need an LTI model)");
}

TfMatrix controllerModel(const Experiment& ex) {
  const auto* c = dynamic_cast<const LtiController*>(ex.controller.get());
  if (c == nullptr)
    ConfigNode(ex.yaml["feedback_controller"], "feedback_controller").fail("true values need an LTI controller");
  return c->params().K;
}

InverseModel inverseModelFor(const Experiment& ex, const LinearFelLaw& law) {
  const TfMatrix P = linearPlantModel(ex);
  if (law.id() == "vfel") return closedLoopInverseModel(P, controllerModel(ex));
  return ConfigNode(ex.yaml["plant"], "plant").wrap([&] { return plantInverseModel(P); });
}

std::vector<TrueValueReport> trueValuesFor(const Experiment& ex, const std::string& only) {
  std::vector<TrueValueReport> out;
  Compensator comp = ex.compensator;
  for (const auto& id : comp.lawIds()) {
    if (!only.empty() && id != only) continue;
    const auto* law = dynamic_cast<const LinearFelLaw*>(&comp.law(id));
    if (law == nullptr) continue;
    TrueValueReport r;
    r.law = id;
    r.target = id == "vfel" ? "P~^-1 W" : "P^-1 W";
    r.labels = law->columnLabels();
    const InverseModel inv = inverseModelFor(ex, *law);
    r.values = law->trueValues(inv);
    r.identity_error = law->identityError(r.values.theta, inv);
    r.num_parameters = law->numParameters();
    out.push_back(r);
  }
  if (!only.empty() && out.empty())
    ConfigNode(ex.yaml["compensator"], "compensator.laws").fail("no linear FEL law '" + only + "' configured");
  return out;
}

}  // namespace config
}  // namespace fel
