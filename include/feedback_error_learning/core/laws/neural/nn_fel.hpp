// SPDX-License-Identifier: BSD-3-Clause
/// @file nn_fel.hpp
/// The neural learning laws of Morita (2022): nn_online (Fig. 5.1), nn_offline (Fig. 5.2),
/// nn_integrated (Fig. 5.3, the proposed online-offline integrated method) and nn_cascade
/// (Ch. 7, nn_cascade.hpp).
///
/// All four track fb_reference = r (no prefilter) and add u_ff = u_n (+/- u_s) at the plant
/// input; the feedback controller's output u_fb (the thesis's u_f) is the teaching error.
///
/// Per-step order (engine, DESIGN §3), step k:
///   output(in_k): u_n(k) = NN(x_k) with the weights after step k-1, x_k = scaled (r, r', r'')_k
///   update(in_k, out_k, fb_k): with u_f(k) = fb_k.u_fb, the network learns at x_k:
///     nn_online:      one update (5.1)-(5.4)
///     nn_offline:     none, ever (the weights are frozen)
///     nn_integrated:  if |e_k| > epsilon: N_eps updates at the same x_k, u_f(k) (5.12)-(5.17);
///                     else none; the adapted weights are kept (persistent: they become
///                     the new trained weights, Sec. 5.2, text of Fig. 5.3)
/// so the new weights act from u_n(k+1) on. The thesis's Simulink block updates before its
/// forward pass inside sample k; here that output is one sample later (1 ms), because u_ff_k is
/// formed before u_fb_k in every law (no algebraic loop).
///
/// Learning is skipped when learning is disabled (set_learning_enabled false = offline use).
/// Parameter blocks (parameters()/setParameters(), versioned files): "W", "V", "dW", "dV"
/// (the network; the thesis's w, v, Delta w, Delta v), "input_scale" (inputs x 1). setParameters
/// is exact (a save/load round trip restores the law); loadTrained() applies the thesis's
/// loading rule of the integrated method (V = 0; Sec. 5.2, text of Fig. 5.3) when
/// reset_v_on_load is set.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/laws/learning_law.hpp"
#include "feedback_error_learning/core/laws/neural/network.hpp"

namespace fel {

/// Learning-rate / momentum / integrated-mode parameters of one network.
struct NnLearningParams {
  double eta = 0.004;    ///< learning rate (Ch. 5.4)
  double alpha = 0.001;  ///< momentum ("inertia coefficient")
  /// |e| threshold [rad] above which the integrated method learns; < 0: always learn.
  double epsilon = 1e-4 * 3.14159265358979323846 / 180.0;
  int n_epsilon = 10;    ///< N_eps: updates per sample when |e| > epsilon
  void validate() const;
  /// Run-time gains: eta, alpha (momentum) and, with `integrated`, epsilon, n_epsilon; each
  /// name prefixed by `prefix` (nn_cascade: "nn1.", "nn2.").
  std::vector<TunableGain> gains(const std::string& prefix, bool integrated) const;
  /// Sets the gain `name` (without the prefix). @throws Error(name, why); nothing changes then.
  void setGain(const std::string& name, double value, bool integrated);
};

/// nn_online / nn_offline / nn_integrated.
class NnFelLaw : public LearningLaw {
 public:
  enum class Mode { kOnline, kOffline, kIntegrated };
  struct Params {
    Mode mode = Mode::kOnline;
    BipolarNetwork::Params net;  ///< net.inputs must be 3 (r, r', r'')
    NnLearningParams learn;
    Vec input_scale;             ///< x = (r, r', r'') ./ input_scale; empty = ones (no scaling)
    /// u_ff = output_scale * z: the bipolar output z lies in (-1, 1), so with the thesis's 1
    /// the law supplies at most 1 plant-input unit (1 V on the servo); the teaching error of z
    /// is u_fb / output_scale. > 0; 1 = Morita.
    double output_scale = 1.0;
    bool reset_v_on_load = true; ///< loadTrained() sets V = 0 (integrated only)
    void validate() const;
  };
  explicit NnFelLaw(Params p);

  std::string id() const override;
  int numChannels() const override { return 1; }
  int numInputs() const override { return p_.net.outputs; }
  void outputInto(const LawInput& in, LawOutput& out) const override;
  bool usesReferenceRates() const override { return true; }  ///< the network reads r, r', r''
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  /// Back to the initial weights (the seeded initialisation, or the trained weights as loaded).
  void reset() override;
  LawStatus status() const override;
  /// Tracks r with u_ff = 0 (the PID loop alone).
  void safeOutputInto(const LawInput& in, LawOutput& out) const override;
  /// max |entry| of W and V.
  double parameterMaxAbs() const override;
  /// |u_fb| of the last update: the teaching signal is the NN laws' learning error.
  double epsilonNorm() const override { return last_teach_; }
  std::map<std::string, Mat> parameters() const override;
  void parametersInto(std::map<std::string, Mat>& out) const override;
  /// The blocks of parameters(), each name after `prefix`, offered to `f` (no allocation; the
  /// per-joint and cascade laws offer their copies' blocks with theirs).
  void offerParameters(ParameterFill& f, std::string_view prefix) const;
  void setParameters(const std::map<std::string, Mat>& p) override;
  /// nn_online: eta, alpha (momentum); nn_integrated: also epsilon [rad], n_epsilon;
  /// nn_offline: none (it never learns).
  std::vector<TunableGain> gains() const override;
  void setGain(const std::string& name, double value) override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<NnFelLaw>(*this); }

 protected:
  /// The weights' momentum is in parameters() (dW, dV); the state: the last update's counts.
  void saveState(StateWriter& w) const override;
  void loadState(const StateReader& r) override;

 public:

  /// Loads trained weights as the new initial weights (what reset() returns to); in the
  /// integrated mode with reset_v_on_load, V (and dV) := 0 (Morita Sec. 5.2, text of Fig. 5.3:
  /// of the loaded weights, v alone starts at 0).
  void loadTrained(const std::map<std::string, Mat>& p);
  /// Network input for a reference sample (scaled).
  Vec networkInput(const LawInput& in) const;
  /// networkInput() into x (no allocation once x has its size).
  void networkInputInto(const LawInput& in, Vec& x) const;
  const BipolarNetwork& network() const { return net_; }
  const Params& params() const { return p_; }
  /// Updates made at the last step (0, 1 or N_eps).
  int lastUpdates() const { return last_updates_; }

 private:
  Params p_;
  BipolarNetwork net_, initial_;
  int last_updates_ = 0;
  double last_teach_ = 0.0;
  mutable Vec x_;  // network input (per-step buffer)
  Vec teach_;      // u_fb / output_scale (per-step buffer)
};

}  // namespace fel
