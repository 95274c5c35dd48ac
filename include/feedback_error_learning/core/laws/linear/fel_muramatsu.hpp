// SPDX-License-Identifier: BSD-3-Clause
/// @file fel_muramatsu.hpp
#pragma once

#include <memory>

#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace fel {

/// Muramatsu–Watanabe SISO FEL without positive realness, eqs. (7)–(9):
/// xi = [V r; V u; r], eps = (1/ell) u - theta^T xi~, theta' = alpha xi~ eps (ell default L).
class FelMuramatsuLaw : public LinearFelLaw {
 public:
  FelMuramatsuLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  void fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1, const Eigen::Ref<const Vec>& v2,
                     Vec& xi) const override;
  void v2Input(const LawOutput& out, const LawFeedback& fb, const Mat& theta, const Vec& xi,
               Vec& v) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<FelMuramatsuLaw>(*this); }
};

}  // namespace fel
