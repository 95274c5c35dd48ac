// SPDX-License-Identifier: BSD-3-Clause
// YAML of the linear FEL family (`compensator.laws.<id>`): fel_gradient, fel_muramatsu, pit_fel,
// pit_fel_improved, vfel. Keys and defaults: doc/configuration.md ("compensator").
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
//   g_structure: pit_fel_improved: tied (G = I_m ⊗ Ḡ, Sec. 4.2; default) | full (m x m nu)
#include <vector>

#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/laws/linear/fel_gradient.hpp"
#include "feedback_error_learning/core/laws/linear/fel_muramatsu.hpp"
#include "feedback_error_learning/core/laws/linear/pit_fel.hpp"
#include "feedback_error_learning/core/laws/linear/pit_fel_improved.hpp"
#include "feedback_error_learning/core/laws/linear/vfel.hpp"

namespace fel {
namespace config {
namespace {

LinearFelParams parseCommon(const ConfigNode& n, const std::vector<std::string>& allowed) {
  n.allowKeys(allowed);
  LinearFelParams p;
  AdaptationGain::Params& g = p.gain;
  if (n.has("gain")) g.type = n.wrap([&] { return parseGainType(n["gain"].asString()); });
  g.alpha = n.get("alpha", g.alpha);
  g.sigma = n.get("sigma", g.sigma);
  g.lambda = n.get("lambda", g.lambda);
  if (g.type == GainType::kFixed && !n.has("alpha") && n.has("gain"))
    n.fail("gain: fixed needs 'alpha'");
  if (g.type != GainType::kFixed && !n.has("sigma")) n.fail("gain: " + gainTypeName(g.type) + " needs 'sigma'");
  if (g.type == GainType::kForgetting && !n.has("lambda")) n.fail("gain: forgetting needs 'lambda' [1/s]");
  g.resync_steps = n.get("resync_steps", g.resync_steps);
  if (g.resync_steps < 1) n["resync_steps"].fail("must be >= 1");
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
  p.block_b = n.get("block_b", p.block_b);
  p.regressor_hold = parseHold(n.optional("regressor_hold"), p.regressor_hold);
  if (n.has("g_structure")) p.g_tied = n["g_structure"].asEnum({"tied", "full"}) == "tied";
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
  if (p.gain.type != GainType::kFixed) n["gain"].fail("Muramatsu–Watanabe (9) is simulated with a fixed gain only");
  if (!n.has("alpha")) n.fail("missing 'alpha'");
  return std::make_unique<FelMuramatsuLaw>(p, pre(c), c.inputs, c.Ts);
}

std::unique_ptr<LearningLaw> makePit(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "f", "nu", "theta0"});
  if (!n.has("alpha")) n.fail("missing 'alpha' (PIT-FEL uses the gradient law (35))");
  return std::make_unique<PitFelLaw>(p, pre(c), c.inputs, c.Ts);
}

std::unique_ptr<LearningLaw> makePitImproved(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "sigma", "lambda", "f", "nu", "ell", "theta0", "block_b",
                                  "regressor_hold", "resync_steps", "g_structure"});
  if (p.gain.type == GainType::kFixed && !n.has("alpha")) n.fail("missing 'alpha' (gain: fixed)");
  return std::make_unique<PitFelImprovedLaw>(p, pre(c), c.inputs, c.Ts, c.plant, c.controller);
}

std::unique_ptr<LearningLaw> makeVfel(const ConfigNode& n, const LawContext& c) {
  const auto p = parseCommon(n, {"gain", "alpha", "sigma", "lambda", "f", "nu", "ell", "theta0", "rho_bar", "regressor_hold", "resync_steps"});
  if (p.gain.type == GainType::kFixed && !n.has("alpha")) n.fail("missing 'alpha' (gain: fixed)");
  return std::make_unique<VfelLaw>(p, pre(c), c.inputs, c.Ts);
}

const bool kRegistered =
    registerLaw("fel_gradient", makeGradient) && registerLaw("fel_muramatsu", makeMuramatsu) &&
    registerLaw("pit_fel", makePit) && registerLaw("pit_fel_improved", makePitImproved) &&
    registerLaw("vfel", makeVfel);

}  // namespace
}  // namespace config
}  // namespace fel
