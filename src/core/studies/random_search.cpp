// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/studies/random_search.hpp"

#include <cmath>
#include <sstream>

namespace fel {
namespace search {

TransferFunction thesisFeedback() {
  // K_p + K_d s/(tau s + 1) with K_p = K_d = 0.5, tau = 0.01.
  return TransferFunction(Polynomial({0.5 * 0.01 + 0.5, 0.5}), Polynomial({0.01, 1.0}));
}

bool routhHurwitz(const Polynomial& p) {
  if (p.isZero()) return false;
  std::vector<double> c = p.coeffs();  // descending
  const size_t n = c.size() - 1;
  if (n == 0) return true;  // a nonzero constant has no roots
  if (c[0] < 0)
    for (double& x : c) x = -x;
  // Necessary condition: all coefficients positive.
  for (double x : c)
    if (!(x > 0.0)) return false;
  // Routh array: rows r0 = c0, c2, c4, ...; r1 = c1, c3, ...
  std::vector<double> r0, r1;
  for (size_t i = 0; i <= n; i += 2) r0.push_back(c[i]);
  for (size_t i = 1; i <= n; i += 2) r1.push_back(c[i]);
  for (size_t row = 1; row <= n; ++row) {
    if (!(r1.empty() ? false : r1[0] > 0.0)) return false;
    std::vector<double> r2;
    for (size_t j = 0; j + 1 < r0.size(); ++j) {
      const double b = j + 1 < r1.size() ? r1[j + 1] : 0.0;
      r2.push_back((r1[0] * r0[j + 1] - r0[0] * b) / r1[0]);
    }
    r0 = std::move(r1);
    r1 = std::move(r2);
    if (r1.empty()) return row == n;  // the last row (s^0) was r0
  }
  return true;
}

bool satisfiesSelection(const RandomPlant& p, const TransferFunction& K) {
  if (p.a2 == 0.0 || p.b1 == 0.0) return false;
  // Minimum phase: the zero -b0/b1 lies in the open left half plane, i.e. b0/b1 > 0.
  if (!(p.b0 / p.b1 > 0.0)) return false;
  const Polynomial cl = p.den() * K.den() + p.num() * K.num();
  return routhHurwitz(cl);
}

double PortableUniform::next(double lo, double hi) {
  const double u = static_cast<double>(gen_() >> 11) * 0x1.0p-53;  // [0, 1), 53 random bits
  return lo + (hi - lo) * u;
}

std::vector<RandomPlant> generatePlants(int n, std::uint64_t seed, const GenerationParams& g,
                                        unsigned long long* draws) {
  require(n >= 0, "random_search.generate: the number of plants must be >= 0");
  require(g.lo < g.hi, "random_search.generate: the coefficient range needs lo < hi");
  PortableUniform rng(seed);
  const double scale = g.decimals >= 0 ? std::pow(10.0, g.decimals) : 0.0;
  auto draw = [&] {
    const double v = rng.next(g.lo, g.hi);
    return g.decimals >= 0 ? std::round(v * scale) / scale : v;
  };
  std::vector<RandomPlant> out;
  unsigned long long k = 0;
  while (static_cast<int>(out.size()) < n) {
    require(k < g.max_draws, "random_search.generate: no " + std::to_string(n) +
                                 " plants satisfy the selection rule within " +
                                 std::to_string(g.max_draws) + " draws");
    RandomPlant p;
    // Order of the draw = the order of the tables' V = [a2, a1, a0, b1, b0].
    p.a2 = draw();
    p.a1 = draw();
    p.a0 = draw();
    p.b1 = draw();
    p.b0 = draw();
    ++k;
    if (satisfiesSelection(p, g.K)) out.push_back(p);
  }
  if (draws) *draws = k;
  return out;
}

void SuccessRule::validate() const {
  require(window > 0.0 && std::isfinite(window), "success rule: window must be > 0 [s]");
  require(rms_max > 0.0, "success rule: rms_max must be > 0");
  require(ratio > 0.0, "success rule: ratio must be > 0");
  require(floor >= 0.0, "success rule: floor must be >= 0");
  require(peak_max > 0.0, "success rule: peak_max must be > 0");
}

FailureCause SuccessRule::cause(const RunMetrics& m) const {
  if (m.diverged || !std::isfinite(m.l2) || !std::isfinite(m.final_rms)) return FailureCause::kDiverged;
  if (m.max_abs > peak_max) return FailureCause::kBlewUp;  // a blow-up, even if it recovers
  if (!(m.final_rms < rms_max)) return FailureCause::kNotConverged;
  if (m.final_rms < floor) return FailureCause::kNone;
  return m.final_rms <= ratio * m.mid_rms ? FailureCause::kNone : FailureCause::kNotConverged;
}

const char* causeName(FailureCause c) {
  switch (c) {
    case FailureCause::kNone: return "ok";
    case FailureCause::kDiverged: return "diverged";
    case FailureCause::kBlewUp: return "blew_up";
    case FailureCause::kNotConverged: return "not_converged";
  }
  return "?";
}

FailureCause parseCause(const std::string& text) {
  for (FailureCause c : {FailureCause::kNone, FailureCause::kDiverged, FailureCause::kBlewUp,
                         FailureCause::kNotConverged})
    if (text == causeName(c)) return c;
  throw Error("cause", "unknown failure cause '" + text + "' (expected ok, diverged, blew_up or not_converged)");
}

std::string SuccessRule::describe() const {
  std::ostringstream s;
  s << "no divergence, max |e| <= " << peak_max << ", RMS(e) over the last " << window << " s < " << rms_max
    << ", and <= " << ratio << " x RMS(e) over [T/2 - " << window << ", T/2] unless < " << floor;
  return s.str();
}

}  // namespace search
}  // namespace fel
