// SPDX-License-Identifier: BSD-3-Clause
/// @file constant.hpp
/// The constant reference (`reference.type: constant`).
#pragma once

#include <cmath>
#include <memory>
#include <string>

#include "feedback_error_learning/core/references/reference.hpp"

namespace fel {

/// r(t) = value.
class ConstantReference : public ReferenceChannel {
 public:
  explicit ConstantReference(double value) : value_(value) {}
  std::string type() const override { return "constant"; }
  void sample(double, double& r, double& r_dot, double& r_ddot) const override {
    r = value_; r_dot = 0.0; r_ddot = 0.0;
  }
  void peaks(double& r, double& r_dot, double& r_ddot) const override {
    r = std::abs(value_); r_dot = 0.0; r_ddot = 0.0;
  }
  std::unique_ptr<ReferenceChannel> clone() const override { return std::make_unique<ConstantReference>(*this); }

 private:
  double value_;
};

}  // namespace fel
