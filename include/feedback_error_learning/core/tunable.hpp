// SPDX-License-Identifier: BSD-3-Clause
/// @file tunable.hpp
/// A gain that may change while a block runs (live tuning by dynamic_reconfigure, the
/// `law_parameter` / `controller_parameter` events of simulation.events): its key, value and
/// the range that the block's own validation accepts. Each range is written once, next to the
/// Params::validate() that uses it, and reported by LearningLaw::gains() and
/// FeedbackController::gains().
#pragma once

#include <cmath>
#include <limits>
#include <string>

namespace fel {

/// A closed, open or half-open interval of finite values; infinite ends mean "unbounded".
struct GainRange {
  double lo = -std::numeric_limits<double>::infinity();
  double hi = std::numeric_limits<double>::infinity();
  bool lo_open = false, hi_open = false;
  bool integer = false;  ///< only whole numbers (e.g. N_eps)
  bool contains(double v) const {
    if (!std::isfinite(v)) return false;
    if (integer && v != std::floor(v)) return false;
    return (lo_open ? v > lo : v >= lo) && (hi_open ? v < hi : v <= hi);
  }
  /// "(0, inf)", "[0, 1)", ...
  std::string text() const;
};

/// One run-time gain of a learning law or a feedback controller.
struct TunableGain {
  std::string name;         ///< key in the block's section (e.g. "alpha", "nn2.eta", "Kp")
  double value = 0.0;
  GainRange range;
  std::string description;  ///< meaning and unit
};

}  // namespace fel
