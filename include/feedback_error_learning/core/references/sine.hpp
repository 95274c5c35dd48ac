// SPDX-License-Identifier: BSD-3-Clause
/// @file sine.hpp
/// The sine reference (`reference.type: sine`).
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

/// r(t) = offset + amplitude sin(2 pi f t + phase).
class SineReference : public ReferenceChannel {
 public:
  struct Params {
    double amplitude = 1.0, frequency = 1.0 /*Hz*/, phase = 0.0 /*rad*/, offset = 0.0;
    void validate() const;
  };
  explicit SineReference(Params p);
  std::string type() const override { return "sine"; }
  void sample(double t, double& r, double& r_dot, double& r_ddot) const override;
  double value(double t) const override;
  void peaks(double& r, double& r_dot, double& r_ddot) const override;
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<SineReference>(*this); }
  const Params& params() const { return p_; }

 private:
  Params p_;
};

}  // namespace fel
