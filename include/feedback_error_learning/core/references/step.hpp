// SPDX-License-Identifier: BSD-3-Clause
/// @file step.hpp
/// The step reference (`reference.type: step`).
/// Piecewise constant: r' = r'' = 0, including at the jumps.
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

/// r(t) = offset for t < time, offset + amplitude for t >= time.
class StepReference : public ReferenceChannel {
 public:
  struct Params {
    double amplitude = 1.0, time = 0.0 /*[s], >= 0*/, offset = 0.0;
    void validate() const;
  };
  explicit StepReference(Params p);
  std::string type() const override { return "step"; }
  void sample(double t, double& r, double& r_dot, double& r_ddot) const override;
  void peaks(double& r, double& r_dot, double& r_ddot) const override;
  double nextBreak(double t) const override;
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<StepReference>(*this); }

 private:
  Params p_;
};

}  // namespace fel
