// SPDX-License-Identifier: BSD-3-Clause
/// @file linear_fel_law.hpp
/// The shared base of the linear FEL family of Noguchi 2011 (doc/methods.md, "Linear FEL"):
///
/// | id                | thesis                          | FF regressor xi                          | learning |
/// |-------------------|---------------------------------|------------------------------------------|----------|
/// | fel_gradient      | Miyamura–Kimura / Alali, (1)–(4) | [V r; V u_ff; r]                         | dTheta = alpha u_fb xi^T |
/// | fel_muramatsu     | Muramatsu–Watanabe, (7)–(9)     | [V r; V u; r]                            | error model, fixed |
/// | pit_fel           | Ch. 3, (29)–(35), Fig. 17       | [V w; V u_g; r; xi_w]                    | dTheta = alpha u_fb xi^T |
/// | pit_fel_improved  | Ch. 4, (61)–(74)                | [V w; xi_w; V u; r]                      | error model: fixed / variable / forgetting |
/// | vfel              | Ch. 5, (116)–(132)              | [V w; V u~; w, w', ..., w^(rho_bar)]     | error model: fixed / variable / forgetting |
///
/// V = I_m ⊗ [1, s, ..., s^{nu-1}]^T / f(s) (controllable canonical, nu = deg f), xi_w the
/// prefilter state (Prefilter: xi_{w,j,k} = s^{k-1}/l_j^monic r_j), u_g = F xi_f + G xi_g.
/// The error-model laws learn through an ErrorModelRegressor, every law through an
/// AdaptationGain. Each law lives in its own file (fel_gradient.hpp, ..., vfel.hpp).
///
/// Per-step order: output(in_k) = Theta_k xi_k (const); update(in_k, out_k, fb_k) learns
/// with the step-k signals (Theta_k -> Theta_{k+1}) and then steps every filter to k+1.
///
/// Continuous time (LearningLaw's continuous form): the state is [V1 | V2 | regressor block |
/// law extras (Block B) | the gain's q], the filters' continuous realizations driven as in the
/// sampled update(), the parameters by AdaptationGain::gradientDerivative /
/// errorModelDerivative.
#pragma once

#include <cmath>

#include <complex>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "feedback_error_learning/core/laws/learning_law.hpp"
#include "feedback_error_learning/core/laws/linear/adaptation_gain.hpp"
#include "feedback_error_learning/core/laws/linear/error_model_regressor.hpp"
#include "feedback_error_learning/core/laws/prefilter.hpp"
#include "feedback_error_learning/core/lti/inverse_model.hpp"
#include "feedback_error_learning/core/lti/lti_block.hpp"

namespace fel {

/// Parameters shared by the linear FEL laws (YAML: compensator.laws.<id>.*). Every check
/// names its key (relative to the law's section) in the thrown Error.
struct LinearFelParams {
  AdaptationGain::Params gain;              ///< gain, alpha, sigma, lambda, resync_steps
  Polynomial f{std::vector<double>{1.0}};  ///< FF filter polynomial, monic Hurwitz, nu = deg f
  Polynomial ell{std::vector<double>{}};   ///< error-model filter; zero polynomial = default
  int rho_bar = -1;         ///< VFEL: highest w derivative fed forward (-1: max prefilter degree)
  Mat theta0;               ///< Theta(0); empty = law default (0, VFEL: H = I)
  /// pit_fel_improved: simulate the Block B test loop of Fig. 82 (needs plant + controller).
  bool block_b = false;
  /// Error-model laws: how the measured y is held between samples in the regressor block
  /// (YAML regressor_hold: foh | zoh; see ErrorModelRegressor).
  Hold regressor_hold = Hold::kFoh;
  /// pit_fel_improved: G = I_m ⊗ Ḡ, nu parameters shared by the m channels, as Ch. 4 defines it
  /// (Sec. 4.2, (61)-(62); YAML g_structure: tied), or a full m x m nu block (g_structure: full).
  /// The two differ only for MIMO plants with nu > 0. Default tied, as printed; VFEL ignores it
  /// (Ch. 5 defines its G as a general m x m nu block).
  bool g_tied = true;
};

/// Result of a true-value computation.
struct TrueValues {
  Mat theta;             ///< least-squares (min-norm when not unique) solution Theta_0
  int nullity = 0;       ///< dimension of the solution family (0: unique)
  double residual = 0.0; ///< relative residual of the identity on the sample points
  bool exact() const { return residual < 1e-8; }
};

/// Base of the five laws: owns the V filters, the regressor block, Theta and the gain.
class LinearFelLaw : public LearningLaw {
 public:
  LinearFelLaw(const LinearFelLaw& o) = default;
  LinearFelLaw& operator=(const LinearFelLaw&) = delete;

