// SPDX-License-Identifier: BSD-3-Clause
/// @file fel_gradient.hpp
#pragma once

#include <memory>

#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace fel {

/// Miyamura–Kimura (SISO) / Alali et al. (MIMO) gradient FEL, eqs. (1)–(4):
/// xi = [V r; V u_ff; r], Theta = [C D K], Theta' = alpha u_fb xi^T (fixed gain only).
class FelGradientLaw : public LinearFelLaw {
 public:
  FelGradientLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  void fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1, const Eigen::Ref<const Vec>& v2,
                     Vec& xi) const override;
  void v2Input(const LawOutput& out, const LawFeedback& fb, const Mat& theta, const Vec& xi,
               Vec& v) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<FelGradientLaw>(*this); }
};

}  // namespace fel
