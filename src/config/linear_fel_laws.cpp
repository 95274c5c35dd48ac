// SPDX-License-Identifier: BSD-3-Clause
// YAML for the linear FEL family (compensator.laws.<id>); see README "Linear FEL laws".
//
// Keys (all laws; each law rejects the keys it does not use):
//   gain:    fixed | variable | forgetting   (gradient laws: fixed only)
//   alpha:   fixed learning rate > 0
//   sigma:   variable gain Z(0) = sigma I, > 0
//   lambda:  forgetting rate [1/s] >= 0
//   f:       FF filter polynomial (descending coefficients, monic Hurwitz); nu = deg f.
//            Required: write [1] for nu = 0.
//   nu:      optional consistency check: must equal deg f
//   ell:     error-model filter polynomial (fel_muramatsu, pit_fel_improved, vfel)
//   theta0:  Theta(0): a matrix (m x kappa) or a number filling it
//   rho_bar: vfel: highest derivative of w fed forward (default: max prefilter degree)
//   block_b: pit_fel_improved: simulate the Block B test loop of Fig. 82
//   regressor_hold: foh | zoh (error-model laws: how y is held in the regressor; default foh)
//   resync_steps: variable / forgetting gain: recompute Theta = B A^-1 by LDLT every N steps
//            (rank-one updates in between; default 1000, 1 = solve every step)
#include <vector>

#include "feedback_error_learning/config/factory.hpp"
#include "feedback_error_learning/core/laws/linear_fel.hpp"

namespace fel {
namespace config {
namespace {

LinearFelParams parseCommon(const ConfigNode& n, const std::vector<std::string>& allowed) {
  n.allowKeys(allowed);
  LinearFelParams p;
  if (n.has("gain")) p.gain = n["gain"].wrap([&] { return parseGainType(n["gain"].asString()); });
  p.alpha = n.get("alpha", p.alpha);
  p.sigma = n.get("sigma", p.sigma);
  p.lambda = n.get("lambda", p.lambda);
  if (p.gain == GainType::kFixed && !n.has("alpha") && n.has("gain"))
    n.fail("gain: fixed needs 'alpha'");
  if (p.gain != GainType::kFixed && !n.has("sigma")) n.fail("gain: " + gainTypeName(p.gain) + " needs 'sigma'");
  if (p.gain == GainType::kForgetting && !n.has("lambda")) n.fail("gain: forgetting needs 'lambda' [1/s]");
  p.f = n["f"].asPolynomial();
  if (n.has("nu") && n["nu"].asInt() != p.f.degree())
    n["nu"].fail("nu = " + std::to_string(n["nu"].asInt()) + " but deg f = " + std::to_string(p.f.degree()));
  if (n.has("ell")) p.ell = n["ell"].asPolynomial();
  if (n.has("ell") && p.ell.isZero()) n["ell"].fail("must be a nonzero polynomial");
  if (n.has("theta0")) p.theta0 = n["theta0"].asMatrix();
  if (n.has("theta0") && p.theta0.cols() == 1 && p.theta0.rows() > 1 && n["theta0"].isSequence() &&
      !n["theta0"].at(0).isSequence())
    p.theta0.transposeInPlace();  // a flat list is one row (SISO)
  if (n.has("rho_bar")) {
    p.rho_bar = n["rho_bar"].asInt();
    if (p.rho_bar < 0) n["rho_bar"].fail("must be >= 0");
  }
  p.block_b = n.get("block_b", false);
  p.resync_steps = n.get("resync_steps", p.resync_steps);
  if (p.resync_steps < 1) n["resync_steps"].fail("must be >= 1");
  if (n.has("regressor_hold")) {
    const std::string h = n["regressor_hold"].asString();
    if (h == "foh") p.regressor_hold = LinearFelParams::Hold::kFoh;
    else if (h == "zoh") p.regressor_hold = LinearFelParams::Hold::kZoh;
    else n["regressor_hold"].fail("must be foh or zoh, got '" + h + "'");
  }
  return p;
}

const Prefilter::Params& pre(const LawContext& c) {
  require(c.prefilter != nullptr, "compensator: no prefilter");
  return c.prefilter->params();
}

std::unique_ptr<LearningLaw> makeGradient(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "f", "nu", "theta0"});
  if (!n.has("alpha")) n.fail("missing 'alpha' (the gradient law (4) has a fixed gain)");
  return std::make_unique<FelGradientLaw>(p, pre(c), c.inputs, c.Ts);
}

std::unique_ptr<LearningLaw> makeMuramatsu(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "f", "nu", "ell", "theta0", "regressor_hold"});
  if (p.gain != GainType::kFixed) n["gain"].fail("Muramatsu–Watanabe (9) is simulated with a fixed gain only");
  if (!n.has("alpha")) n.fail("missing 'alpha'");
  return std::make_unique<FelMuramatsuLaw>(p, pre(c), c.inputs, c.Ts);
}

