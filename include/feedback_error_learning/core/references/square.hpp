// SPDX-License-Identifier: BSD-3-Clause
/// @file square.hpp
/// The square wave (`reference.type: square`; Noguchi 2011, Secs. 5.5.1-5.5.2).
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

/// Square wave: offset + amplitude for the first `duty` fraction of each period, offset -
/// amplitude for the rest (Noguchi Sec. 5.5 gives only "amplitude 1, period 5 s"; our reading:
/// ±1, 50 %, starting high at t = 0). Derivatives are 0 (discontinuous signal).
class SquareReference : public ReferenceChannel {
 public:
  struct Params {
    double amplitude = 1.0, period = 1.0 /*s*/, duty = 0.5, offset = 0.0, delay = 0.0 /*s*/;
    void validate() const;
  };
  explicit SquareReference(Params p);
  std::string type() const override { return "square"; }
  void sample(double t, double& r, double& r_dot, double& r_ddot) const override;
  void peaks(double& r, double& r_dot, double& r_ddot) const override;
  double nextBreak(double t) const override;
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<SquareReference>(*this); }

 private:
  Params p_;
};

}  // namespace fel
