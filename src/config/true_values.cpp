// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/true_values.hpp"

namespace fel {
namespace config {

TfMatrix linearPlantModel(const Experiment& ex) {
  const ConfigNode pc(ex.yaml["plant"], "plant");
  if (pc.has("tf")) return parseTfMatrix(pc["tf"]);
  if (const auto* lti = dynamic_cast<const LtiPlant*>(ex.plant.get())) return ssToTf(lti->params().ss);
  const std::string type = pc["type"].asString();
  if (type == "model_car") {
    // Linearisation (41)-(45): x0' = (v/l) u, x1' = v x0, y = x1  =>  P = (v^2/l) / s^2.
    const double v = pc.get("v", 1.5), l = pc.get("l", 0.25);  // the plant's defaults
    return TfMatrix(TransferFunction(Polynomial::constant(v * v / l), Polynomial({1.0, 0.0, 0.0})));
  }
  if (type == "coupled_carts") {
    const double m1 = pc.get("m1", 0.5), m2 = pc.get("m2", 0.3), k = pc.get("k", 0.5),
                 d = pc.get("d", 0.1);  // the plant's defaults
    StateSpace ss;  // (49)-(50), x = [y1, y1', y2, y2']
    ss.A = Mat::Zero(4, 4);
    ss.A << 0, 1, 0, 0, -k / m1, -d / m1, k / m1, d / m1, 0, 0, 0, 1, k / m2, d / m2, -k / m2, -d / m2;
    ss.B = Mat::Zero(4, 2);
    ss.B(1, 0) = 1.0 / m1;
    ss.B(3, 1) = 1.0 / m2;
    ss.C = Mat::Zero(2, 4);
    ss.C(0, 0) = 1.0;
    ss.C(1, 2) = 1.0;
    ss.D = Mat::Zero(2, 2);
    return ssToTf(ss);
  }
  pc["type"].fail("no linear model for plant type '" + type + "' (true values need an LTI model)");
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
