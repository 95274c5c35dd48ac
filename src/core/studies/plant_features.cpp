// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/studies/plant_features.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>

namespace fel {
namespace search {

const char* poleClassName(PoleClass c) {
  switch (c) {
    case PoleClass::kStableReal: return "stable_real";
    case PoleClass::kStableComplex: return "stable_complex";
    case PoleClass::kUnstableReal: return "unstable_real";
    case PoleClass::kUnstableComplex: return "unstable_complex";
  }
  return "?";
}

PoleClass parsePoleClass(const std::string& text) {
  for (PoleClass c : {PoleClass::kStableReal, PoleClass::kStableComplex, PoleClass::kUnstableReal,
                      PoleClass::kUnstableComplex})
    if (text == poleClassName(c)) return c;
  throw Error("poles", "unknown pole class '" + text +
                           "' (expected stable_real, stable_complex, unstable_real or unstable_complex)");
}

PlantFeatures plantFeatures(const RandomPlant& p, const TransferFunction& K) {
  require(p.a2 != 0.0, "plantFeatures: the plant needs a2 != 0 (order 2)");
  PlantFeatures f;
  // Both roots of a2 s^2 + a1 s + a0 in Re s < 0 iff a1/a2 > 0 and a0/a2 > 0 (Routh, order 2).
  const bool stable = p.a1 / p.a2 > 0.0 && p.a0 / p.a2 > 0.0;
  const bool complex = p.a1 * p.a1 < 4.0 * p.a2 * p.a0;
  f.poles = stable ? (complex ? PoleClass::kStableComplex : PoleClass::kStableReal)
                   : (complex ? PoleClass::kUnstableComplex : PoleClass::kUnstableReal);
  f.zero = p.b1 != 0.0 ? -p.b0 / p.b1 : -std::numeric_limits<double>::infinity();
  f.b1_over_a2 = p.b1 / p.a2;
  const Polynomial cl = p.den() * K.den() + p.num() * K.num();
  for (const auto& r : cl.roots()) f.loop_pole = std::max(f.loop_pole, std::abs(r));
  return f;
}

}  // namespace search
}  // namespace fel
