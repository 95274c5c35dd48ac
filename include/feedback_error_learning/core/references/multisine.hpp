// SPDX-License-Identifier: BSD-3-Clause
/// @file multisine.hpp
/// The sum of sines (`reference.type: multisine`, alias `sum_of_sines`): the PE multisine of
/// Noguchi 2011, Sec. 3.3 (Figs. 15-16).
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/references/reference.hpp"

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
  double value(double t) const override;
  void peaks(double& r, double& r_dot, double& r_ddot) const override;
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<MultisineReference>(*this); }

 private:
  Params p_;
};

}  // namespace fel
