// SPDX-License-Identifier: BSD-3-Clause
/// @file random_search.hpp
/// The random-plant search of Noguchi 2011 (Secs. 3.5, 4.6, 5.7; Tables 1-13), the ROS-free
/// part: the plant class P(s) = (b1 s + b0)/(a2 s^2 + a1 s + a0), the selection rule, a
/// portable generator that draws plants by the thesis protocol, and the success rule that
/// judges one run (the thesis judged by eye and gives no threshold: the rule is ours,
/// doc/reproduction/random_search.md).
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "feedback_error_learning/core/lti/transfer_function.hpp"

namespace fel {
namespace search {

/// One plant of the thesis's class, P(s) = (b1 s + b0)/(a2 s^2 + a1 s + a0): strictly proper,
/// order 2, relative degree 1 (when a2 != 0 and b1 != 0). Coefficients as in the tables'
/// V = [a2, a1, a0, b1, b0].
struct RandomPlant {
  double a2 = 0.0, a1 = 0.0, a0 = 1.0, b1 = 0.0, b0 = 1.0;
  Polynomial num() const { return Polynomial({b1, b0}); }
  Polynomial den() const { return Polynomial({a2, a1, a0}); }
  TransferFunction tf() const { return TransferFunction(num(), den()); }
  bool operator==(const RandomPlant& o) const {
    return a2 == o.a2 && a1 == o.a1 && a0 == o.a0 && b1 == o.b1 && b0 == o.b0;
  }
};

/// The search's fixed feedback controller K_fb(s) = 0.5 + 0.5 s/(0.01 s + 1)
/// = (0.505 s + 0.5)/(0.01 s + 1) (Secs. 3.5, 4.6, 5.7).
TransferFunction thesisFeedback();

/// Routh-Hurwitz test: true when every root of p lies in Re s < 0. Uses only the four basic
/// operations (no eigenvalue solver), so the verdict is the same on every IEEE-754 machine;
/// this is what makes the generator below portable. A zero first-column entry (a root on or
/// symmetric about the imaginary axis) counts as not Hurwitz.
bool routhHurwitz(const Polynomial& p);

/// The thesis's selection rule: a2 != 0 and b1 != 0 (the class), the plant is minimum phase
/// (its zero -b0/b1 < 0) and the loop with K is stable, i.e. den(P) den(K) + num(P) num(K) is
/// Hurwitz (Routh). Open-loop unstable plants are allowed.
bool satisfiesSelection(const RandomPlant& p, const TransferFunction& K = thesisFeedback());

/// A portable uniform generator: std::mt19937_64 (its output sequence is fixed by the C++
/// standard) with our own mapping to [lo, hi): u = (x >> 11) 2^-53, v = lo + (hi - lo) u.
/// std::uniform_real_distribution is not used because its output is implementation-defined.
class PortableUniform {
 public:
  explicit PortableUniform(std::uint64_t seed) : gen_(seed) {}
  double next(double lo, double hi);

 private:
  std::mt19937_64 gen_;
};

/// Protocol of the draw (coefficients in [-100, 100], Noguchi Sec. 3.5; the thesis is silent on
/// the distribution, rounding and rejection, which are our choices).
struct GenerationParams {
  double lo = -100.0;  ///< each coefficient uniform in [lo, hi)
  double hi = 100.0;
  /// Coefficients are rounded to this many decimals before the rule is applied, as printed in
  /// the tables; the rounded values are what is written and simulated. < 0: no rounding.
  int decimals = 4;
  TransferFunction K = thesisFeedback();
  /// Give up after this many draws (the acceptance rate is about 10 %, so this never triggers
  /// for sane n).
  unsigned long long max_draws = 100000000ULL;
};

/// Draws plants (a2, a1, a0, b1, b0 in this order per draw) until `n` satisfy the selection
/// rule. Same seed -> same plants on every run and machine. `draws` (optional) receives the
/// number of draws made. @throws Error if n < 0, lo >= hi, or max_draws is exhausted.
std::vector<RandomPlant> generatePlants(int n, std::uint64_t seed,
                                        const GenerationParams& g = GenerationParams(),
                                        unsigned long long* draws = nullptr);

/// What the success rule looks at in one run (e = w - y, or the virtual error for VFEL).
struct RunMetrics {
  double l2 = 0.0;          ///< ||e||_{L2,[0,T]} (the thesis's reference figure)
  double final_rms = 0.0;   ///< RMS of e over the last `window` seconds, [T - window, T]
  double mid_rms = 0.0;     ///< RMS of e over [T/2 - window, T/2]
  double max_abs = 0.0;     ///< max |e| over [0, T]
  bool diverged = false;    ///< stopped at the divergence bound (or NaN)
};

/// Why a run failed, as the success rule below sees it (checked in this order).
enum class FailureCause {
  kNone,          ///< it succeeded
  kDiverged,      ///< stopped at the divergence bound, or a non-finite figure
  kBlewUp,        ///< no divergence, but max |e| above the peak bound (even if it recovers)
  kNotConverged,  ///< final RMS not below rms_max, or above it and not decreasing
};
/// "ok", "diverged", "blew_up", "not_converged" (the result CSV's `cause` column).
const char* causeName(FailureCause c);
/// The inverse of causeName. @throws Error naming the text otherwise.
FailureCause parseCause(const std::string& text);

/// The success rule (our reading of the thesis's "learning succeeds", e -> 0, judged there by
/// eye on plots of e(t) for a unit-amplitude sine): no blow-up — no divergence and max |e|
/// over [0, T] at most `peak_max` (10 x the reference amplitude; the thesis's own examples of
/// a large overshoot that still succeeds, Ch. 4 No. 1 and 47, peak at 2.6) — the RMS of e
/// over the last `window` seconds below `rms_max` (1 % of the reference amplitude), and still
/// decreasing, final_rms <= ratio * mid_rms, unless final_rms is already below `floor` (0.1 %
/// of the amplitude: invisible on such a plot). For T = 1000 s the comparison window is
/// [450, 500] s.
struct SuccessRule {
  double window = 50.0;   ///< [s]
  double rms_max = 1e-2;
  double ratio = 0.9;
  double floor = 1e-3;
  double peak_max = 10.0;  ///< max |e| over [0, T] (infinity: no peak bound)
  void validate() const;  ///< window > 0, rms_max > 0, 0 < ratio, floor >= 0, peak_max > 0
  bool succeeded(const RunMetrics& m) const { return cause(m) == FailureCause::kNone; }
  /// The first reason of the rule that `m` fails (kNone when it succeeds).
  FailureCause cause(const RunMetrics& m) const;
  /// One-line description for reports.
  std::string describe() const;
};

}  // namespace search
}  // namespace fel
