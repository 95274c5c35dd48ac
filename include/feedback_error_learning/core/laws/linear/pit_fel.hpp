// SPDX-License-Identifier: BSD-3-Clause
/// @file pit_fel.hpp
#pragma once

#include <memory>

#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace fel {

/// PIT-FEL (Ch. 3), eqs. (29)–(35): xi = [V w; V u_g; r; xi_w], u_g = F xi_f + G xi_g,
/// Theta = [F G H J], Theta' = alpha u_fb xi^T. fb_reference = w, fb_reference_dot = w'
/// (derivative-feedback variant of Fig. 17 when the controller has derivative_gain).
class PitFelLaw : public LinearFelLaw {
 public:
  PitFelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  void fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1, const Eigen::Ref<const Vec>& v2,
                     Vec& xi) const override;
  void v2Input(const LawOutput& out, const LawFeedback& fb, const Mat& theta, const Vec& xi,
               Vec& v) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<PitFelLaw>(*this); }

 private:
  Vec ug_;  ///< u_g = F xi_f + G xi_g (buffer)
};

}  // namespace fel
