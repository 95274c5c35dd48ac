// SPDX-License-Identifier: BSD-3-Clause
/// @file linear_fel.hpp
/// The linear FEL family of Noguchi 2011 (spec noguchi2011-fel-pit-vfel.md §2–§5):
///
/// | id                | thesis                         | FF regressor xi                           | learning |
/// |-------------------|--------------------------------|-------------------------------------------|----------|
/// | fel_gradient      | Miyamura–Kimura / Alali, (1)–(4)| [V r; V u_ff; r]                          | dTheta = alpha u_fb xi^T |
/// | fel_muramatsu     | Muramatsu–Watanabe, (7)–(9)    | [V r; V u; r]                             | error model, fixed |
/// | pit_fel           | Ch. 3, (29)–(35), Fig. 17      | [V w; V u_g; r; xi_w]                     | dTheta = alpha u_fb xi^T |
/// | pit_fel_improved  | Ch. 4, (61)–(74)               | [V w; xi_w; V u; r]                       | error model: fixed / variable / forgetting |
/// | vfel              | Ch. 5, (116)–(132)             | [V w; V u~; w, w', ..., w^(rho_bar)]      | error model: fixed / variable (/ forgetting) |
///
/// V = I_m ⊗ [1, s, ..., s^{nu-1}]^T / f(s) (controllable canonical, nu = deg f), xi_w the
/// prefilter state (Prefilter: xi_{w,j,k} = s^{k-1}/l_j^monic r_j), u_g = F xi_f + G xi_g.
///
/// Error-model laws learn from the linear model (1/ell) u = Theta_0 xi~ with the regressor
/// in the [derived] equivalent form (spec §2.3, §4, §5): xi~ is a fixed LTI image of the
/// measured (y, u) (or (y, u~) for VFEL), realised as one exactly discretized (ZOH of the held
/// samples) controllable-canonical block; with zero initial states this equals (69)/(128)
/// exactly in continuous time. eps = (1/ell) u - Theta xi~.
///
/// Gains (DESIGN §3):
///  - fixed: Theta' = alpha eps xi~^T, integrated exactly over a period with xi~ held
///    (eps decays along xi~ as exp(-alpha |xi~|^2 t)), so a large alpha cannot make the
///    discretization itself unstable;
///  - variable: the information form A = sigma^-1 I + ∫ xi~ xi~^T, B = sigma^-1 Theta(0) +
///    ∫ (1/ell u) xi~^T, Theta = B A^{-1} (exactly (72)–(73), never Euler on Z);
///  - forgetting: A' = -lambda A + xi~ xi~^T, B' = -lambda B + (1/ell u) xi~^T (74).
/// Gradient laws (fel_gradient, pit_fel) integrate Theta' = alpha u_fb xi^T by forward Euler
/// (their instability is real and must be reproduced, not damped).
///
/// Per-step order: output(in_k) = Theta_k xi_k (const); update(in_k, out_k, fb_k) learns
/// with the step-k signals (Theta_k -> Theta_{k+1}) and then steps every filter to k+1.
#pragma once

#include <complex>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "feedback_error_learning/core/controller.hpp"
#include "feedback_error_learning/core/learning_law.hpp"
#include "feedback_error_learning/core/plant.hpp"
#include "feedback_error_learning/core/prefilter.hpp"

