// SPDX-License-Identifier: BSD-3-Clause
/// @file nn_cascade.hpp
/// The cascade network of Morita (2022), Ch. 7: NN1 (the integrated law of nn_fel.hpp) plus a
/// second online network on e, e', e'' in positive or negative form.
#pragma once

#include <map>
#include <memory>
#include <string>

#include "feedback_error_learning/core/laws/neural/nn_fel.hpp"

namespace fel {

/// nn_cascade (Ch. 7): NN1 (integrated, on r, r', r'') plus NN2 (online, on e, e', e'').
///   plant input:   u = u_f + u_n + plant_sign * u_s          (positive: +1, negative: -1)
///   NN2 teaching:  u_e(k) = u_f(k) + u_n(k) + error_gain * u_s(k - d)
///                  (positive: 0; negative: -2 with d = 1, the equation form (7.10))
/// NN2 sees e(k-1), e'(k-1), e''(k-1) at step k (e_k is formed after u_ff_k), with e' and e''
/// by backward differences at Ts, each divided by its error_scale entry.
class NnCascadeLaw : public LearningLaw {
 public:
  struct Params {
    NnFelLaw::Params nn1;          ///< mode must be kIntegrated
    BipolarNetwork::Params net2;   ///< net2.inputs must be 3 (e, e', e'')
    NnLearningParams learn2;       ///< NN2's eta, alpha (epsilon, n_epsilon unused)
    Vec error_scale;               ///< (e, e', e'') ./ error_scale; empty = ones
    double plant_sign = -1.0;      ///< sign of u_s at the plant junction
    double error_gain = -2.0;      ///< coefficient of u_s(k - d) in u_e
    int error_delay = 1;           ///< d >= 0
    void validate() const;
  };
  explicit NnCascadeLaw(Params p);

  std::string id() const override { return "nn_cascade"; }
  int numChannels() const override { return 1; }
  int numInputs() const override { return 1; }
  void outputInto(const LawInput& in, LawOutput& out) const override;
  bool usesReferenceRates() const override { return true; }  ///< the network reads r, r', r''
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  void reset() override;
  /// Becoming active: the derivative filters restart (e' = e'' = 0 at the first step), the
  /// learned weights are kept.
  void start() override { have_prev_ = false; }
  LawStatus status() const override;
  void safeOutputInto(const LawInput& in, LawOutput& out) const override { nn1_.safeOutputInto(in, out); }
  /// max |entry| of both networks' W and V.
  double parameterMaxAbs() const override;
  /// |u_e| of NN2's last update (its teaching signal), or NN1's |u_fb| if larger.
  double epsilonNorm() const override;
  /// Blocks of NN1 as "nn1.W" ... "nn1.input_scale", NN2 as "nn2.W" ..., plus "nn2.error_scale".
  std::map<std::string, Mat> parameters() const override;
  void parametersInto(std::map<std::string, Mat>& out) const override;
  void setParameters(const std::map<std::string, Mat>& p) override;
  /// NN1's gains as "nn1.eta", "nn1.alpha", "nn1.epsilon", "nn1.n_epsilon" and NN2's as
  /// "nn2.eta", "nn2.alpha" (the YAML keys under compensator.laws.nn_cascade).
  std::vector<TunableGain> gains() const override;
  void setGain(const std::string& name, double value) override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<NnCascadeLaw>(*this); }

 protected:
  /// NN1's state under "nn1.", the error and its derivatives, the u_s history.
  void saveState(StateWriter& w) const override;
  void loadState(const StateReader& r) override;

 public:

  /// Loads trained weights (blocks "W", "V", ... of a single network) into NN1.
  void loadTrained(const std::map<std::string, Mat>& p);
  const NnFelLaw& lower() const { return nn1_; }
  const BipolarNetwork& upper() const { return net2_; }
  /// NN1 and NN2 outputs u_n(k), u_s(k) of the last updated step k.
  double lastUn() const { return last_un_; }
  double lastUs() const { return last_us_; }

 private:
  Vec upperInput() const;
  void upperInputInto(Vec& x) const;
  Params p_;
  NnFelLaw nn1_;
  BipolarNetwork net2_, net2_initial_;
  // Signal state: e, e' at k-1 and the NN2 input x_e(k-1); u_s history for the delay.
  double e_prev_ = 0.0, edot_prev_ = 0.0;
  Vec xe_;
  mutable Vec x1_, x2_, z_, ue_;  // per-step buffers
  std::vector<double> us_hist_;  // us_hist_[0] = u_s(k-1), [1] = u_s(k-2), ...
  double last_un_ = 0.0, last_us_ = 0.0;
  bool have_prev_ = false;  // false: no e(k-1) yet (after reset/start), derivatives are 0
};

}  // namespace fel
