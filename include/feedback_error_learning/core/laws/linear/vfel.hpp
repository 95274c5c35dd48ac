// SPDX-License-Identifier: BSD-3-Clause
/// @file vfel.hpp
#pragma once

#include <memory>

#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace fel {

/// Virtual FEL (Ch. 5), eqs. (116)–(132): the learner sits in front of the closed loop,
/// fb_reference = u~ = Theta xi, u_ff = 0, xi = [V w; V u~; w; w'; ...; w^(rho_bar)],
/// Theta = [F G H J_1 .. J_rho_bar], learning from the virtual error e~ = w - y through the
/// error model with monic ell of degree rho_bar (default: the monic prefilter polynomial).
/// Default Theta(0): H = I (starts as FB with the prefiltered reference).
class VfelLaw : public LinearFelLaw {
 public:
  VfelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  void fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1, const Eigen::Ref<const Vec>& v2,
                     Vec& xi) const override;
  void v2Input(const LawOutput& out, const LawFeedback& fb, const Mat& theta, const Vec& xi,
               Vec& v) const override;
  void regressorInput(const LawOutput& out, const LawFeedback& fb, Vec& yu) const override;
  bool seriesOutput() const override { return true; }
  void outputInto(const LawInput& in, LawOutput& out) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<VfelLaw>(*this); }
  int rhoBar() const { return rho_bar_; }

 private:
  int rho_bar_ = 0;
};

}  // namespace fel