  std::string id() const override { return id_; }
  int numChannels() const override { return m_; }
  int numInputs() const override { return inputs_; }
  void reset() override;
  /// Zeroes the signal filters (a law that was inactive has stale filter states); keeps Theta.
  void start() override;
  /// The 2-DOF FEL output (all laws but VFEL): fb_reference = w, fb_reference_dot = w'
  /// (when the prefilter provides it), u_ff = Theta_k xi_k.
  void outputInto(const LawInput& in, LawOutput& out) const override;
  LawStatus status() const override;
  double parameterMaxAbs() const override;
  double epsilonNorm() const override { return std::sqrt(last_eps_sq_); }
  /// "theta" (always); "A", "B" (information matrix, variable / forgetting gain).
  std::map<std::string, Mat> parameters() const override;
  void parametersInto(std::map<std::string, Mat>& out) const override;
  void setParameters(const std::map<std::string, Mat>& p) override;
 protected:
  /// theta, the V filters, the error-model regressor, the gain's matrices, the last |eps|.
  void saveState(StateWriter& w) const override;
  void loadState(const StateReader& r) override;
 public:
  /// The adaptation gain's run-time gains (fixed: alpha; variable: sigma; forgetting: sigma,
  /// lambda), see AdaptationGain::Params::gains().
  std::vector<TunableGain> gains() const override { return gain_.params().gains(); }
  void setGain(const std::string& name, double value) override;

  bool hasContinuousForm() const override { return true; }
  int continuousStates() const override;
  void packContinuous(Eigen::Ref<Vec> x) const override;
  void unpackContinuous(const Eigen::Ref<const Vec>& x) override;
  void continuousOutput(const LawInput& in, const Eigen::Ref<const Vec>& x, LawOutput& out) const override;
  void continuousDerivative(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                            const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> dx) const override;
  void continuousSample(const LawInput& in, const LawFeedback& fb, const Eigen::Ref<const Vec>& x) override;

