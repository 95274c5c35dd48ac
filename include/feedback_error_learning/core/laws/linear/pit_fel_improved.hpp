// SPDX-License-Identifier: BSD-3-Clause
/// @file pit_fel_improved.hpp
#pragma once

#include <memory>

#include "feedback_error_learning/core/controllers/controller.hpp"
#include "feedback_error_learning/core/plants/plant.hpp"
#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace fel {

/// Improved PIT-FEL (Ch. 4), eqs. (61)–(74): xi = [xi_v (V w); xi_w; xi_g (V u); r],
/// Theta = [F G H], error model with ell (default: the prefilter polynomial of the largest
/// degree, so (1/ell) L e = e in SISO). Optional Block B test loop (Sec. 5.5.1, Fig. 82; the
/// text gives no wiring, so this one is our reading, doc/reproduction/noguchi.md, 'Choices'):
/// u_2 = K_fb (w - y_2) + G(t) xi_g2, xi_g2' = A_f xi_g2 + B_f u_2, y_2 = P u_2, with the same
/// G(t) as the law; its output is reported as status value "block_b_y2_abs".
class PitFelImprovedLaw : public LinearFelLaw {
 public:
  PitFelImprovedLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts,
                    const Plant* plant = nullptr, const FeedbackController* controller = nullptr);
  PitFelImprovedLaw(const PitFelImprovedLaw& o);
  void fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1, const Eigen::Ref<const Vec>& v2,
                     Vec& xi) const override;
  void v2Input(const LawOutput& out, const LawFeedback& fb, const Mat& theta, const Vec& xi,
               Vec& v) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  void reset() override;
  void start() override;
  LawStatus status() const override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<PitFelImprovedLaw>(*this); }
  bool hasBlockB() const { return bb_plant_ != nullptr; }
  /// The base's, and Block B's plant and controller need one too.
  bool hasContinuousForm() const override;
  /// Block B output y_2 at the current step (empty without Block B).
  Vec blockBOutput() const;
  /// max |y_2| so far.
  double blockBPeak() const { return bb_peak_; }

 private:
  std::unique_ptr<Plant> bb_plant_;
  std::unique_ptr<FeedbackController> bb_ctrl_;
  LtiBlock bb_g_;
  double bb_peak_ = 0.0;
  void resetBlockB();
  // Continuous time: Block B's states [plant | controller | G filter] (Fig. 82).
  int extraStates() const override;
  void packExtra(Eigen::Ref<Vec> x) const override;
  void unpackExtra(const Eigen::Ref<const Vec>& x) override;
  void extraDerivative(const LawInput& in, const Mat& theta, const Eigen::Ref<const Vec>& x,
                       Eigen::Ref<Vec> dx) const override;
  void extraSample(const LawInput& in, const Eigen::Ref<const Vec>& x) override;
  StateSpace bb_K_;               // Block B controller's realization (continuous time)
  mutable Vec bb_y_, bb_e_, bb_u_;  // scratch
};

}  // namespace fel
