// SPDX-License-Identifier: BSD-3-Clause
/// @file fb_only.hpp
/// The feedback-only law every compensator has (`fb_only`).
#pragma once

#include <memory>
#include <string>

#include "feedback_error_learning/core/laws/learning_law.hpp"

namespace fel {

/// Feedback only: fb_reference = w (or r when `use_prefilter` is false), u_ff = 0.
class FbOnlyLaw : public LearningLaw {
 public:
  FbOnlyLaw(int channels, int inputs, bool use_prefilter = true)
      : m_(channels), n_(inputs), use_prefilter_(use_prefilter) {}
  std::string id() const override { return "fb_only"; }
  int numChannels() const override { return m_; }
  int numInputs() const override { return n_; }
  void outputInto(const LawInput& in, LawOutput& out) const override;
  /// Without the prefilter fb_reference_dot is r_dot.
  bool usesReferenceRates() const override { return !use_prefilter_; }
  void update(const LawInput&, const LawOutput&, const LawFeedback&, double) override {}
  bool usesFeedback() const override { return false; }
  double parameterMaxAbs() const override { return 0.0; }  ///< no parameters (the guard's test)
  void reset() override {}
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<FbOnlyLaw>(*this); }
  // Continuous time: no state.
  bool hasContinuousForm() const override { return true; }
  void packContinuous(Eigen::Ref<Vec>) const override {}
  void unpackContinuous(const Eigen::Ref<const Vec>&) override {}
  void continuousOutput(const LawInput& in, const Eigen::Ref<const Vec>&, LawOutput& out) const override {
    outputInto(in, out);
  }
  void continuousDerivative(const LawInput&, const LawOutput&, const LawFeedback&,
                            const Eigen::Ref<const Vec>&, Eigen::Ref<Vec>) const override {}
  void continuousSample(const LawInput&, const LawFeedback&, const Eigen::Ref<const Vec>&) override {}

 private:
  int m_, n_;
  bool use_prefilter_;
};

}  // namespace fel