namespace fel {

using CMat = Eigen::MatrixXcd;

enum class GainType { kFixed, kVariable, kForgetting };
std::string gainTypeName(GainType g);
/// @throws Error for anything but "fixed", "variable", "forgetting".
GainType parseGainType(const std::string& s);

/// Parameters shared by the linear FEL laws (YAML: compensator.laws.<id>.*). Every check
/// names the YAML key in its message.
struct LinearFelParams {
  GainType gain = GainType::kFixed;
  double alpha = 1.0;       ///< fixed learning rate alpha > 0 [1/(signal^2 s)]
  double sigma = 1e4;       ///< variable gain: Z(0) = sigma I, sigma > 0
  double lambda = 0.0;      ///< forgetting rate [1/s] >= 0 (gain = forgetting)
  Polynomial f{std::vector<double>{1.0}};  ///< FF filter polynomial, monic Hurwitz, nu = deg f
  Polynomial ell{std::vector<double>{}};   ///< error-model filter; zero polynomial = default
  int rho_bar = -1;         ///< VFEL: highest w derivative fed forward (-1: max prefilter degree)
  Mat theta0;               ///< Theta(0); empty = law default (0, VFEL: H = I)
  /// pit_fel_improved: simulate the Block B test loop of Fig. 82 (needs plant + controller).
  bool block_b = false;
  /// Error-model laws: how the measured y is held between samples in the regressor block
  /// (YAML regressor_hold: foh | zoh). kFoh (default) models y as linear between samples and
  /// identifies Theta_0 without the O(Ts) bias; kZoh holds y_k like u_k, which makes the
  /// learned FF lead by about Ts/2 and so cancel the sample-and-hold delay of the loop
  /// (README "Random-plant search", the regressor-hold reading).
  enum class Hold { kFoh, kZoh } regressor_hold = Hold::kFoh;
  /// Variable / forgetting gain: P = A^{-1} and Theta are recomputed from A and B (LDLT) every
  /// resync_steps updates and follow the rank-one update in between; 1 = solve every step.
  int resync_steps = 1000;
};

/// A frozen-parameter transfer-function view used for the true values and the identity check.
struct InverseModel {
  /// The inverse the learned FF must equal: P^{-1}(s) (FEL) or P~^{-1}(s) (VFEL), m x m.
  std::function<CMat(std::complex<double>)> inverse;
  /// Polynomial part M(s) of P^{-1} (pit_fel only; P^{-1} = M + strictly proper).
  std::function<CMat(std::complex<double>)> polynomial_part;
};

/// Result of a true-value computation.
struct TrueValues {
  Mat theta;             ///< least-squares (min-norm when not unique) solution Theta_0
  int nullity = 0;       ///< dimension of the solution family (0: unique)
  double residual = 0.0; ///< relative residual of the identity on the sample points
  bool exact() const { return residual < 1e-8; }
};

/// Base of the five laws: owns V filters, regressor block, Theta and the gain law.
class LinearFelLaw : public LearningLaw {
 public:
  LinearFelLaw(const LinearFelLaw& o);
  LinearFelLaw& operator=(const LinearFelLaw&) = delete;

  int numChannels() const override { return m_; }
  int numInputs() const override { return inputs_; }
  void reset() override;
  /// Zeroes the signal filters (a law that was inactive has stale filter states); keeps Theta.
  void start() override;
  /// The 2-DOF FEL output (all laws but VFEL): fb_reference = w, fb_reference_dot = w'
  /// (when the prefilter provides it), u_ff = Theta_k xi_k.
  LawOutput output(const LawInput& in) const override;
  LawStatus status() const override;
  /// "theta" (always); "A", "B" (information matrix, variable / forgetting gain).
  std::map<std::string, Mat> parameters() const override;
  void setParameters(const std::map<std::string, Mat>& p) override;

  const LinearFelParams& params() const { return p_; }
  GainType gainType() const { return p_.gain; }
  int nu() const { return nu_; }
  /// Number of learned parameters (spec §13 claim 23).
  virtual int numParameters() const { return static_cast<int>(theta_.size()); }
  const Mat& theta() const { return theta_; }
  /// The FF regressor xi_k at the law input (size theta().cols()).
  Vec regressor(const LawInput& in) const {
    Vec xi(theta_.cols());
    fillRegressor(in, xi);
    return xi;
  }
  /// Column labels of Theta (e.g. "F[0,0]", "H[0]", "J[1]"), for logs and true-param output.
  virtual std::vector<std::string> columnLabels() const = 0;
  /// The learned FF at frozen Theta as a transfer matrix r -> u_ff (u~ for VFEL) at s.
  virtual CMat feedforwardAt(const Mat& theta, std::complex<double> s) const = 0;
  /// Theta_0 with feedforwardAt(Theta_0, s) = inv.inverse(s) W(s) on sample points.
  virtual TrueValues trueValues(const InverseModel& inv) const;
  /// max over the sample points of |Q_Theta(s) - target(s) W(s)| / max(1, |target W|).
  double identityError(const Mat& theta, const InverseModel& inv) const;
  /// W(s) = L(s)^{-1} of the prefilter at s.
  CMat prefilterAt(std::complex<double> s) const;
  /// V(s) = I_m ⊗ [1..s^{nu-1}]^T / f(s) (m nu x m).
  CMat vAt(std::complex<double> s) const;
  /// Prefilter state map (sI - A_w)^{-1} B_w (rho x m).
  CMat xwAt(std::complex<double> s) const;
  /// Sample points used by trueValues / identityError.
  static std::vector<std::complex<double>> samplePoints();

