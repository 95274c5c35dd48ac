// SPDX-License-Identifier: BSD-3-Clause
/// @file plant_features.hpp
/// Features of a random-search plant P(s) = (b1 s + b0)/(a2 s^2 + a1 s + a0) against which a
/// study's failures are analysed: the class of its open-loop poles, its zero, its
/// high-frequency gain b1/a2, and the stiffness of the loop with K_fb (its fastest pole).
#pragma once

#include <string>

#include "feedback_error_learning/core/studies/random_search.hpp"

namespace fel {
namespace search {

/// Open-loop pole classes (the roots of a2 s^2 + a1 s + a0).
enum class PoleClass { kStableReal, kStableComplex, kUnstableReal, kUnstableComplex };
/// "stable_real", "stable_complex", "unstable_real", "unstable_complex" (the CSV's `poles`).
const char* poleClassName(PoleClass c);
/// The inverse of poleClassName. @throws Error naming the text otherwise.
PoleClass parsePoleClass(const std::string& text);

struct PlantFeatures {
  /// Stable: both poles in Re s < 0 (a1/a2 > 0 and a0/a2 > 0); complex: a1^2 < 4 a2 a0.
  /// A pole on the imaginary axis counts as unstable.
  PoleClass poles = PoleClass::kStableReal;
  double zero = 0.0;        ///< the zero -b0/b1 [rad/s] (< 0 for the search's plants; -inf if b1 = 0)
  double b1_over_a2 = 0.0;  ///< the high-frequency gain of P (s P(s) as s -> inf)
  /// max |s| over the roots of den(P) den(K) + num(P) num(K), the closed loop with K_fb
  /// [rad/s]: how stiff the loop is, hence how small Ts must be (|s| Ts << 1).
  double loop_pole = 0.0;
};

/// @throws Error if a2 = 0 (not a plant of order 2).
PlantFeatures plantFeatures(const RandomPlant& p, const TransferFunction& K = thesisFeedback());

}  // namespace search
}  // namespace fel
