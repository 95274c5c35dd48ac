// SPDX-License-Identifier: BSD-3-Clause
/// @file true_values.hpp
/// True parameters Theta_0 of the linear FEL laws of an experiment (Noguchi 2011: Ch. 3,
/// Lemma 3.1; Ch. 4, eqs. (53)-(60) and Appendix D; Ch. 5, Lemma 5.1; printed values only in
/// eqs. (37), (92), (94)) and the transfer-function identity check: the learned FF at frozen
/// Theta equals P^{-1} W (FEL laws) or P~^{-1} W (VFEL, P~ = (I + P K)^{-1} P K).
#pragma once

#include <string>
#include <vector>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace fel {
namespace config {

/// The (linearised) plant model of an experiment as a TF matrix: plant.tf when given, else the
/// state space of an LTI plant. @throws ConfigError for plants without a linear model.
TfMatrix linearPlantModel(const Experiment& ex);
/// The feedback controller K_fb(s). @throws ConfigError for a non-LTI controller.
TfMatrix controllerModel(const Experiment& ex);
/// The inverse the law must learn: P^{-1} (FEL laws) or P~^{-1} (vfel).
InverseModel inverseModelFor(const Experiment& ex, const LinearFelLaw& law);

struct TrueValueReport {
  std::string law;
  std::string target;              ///< "P^-1 W" or "P~^-1 W"
  std::vector<std::string> labels; ///< Theta columns
  TrueValues values;               ///< Theta_0 (min-norm when not unique)
  double identity_error = 0.0;     ///< identity check at Theta_0
  int num_parameters = 0;
};

/// One report per configured linear FEL law (or only `law` when not empty).
std::vector<TrueValueReport> trueValuesFor(const Experiment& ex, const std::string& law = "");

}  // namespace config
}  // namespace fel