 protected:
  LinearFelLaw(std::string id, LinearFelParams p, const Prefilter::Params& pre, int inputs,
               double Ts, int theta_cols, const std::string& key);
  /// Writes xi_k into xi (sized theta().cols() by the caller; no allocation).
  virtual void fillRegressor(const LawInput& in, Vec& xi) const = 0;
  /// xi_k in a reused member buffer (the per-step path allocates nothing).
  const Vec& regressorBuffer(const LawInput& in) const {
    xi_buf_.resize(theta_.cols());
    fillRegressor(in, xi_buf_);
    return xi_buf_;
  }
  /// Builds the regressor block from the TF matrix [y; u_learn] -> [xi~; (1/ell) u_learn].
  void setRegressor(const TfMatrix& tf);
  /// Sets the default Theta(0) unless p_.theta0 is given (checked against the size).
  void initTheta(const Mat& default_theta0);
  /// Learning step: gradient law Theta += alpha Ts teach xi^T.
  void gradientStep(const Vec& teach, const Vec& xi, double Ts);
  /// Learning step: error model with target (1/ell)u and regressor xi~. The variable and
  /// forgetting gains keep P = A^{-1} by the Sherman–Morrison rank-one update and step
  /// Theta_{k+1} = Theta_k + w eps xi~^T P_{k+1}, which equals B_{k+1} A_{k+1}^{-1} exactly in
  /// exact arithmetic; every resync_steps updates P and Theta are recomputed from A and B
  /// (LDLT) so that round-off cannot accumulate.
  void errorModelStep(const Eigen::Ref<const Vec>& target, const Eigen::Ref<const Vec>& xit, double Ts);
  /// P = A^{-1} and Theta = B A^{-1} from the information matrices.
  void resyncGain();
  /// Regressor block output [xi~; (1/ell) u] at step k for input [y; u].
  /// Advances the regressor block from t_{k-1} to t_k — the measured y by first-order hold
  /// (linear between y_{k-1} and y_k, y being a continuous signal; or by ZOH with
  /// regressor_hold = zoh), the held u / u~ by ZOH — and returns its output
  /// [xi~_k; (1/ell) u_k] for input [y_k; u_k] (a member buffer). Why foh: a ZOH of y lags the
  /// target (1/ell) u (built from a truly held u) by Ts/2, an O(Ts) bias in Theta.
  const Vec& advanceRegressor(const Vec& yu);
  /// Replaces v1_ by the cascade V(s) W(s) driven by the held r (A_F, B_F of Fig. 38), so
  /// that xi_v = V w is exact for the held r instead of a ZOH of the continuous w.
  void driveV1ThroughPrefilter();
  /// V-filter blocks (state = xi, input = driving signal); empty when nu = 0.
  LtiBlock v1_, v2_;
  Eigen::VectorBlock<const Vec> v1State() const;
  const Vec& v2State() const { return v2_.state(); }
  void stepV1(const Vec& in);
  void stepV2(const Vec& in);
  /// TF matrix entries helpers.
  TransferFunction tfOver(int k, const Polynomial& den, double gain = 1.0) const;

  std::string id_;
  std::string key_;  ///< YAML path prefix for messages, e.g. "compensator.laws.vfel"
  LinearFelParams p_;
  Prefilter::Params pre_;
  int m_ = 1, inputs_ = 1, nu_ = 0, rho_ = 0, rho_max_ = 0;
  std::vector<int> rho_j_;
  Polynomial ell_;
  Mat theta_, theta_init_;
  Mat A_, B_;  ///< information matrix (variable / forgetting)
  Mat P_;      ///< A^{-1} (variable / forgetting)
  Vec eps_, g_, yu_;             ///< per-step buffers
  mutable Vec xi_buf_;           ///< regressorBuffer()
  int since_resync_ = 0;
  double Ts_ = 1e-3;
  double last_eps_ = 0.0;

 private:
  /// Regressor block x_{k} = Ad x_{k-1} + B0 v_{k-1} + B1 (v_k - v_{k-1}), out = C x + D v,
  /// stored as Bp = B0 - B1 and B1 (B1 = 0 for zoh).
  struct Regressor {
    Mat Ad, B1, Bp, C, D;
    bool foh = false;
    Vec x, prev, tmp, out;
    bool has_prev = false;
    int inputs() const { return static_cast<int>(D.cols()); }
    void reset() {
      x.setZero(Ad.rows());
      has_prev = false;
    }
  } reg_;
  int v1_states_ = 0;  ///< number of leading v1_ states that are xi_v (the rest: prefilter copy)
  void resetGain();
};

/// Miyamura–Kimura (SISO) / Alali et al. (MIMO) gradient FEL, eqs. (1)–(4):
/// xi = [V r; V u_ff; r], Theta = [C D K], Theta' = alpha u_fb xi^T (fixed gain only).
class FelGradientLaw : public LinearFelLaw {
 public:
  FelGradientLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  std::string id() const override { return "fel_gradient"; }
  void fillRegressor(const LawInput& in, Vec& xi) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<FelGradientLaw>(*this); }
};