std::unique_ptr<LearningLaw> makePit(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "f", "nu", "theta0"});
  if (!n.has("alpha")) n.fail("missing 'alpha' (PIT-FEL uses the gradient law (35))");
  return std::make_unique<PitFelLaw>(p, pre(c), c.inputs, c.Ts);
}

std::unique_ptr<LearningLaw> makePitImproved(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "sigma", "lambda", "f", "nu", "ell", "theta0", "block_b", "regressor_hold", "resync_steps"});
  if (p.gain == GainType::kFixed && !n.has("alpha")) n.fail("missing 'alpha' (gain: fixed)");
  return std::make_unique<PitFelImprovedLaw>(p, pre(c), c.inputs, c.Ts, c.plant, c.controller);
}

std::unique_ptr<LearningLaw> makeVfel(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "sigma", "lambda", "f", "nu", "ell", "theta0", "rho_bar", "regressor_hold", "resync_steps"});
  if (p.gain == GainType::kFixed && !n.has("alpha")) n.fail("missing 'alpha' (gain: fixed)");
  return std::make_unique<VfelLaw>(p, pre(c), c.inputs, c.Ts);
}

}  // namespace

// Referenced from the fel_sim true-params tool so that the linker keeps this object file.
extern const bool kLinearFelLawsRegistered;
const bool kLinearFelLawsRegistered =
    registerLaw("fel_gradient", makeGradient) && registerLaw("fel_muramatsu", makeMuramatsu) &&
    registerLaw("pit_fel", makePit) && registerLaw("pit_fel_improved", makePitImproved) &&
    registerLaw("vfel", makeVfel);

}  // namespace config
}  // namespace fel

// ---------------------------------------------------------------------------------------------
// References of the Noguchi experiments: multisine (Sec. 3.3 PE run) and square (Sec. 5.5).
// ---------------------------------------------------------------------------------------------
#include "feedback_error_learning/core/laws/fel_references.hpp"

namespace fel {
namespace config {
namespace {

double frequencyOf(const ConfigNode& n) {
  if (n.has("frequency") && n.has("period")) n.fail("give 'frequency' [Hz] or 'period' [s], not both");
  if (n.has("period")) {
    const double T = n["period"].asDouble();
    if (T <= 0) n["period"].fail("must be > 0 [s]");
    return 1.0 / T;
  }
  return n["frequency"].asDouble();
}

std::unique_ptr<ReferenceChannel> makeMultisine(const ConfigNode& n) {
  n.allowKeys({"type", "components", "offset"});
  MultisineReference::Params p;
  const ConfigNode c = n["components"];
  if (!c.isSequence() || c.size() == 0) c.fail("expected a non-empty list of {amplitude, period|frequency, phase}");
  for (size_t i = 0; i < c.size(); ++i) {
    const ConfigNode ci = c.at(i);
    ci.allowKeys({"amplitude", "frequency", "period", "phase"});
    MultisineReference::Component k;
    k.amplitude = ci.get("amplitude", 1.0);
    k.frequency = frequencyOf(ci);
    k.phase = ci.get("phase", 0.0);
    p.components.push_back(k);
  }
  p.offset = n.get("offset", 0.0);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new MultisineReference(p)); });
}

std::unique_ptr<ReferenceChannel> makeSquare(const ConfigNode& n) {
  n.allowKeys({"type", "amplitude", "period", "duty", "offset", "delay"});
  SquareReference::Params p;
  p.amplitude = n.get("amplitude", 1.0);
  p.period = n["period"].asDouble();
  p.duty = n.get("duty", 0.5);
  p.offset = n.get("offset", 0.0);
  p.delay = n.get("delay", 0.0);
  return n.wrap([&] { return std::unique_ptr<ReferenceChannel>(new SquareReference(p)); });
}

}  // namespace

extern const bool kFelReferencesRegistered;
const bool kFelReferencesRegistered =
    registerReference("multisine", makeMultisine) && registerReference("square", makeSquare);

}  // namespace config
}  // namespace fel
