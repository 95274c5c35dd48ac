// SPDX-License-Identifier: BSD-3-Clause
/// @file fel_references.hpp
/// References used by the Noguchi experiments besides the single sine: a sum of sines (the
/// PE multisine of Sec. 3.3, Figs. 15–16) and a square wave (Secs. 5.5.1–5.5.2).
#pragma once

#include <vector>

#include "feedback_error_learning/core/reference.hpp"

namespace fel {

/// r(t) = offset + sum_i a_i sin(2 pi f_i t + phi_i).
class MultisineReference : public ReferenceChannel {
 public:
  struct Component {
    double amplitude = 1.0, frequency = 1.0 /*Hz*/, phase = 0.0 /*rad*/;
  };
  struct Params {
    std::vector<Component> components;
    double offset = 0.0;
    void validate() const;  ///< at least one component, frequencies >= 0, all finite
  };
  explicit MultisineReference(Params p);
  std::string type() const override { return "multisine"; }
  void sample(double t, double& r, double& r_dot, double& r_ddot) const override;
  void peaks(double& r, double& r_dot, double& r_ddot) const override;
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<MultisineReference>(*this); }

 private:
  Params p_;
};

/// Square wave: offset + amplitude for the first `duty` fraction of each period, offset -
/// amplitude for the rest (the thesis's "amplitude 1, period 5 s" read as ±1, 50 %, starting
/// high at t = 0 — spec §10.2 item 8). Derivatives are 0 (discontinuous signal).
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
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<SquareReference>(*this); }

 private:
  Params p_;
};

}  // namespace fel