/// Muramatsu–Watanabe SISO FEL without positive realness, eqs. (7)–(9):
/// xi = [V r; V u; r], eps = (1/ell) u - theta^T xi~, theta' = alpha xi~ eps (ell default L).
class FelMuramatsuLaw : public LinearFelLaw {
 public:
  FelMuramatsuLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  std::string id() const override { return "fel_muramatsu"; }
  void fillRegressor(const LawInput& in, Vec& xi) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<FelMuramatsuLaw>(*this); }
};

/// PIT-FEL (Ch. 3), eqs. (29)–(35): xi = [V w; V u_g; r; xi_w], u_g = F xi_f + G xi_g,
/// Theta = [F G H J], Theta' = alpha u_fb xi^T. fb_reference = w, fb_reference_dot = w'
/// (derivative-feedback variant of Fig. 17 when the controller has derivative_gain).
class PitFelLaw : public LinearFelLaw {
 public:
  PitFelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  std::string id() const override { return "pit_fel"; }
  void fillRegressor(const LawInput& in, Vec& xi) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<PitFelLaw>(*this); }

 private:
  Vec ug_;  ///< u_g = F xi_f + G xi_g (buffer)
};

/// Improved PIT-FEL (Ch. 4), eqs. (61)–(74): xi = [xi_v (V w); xi_w; xi_g (V u); r],
/// Theta = [F G H], error model with ell (default: the prefilter polynomial of the largest
/// degree, so (1/ell) L e = e in SISO). Optional Block B test loop (Fig. 82, spec §7.3):
/// u_2 = K_fb (w - y_2) + G(t) xi_g2, xi_g2' = A_f xi_g2 + B_f u_2, y_2 = P u_2, with the same
/// G(t) as the law; its output is reported as status value "block_b_y2_abs".
class PitFelImprovedLaw : public LinearFelLaw {
 public:
  PitFelImprovedLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts,
                    const Plant* plant = nullptr, const FeedbackController* controller = nullptr);
  PitFelImprovedLaw(const PitFelImprovedLaw& o);
  std::string id() const override { return "pit_fel_improved"; }
  void fillRegressor(const LawInput& in, Vec& xi) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  void reset() override;
  void start() override;
  LawStatus status() const override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<PitFelImprovedLaw>(*this); }
  bool hasBlockB() const { return bb_plant_ != nullptr; }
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
};

/// Virtual FEL (Ch. 5), eqs. (116)–(132): the learner sits in front of the closed loop,
/// fb_reference = u~ = Theta xi, u_ff = 0, xi = [V w; V u~; w; w'; ...; w^(rho_bar)],
/// Theta = [F G H J_1 .. J_rho_bar], learning from the virtual error e~ = w - y through the
/// error model with monic ell of degree rho_bar (default: the monic prefilter polynomial).
/// Default Theta(0): H = I (starts as FB with the prefiltered reference).
class VfelLaw : public LinearFelLaw {
 public:
  VfelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  std::string id() const override { return "vfel"; }
  void fillRegressor(const LawInput& in, Vec& xi) const override;
  LawOutput output(const LawInput& in) const override;
  void update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) override;
  std::vector<std::string> columnLabels() const override;
  CMat feedforwardAt(const Mat& theta, std::complex<double> s) const override;
  TrueValues trueValues(const InverseModel& inv) const override;
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<VfelLaw>(*this); }
  int rhoBar() const { return rho_bar_; }

 private:
  int rho_bar_ = 0;
};

// ---------------------------------------------------------------------------------------------
// Plant models for true values
// ---------------------------------------------------------------------------------------------

/// SISO entries of C (sI - A)^{-1} B + D as transfer functions (Faddeev–LeVerrier).
TfMatrix ssToTf(const StateSpace& ss);
/// Unity negative feedback of P K in series with nothing: P~ = (I + P K)^{-1} P K as a state
/// space (plant first in the state vector). @pre sizes fit.
StateSpace closedLoop(const StateSpace& plant, const StateSpace& controller);
/// Inverse model of P (FEL laws): P^{-1}(s) from the TF matrix and its polynomial part.
/// @throws Error if P is not square or not invertible at the sample points.
InverseModel plantInverseModel(const TfMatrix& P);
/// Inverse model of the closed loop P~ = (I + P K)^{-1} P K (VFEL): P~^{-1} = (P K)^{-1} + I,
/// evaluated pointwise (no polynomial part).
InverseModel closedLoopInverseModel(const TfMatrix& P, const TfMatrix& K);

}  // namespace fel