  /// The configured parameters (p.gain as configured; the current gains: gains()).
  const LinearFelParams& params() const { return p_; }
  GainType gainType() const { return gain_.type(); }
  int nu() const { return nu_; }
  /// Number of learned parameters (Noguchi's parameter counts, e.g. Sec. 3.3: 3 against 5).
  /// With G = I_m ⊗ Ḡ tied (pit_fel_improved, MIMO), the free ones.
  virtual int numParameters() const {
    return gain_.structured() ? gain_.structure().params : static_cast<int>(theta_.size());
  }
  const Mat& theta() const { return theta_; }
  /// The FF regressor xi_k at the law input (size theta().cols()).
  Vec regressor(const LawInput& in) const {
    Vec xi(theta_.cols());
    fillRegressor(in, v1State(), v2State(), xi);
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
  /// @throws Error naming the key (relative to compensator.laws.<id>) on a bad parameter.
  LinearFelLaw(std::string id, LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts);
  /// Writes xi into xi (sized theta().cols() by the caller; no allocation) from the law input
  /// and the states of the V1 filter (its xi_v part) and the V2 filter.
  virtual void fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1,
                             const Eigen::Ref<const Vec>& v2, Vec& xi) const = 0;
  /// xi_k in a reused member buffer (the per-step path allocates nothing).
  const Vec& regressorBuffer(const LawInput& in) const {
    xi_buf_.resize(theta_.cols());
    fillRegressor(in, v1State(), v2State(), xi_buf_);
    return xi_buf_;
  }
  /// @name What the continuous form needs to know of a law (the sampled update() does the same)
  ///@{
  /// The V2 filter's input: u_ff (fel_gradient), u (fel_muramatsu, pit_fel_improved), u_g
  /// (pit_fel), u~ (vfel); theta and xi at this instant.
  virtual void v2Input(const LawOutput& out, const LawFeedback& fb, const Mat& theta, const Vec& xi,
                       Vec& v) const = 0;
  /// The regressor block's input [y; u_learn] (default [y; u]; vfel: [y; u~]).
  virtual void regressorInput(const LawOutput& out, const LawFeedback& fb, Vec& yu) const;
  /// True for VFEL: Theta xi is the controller's reference, u_ff = 0.
  virtual bool seriesOutput() const { return false; }
  /// Extra states of the law (pit_fel_improved's Block B), after the regressor block's.
  virtual int extraStates() const { return 0; }
  virtual void packExtra(Eigen::Ref<Vec>) const {}
  virtual void unpackExtra(const Eigen::Ref<const Vec>&) {}
  virtual void extraDerivative(const LawInput&, const Mat& /*theta*/, const Eigen::Ref<const Vec>&,
                               Eigen::Ref<Vec>) const {}
  virtual void extraSample(const LawInput&, const Eigen::Ref<const Vec>&) {}
  ///@}
  /// Ties G = I_m ⊗ Ḡ in the columns [c0, c0 + m nu) of the m x k Theta when p_.g_tied (before
  /// initTheta; nothing to tie in SISO or with nu = 0).
  void tieG(int c0, int k);
  /// The gain's structure (full unless tieG tied it).
  const AdaptationGain& gain() const { return gain_; }
  /// Builds the regressor block from the TF matrix [y; u_learn] -> [xi~; (1/ell) u_learn].
  void setRegressor(const TfMatrix& tf);
  /// Sets the default Theta(0) unless p_.theta0 is given (checked against the size).
  void initTheta(const Mat& default_theta0);
  /// Learning step: gradient law Theta += alpha Ts teach xi^T.
  void gradientStep(const Vec& teach, const Vec& xi, double Ts);
  /// Learning step of the error-model laws for the measured [y; u_learn] (yu_): advances the
  /// regressor block and learns from eps = (1/ell) u - Theta xi~.
  void errorModelStep(double Ts);
  /// Replaces the V1 filter by the cascade V(s) W(s) driven by the held r (A_F, B_F of Fig. 38),
  /// so that xi_v = V w is exact for the held r instead of a ZOH of the continuous w.
  void driveV1ThroughPrefilter();
  Eigen::VectorBlock<const Vec> v1State() const;
  const Vec& v2State() const { return v2_.state(); }
  /// The V2 filter block (its realization; pit_fel_improved's Block B copies it).
  const LtiBlock& v2Block() const { return v2_; }
  void stepV1(const Vec& in);
  void stepV2(const Vec& in);
  /// s^k gain / den.
  static TransferFunction tfOver(int k, const Polynomial& den, double gain = 1.0);
  /// Labels block[0] .. block[n-1] appended to v.
  static void addLabels(std::vector<std::string>& v, const std::string& block, int n);
  /// Solves Theta basis(s) = target(s) over the sample points in least squares (Theta real,
  /// min-norm in column-normalised coordinates), with nullity and relative residual.
  static TrueValues solveIdentity(int m, int kappa,
                                  const std::function<CMat(std::complex<double>)>& basis,
                                  const std::function<CMat(std::complex<double>)>& target);
  /// solveIdentity with Theta restricted to a structure (tied entries share a parameter).
  static TrueValues solveIdentity(const ThetaStructure& st,
                                  const std::function<CMat(std::complex<double>)>& basis,
                                  const std::function<CMat(std::complex<double>)>& target);
  /// A^{-1} B by LU.
  static CMat solveLeft(const CMat& A, const CMat& B) { return A.partialPivLu().solve(B); }

  // What the laws need to know of the structure (set by the base constructor).
  const LinearFelParams p_;
  const Prefilter::Params pre_;
  int m_ = 1, inputs_ = 1, nu_ = 0;
  int rho_ = 0, rho_max_ = 0;  ///< sum and maximum of the prefilter degrees
  std::vector<int> rho_j_;     ///< prefilter degree per channel
  Vec yu_;                     ///< [y; u_learn] of the error-model laws (per-step buffer)

 private:
  std::string id_;
  double Ts_ = 1e-3;
  Mat theta_, theta_init_;
  AdaptationGain gain_;
  ErrorModelRegressor reg_;
  LtiBlock v1_, v2_;  ///< V-filter blocks (state = xi, input = driving signal); empty when nu = 0
  int v1_states_ = 0; ///< number of leading v1_ states that are xi_v (the rest: prefilter copy)
  Vec eps_;
  mutable Vec xi_buf_;
  double last_eps_sq_ = 0.0;  ///< |eps|^2 of the last update (|teach|^2 for the gradient laws)
  // Continuous-time scratch: Theta, xi at the state of the last continuousOutput().
  mutable Mat th_c_;
  mutable Vec xi_c_, thxi_c_, v2in_c_, yu_c_, ro_c_, eps_c_;
  LawOutput out_c_;  // continuousSample()'s output at the sample
  /// State layout of the continuous form: offsets of V2, the regressor, the extras and q.
  int offV2() const { return v1_.numStates(); }
  int offReg() const { return offV2() + v2_.numStates(); }
  int offExtra() const { return offReg() + (reg_.empty() ? 0 : reg_.numStates()); }
  int offGain() const { return offExtra() + extraStates(); }
  /// The error-model signals at the continuous state (into ro_c_, eps_c_).
  void continuousErrorModel(const LawOutput& out, const LawFeedback& fb,
                            const Eigen::Ref<const Vec>& x) const;
};

}  // namespace fel
