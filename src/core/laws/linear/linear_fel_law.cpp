// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

#include <limits>
#include "feedback_error_learning/core/lti/gemv.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

using cd = std::complex<double>;

LinearFelLaw::LinearFelLaw(std::string id, LinearFelParams p, const Prefilter::Params& pre,
                           int inputs, double Ts)
    : p_(std::move(p)), pre_(pre), inputs_(inputs), id_(std::move(id)), Ts_(Ts) {
  require(Ts > 0.0, "Ts must be > 0");
  pre_.validate();
  m_ = static_cast<int>(pre_.L.size());
  require(inputs_ > 0, "the plant needs at least one input");
  for (const auto& l : pre_.L) {
    rho_j_.push_back(l.degree());
    rho_ += l.degree();
    rho_max_ = std::max(rho_max_, l.degree());
  }
  // FF filter f(s): monic Hurwitz, nu = deg f (every thesis example states f).
  requireKey(!p_.f.isZero(), "f", "must be a nonzero polynomial");
  requireKey(std::abs(p_.f.leading() - 1.0) < 1e-12, "f",
             "must be monic (leading coefficient 1), got " + std::to_string(p_.f.leading()));
  requireKey(p_.f.isHurwitz(), "f", "must be Hurwitz (all roots in Re s < 0)");
  nu_ = p_.f.degree();
  gain_ = AdaptationGain(p_.gain);
  if (nu_ > 0) {
    // A_f = I_m ⊗ companion(f), B_f = I_m ⊗ e_nu; the state is the filter output xi.
    StateSpace ss;
    ss.A = Mat::Zero(m_ * nu_, m_ * nu_);
    ss.B = Mat::Zero(m_ * nu_, m_);
    for (int j = 0; j < m_; ++j) {
      const int o = j * nu_;
      for (int i = 0; i + 1 < nu_; ++i) ss.A(o + i, o + i + 1) = 1.0;
      for (int i = 0; i < nu_; ++i) ss.A(o + nu_ - 1, o + i) = -p_.f.coeff(i);
      ss.B(o + nu_ - 1, j) = 1.0;
    }
    ss.C = Mat::Identity(m_ * nu_, m_ * nu_);
    ss.D = Mat::Zero(m_ * nu_, m_);
    v1_ = LtiBlock(ss, Ts);
    v2_ = LtiBlock(ss, Ts);
  }
}

void LinearFelLaw::initTheta(const Mat& default_theta0) {
  if (p_.theta0.size() == 0) {
    theta_init_ = default_theta0;
  } else if (p_.theta0.size() == 1 && default_theta0.size() != 1) {
    theta_init_ = Mat::Constant(default_theta0.rows(), default_theta0.cols(), p_.theta0(0, 0));
  } else {
    requireKey(p_.theta0.rows() == default_theta0.rows() && p_.theta0.cols() == default_theta0.cols(),
               "theta0", "must be " + std::to_string(default_theta0.rows()) + "x" +
                   std::to_string(default_theta0.cols()) + " (columns: the regressor), got " +
                   std::to_string(p_.theta0.rows()) + "x" + std::to_string(p_.theta0.cols()));
    theta_init_ = p_.theta0;
  }
  theta_ = theta_init_;
  gain_.reset(theta_init_);
}

void LinearFelLaw::tieG(int c0, int k) {
  if (!p_.g_tied || m_ == 1 || nu_ == 0) return;  // I_1 ⊗ Ḡ = Ḡ: nothing to tie
  gain_.setStructure(ThetaStructure::kroneckerTied(m_, k, c0, nu_));
}

void LinearFelLaw::setRegressor(const TfMatrix& tf) {
  reg_ = ErrorModelRegressor(tf, m_, Ts_, p_.regressor_hold);
}

void LinearFelLaw::driveV1ThroughPrefilter() {
  if (nu_ == 0) return;
  const int a = m_ * nu_;
  StateSpace ss;
  ss.A = Mat::Zero(a + rho_, a + rho_);
  ss.B = Mat::Zero(a + rho_, m_);
  ss.A.topLeftCorner(a, a) = v1_.continuous().A;
  int o = a;
  for (int j = 0; j < m_; ++j) {
    const Polynomial& l = pre_.L[static_cast<size_t>(j)];
    const int rj = l.degree();
    const double c = l.leading();
    const int vin = j * nu_ + nu_ - 1;  // B_f entry of channel j
    if (rj == 0) {
      ss.B(vin, j) = 1.0 / c;  // w_j = r_j / c_j
      continue;
    }
    const Polynomial lm = l.monic();
    for (int i = 0; i + 1 < rj; ++i) ss.A(o + i, o + i + 1) = 1.0;
    for (int i = 0; i < rj; ++i) ss.A(o + rj - 1, o + i) = -lm.coeff(i);
    ss.B(o + rj - 1, j) = 1.0;
    ss.A(vin, o) = 1.0 / c;  // B_f C_w: w_j = x_{w,j,1} / c_j
    o += rj;
  }
  ss.C = Mat::Identity(a + rho_, a + rho_);
  ss.D = Mat::Zero(a + rho_, m_);
  v1_ = LtiBlock(ss, Ts_);
  v1_states_ = a;
}

Eigen::VectorBlock<const Vec> LinearFelLaw::v1State() const {
  const Vec& x = v1_.state();
  return x.head(v1_states_ > 0 ? v1_states_ : x.size());
}
void LinearFelLaw::stepV1(const Vec& in) { if (nu_ > 0) v1_.step(in); }
void LinearFelLaw::stepV2(const Vec& in) { if (nu_ > 0) v2_.step(in); }

TransferFunction LinearFelLaw::tfOver(int k, const Polynomial& den, double gain) {
  return TransferFunction(Polynomial::monomial(k) * gain, den);
}

void LinearFelLaw::addLabels(std::vector<std::string>& v, const std::string& block, int n) {
  for (int i = 0; i < n; ++i) v.push_back(block + "[" + std::to_string(i) + "]");
}

void LinearFelLaw::reset() {
  theta_ = theta_init_;
  gain_.reset(theta_init_);
  start();
  last_eps_sq_ = 0.0;
  updates_ = 0;
}

void LinearFelLaw::start() {
  v1_.reset();
  v2_.reset();
  if (!reg_.empty()) reg_.reset();
}

void LinearFelLaw::gradientStep(const Vec& teach, const Vec& xi, double Ts) {
  if (!learning_enabled_) return;
  last_eps_sq_ = teach.squaredNorm();
  gain_.gradientStep(theta_, teach, xi, Ts);
  ++updates_;
}

void LinearFelLaw::errorModelStep(double Ts) {
  const Vec& ro = reg_.advance(yu_);
  const auto k = theta_.cols();
  const auto target = ro.tail(m_);
  const auto xit = ro.head(k);
  eps_ = target;
  eps_.noalias() -= theta_ * xit;
  last_eps_sq_ = eps_.squaredNorm();  // the root when asked (epsilonNorm): off the step's path
  if (!learning_enabled_) return;
  ++updates_;
  gain_.errorModelStep(theta_, eps_, target, xit, Ts);
}

void LinearFelLaw::outputInto(const LawInput& in, LawOutput& o) const {
  o.fb_reference = in.w;
  if (in.w_derivs.rows() > 1) o.fb_reference_dot = in.w_derivs.row(1).transpose();
  else o.fb_reference_dot.resize(0);
  gemv(theta_, regressorBuffer(in), o.u_ff);
}

void LinearFelLaw::setGain(const std::string& name, double value) {
  AdaptationGain::Params g = gain_.params();
  g.setGain(name, value);  // throws (naming the key) before anything changes
  gain_.setParams(g);
}

LawStatus LinearFelLaw::status() const {
  LawStatus s = LearningLaw::status();
  s.gain_type = gainTypeName(gain_.type());
  s.epsilon_norm = epsilonNorm();
  return s;
}

double LinearFelLaw::parameterMaxAbs() const {
  // max |Theta_ij| (exact in any order), or inf when an entry is not finite; one pass (the
  // guard asks every step).
  const double* t = theta_.data();
  double mx = 0.0;
  for (Eigen::Index i = 0; i < theta_.size(); ++i) {
    if (!std::isfinite(t[i])) return std::numeric_limits<double>::infinity();
    mx = std::max(mx, std::abs(t[i]));
  }
  return mx;
}

std::map<std::string, Mat> LinearFelLaw::parameters() const {
  std::map<std::string, Mat> p{{"theta", theta_}};
  if (gain_.hasInformation()) {
    p["A"] = gain_.information();
    p["B"] = gain_.informationTarget();
  }
  return p;
}

void LinearFelLaw::parametersInto(std::map<std::string, Mat>& out) const {
  ParameterFill f(out);
  f.block("", "theta", theta_);
  if (gain_.hasInformation()) {
    f.block("", "A", gain_.information());
    f.block("", "B", gain_.informationTarget());
  }
  if (!f.complete()) out = parameters();
}

void LinearFelLaw::saveState(StateWriter& w) const {
  w.mat("theta", theta_);
  w.vec("v1", v1_.state());
  w.vec("v2", v2_.state());
  if (!reg_.empty()) reg_.saveState(w.sub("regressor."));
  gain_.saveState(w.sub("gain."));
  w.scalar("last_eps", epsilonNorm());
}

void LinearFelLaw::loadState(const StateReader& r) {
  theta_ = r.mat("theta", theta_.rows(), theta_.cols());
  if (v1_.numStates()) v1_.setState(r.vec("v1", v1_.numStates()));
  else r.vec("v1", 0);
  if (v2_.numStates()) v2_.setState(r.vec("v2", v2_.numStates()));
  else r.vec("v2", 0);
  if (!reg_.empty()) reg_.loadState(r.sub("regressor."));
  gain_.loadState(r.sub("gain."));
  const double e = r.scalar("last_eps");
  last_eps_sq_ = e * e;  // sqrt(e e) = e exactly (no over- or underflow at these sizes)
}

void LinearFelLaw::setParameters(const std::map<std::string, Mat>& p) {
  const int k = static_cast<int>(theta_.cols());
  for (const auto& kv : p) {
    const Mat& v = kv.second;
    if (kv.first == "theta") {
      require(v.rows() == m_ && v.cols() == k, "law '" + id() + "': block 'theta' must be " +
                                                   std::to_string(m_) + "x" + std::to_string(k));
    } else if ((kv.first == "A" || kv.first == "B") && gain_.hasInformation()) {
      // k x k and m x k; with a tied structure p x p and 1 x p (AdaptationGain).
      const Mat& ref = kv.first == "A" ? gain_.information() : gain_.informationTarget();
      require(v.rows() == ref.rows() && v.cols() == ref.cols(),
              "law '" + id() + "': block '" + kv.first + "' must be " + std::to_string(ref.rows()) +
                  "x" + std::to_string(ref.cols()));
    } else {
      throw Error("law '" + id() + "' has no parameter block '" + kv.first + "' (blocks: theta" +
                  (gain_.hasInformation() ? ", A, B" : "") + ")");
    }
    require(v.allFinite(), "law '" + id() + "': block '" + kv.first + "' is not finite");
  }
  const bool hasA = p.count("A") > 0, hasB = p.count("B") > 0;
  require(hasA == hasB, "law '" + id() + "': blocks 'A' and 'B' must be given together");
  if (hasA) {
    const Mat& A = p.at("A");
    Eigen::LLT<Mat> llt(A);
    require(llt.info() == Eigen::Success && (A - A.transpose()).norm() <= 1e-9 * (1.0 + A.norm()),
            "law '" + id() + "': block 'A' must be symmetric positive definite");
  }
  if (hasA) gain_.setInformation(p.at("A"), p.at("B"), theta_);
  if (p.count("theta")) {
    Mat th = p.at("theta");
    try {
      gain_.followTheta(th);  // keep Theta = B A^{-1} (and the structure)
    } catch (const Error& e) {
      throw Error("law '" + id() + "': block 'theta': " + e.detail());
    }
    theta_ = th;
  }
}

// ---------------------------------------------------------------------------------------------
// Continuous time
// ---------------------------------------------------------------------------------------------
void LinearFelLaw::regressorInput(const LawOutput&, const LawFeedback& fb, Vec& yu) const {
  yu.resize(2 * m_);
  yu << fb.y, fb.u;
}

int LinearFelLaw::continuousStates() const {
  return offGain() + gain_.continuousSize(m_, static_cast<int>(theta_.cols()));
}

void LinearFelLaw::packContinuous(Eigen::Ref<Vec> x) const {
  x.head(v1_.numStates()) = v1_.state();
  x.segment(offV2(), v2_.numStates()) = v2_.state();
  if (!reg_.empty()) x.segment(offReg(), reg_.numStates()) = reg_.state();
  packExtra(x.segment(offExtra(), extraStates()));
  gain_.packContinuous(theta_, x.tail(x.size() - offGain()));
}

void LinearFelLaw::unpackContinuous(const Eigen::Ref<const Vec>& x) {
  if (v1_.numStates()) v1_.setState(x.head(v1_.numStates()));
  if (v2_.numStates()) v2_.setState(x.segment(offV2(), v2_.numStates()));
  if (!reg_.empty()) reg_.setState(x.segment(offReg(), reg_.numStates()));
  unpackExtra(x.segment(offExtra(), extraStates()));
  gain_.unpackContinuous(x.tail(x.size() - offGain()), theta_);
}

void LinearFelLaw::continuousOutput(const LawInput& in, const Eigen::Ref<const Vec>& x,
                                    LawOutput& out) const {
  gain_.thetaAt(x.tail(x.size() - offGain()), th_c_);
  xi_c_.resize(th_c_.cols());
  const int n1 = v1_states_ > 0 ? v1_states_ : v1_.numStates();
  fillRegressor(in, x.head(n1), x.segment(offV2(), v2_.numStates()), xi_c_);
  thxi_c_.noalias() = th_c_ * xi_c_;
  if (seriesOutput()) {
    out.fb_reference = thxi_c_;
    out.fb_reference_dot.resize(0);
    out.u_ff.setZero(inputs_);
    return;
  }
  out.fb_reference = in.w;
  if (in.w_derivs.rows() > 1) out.fb_reference_dot = in.w_derivs.row(1).transpose();
  else out.fb_reference_dot.resize(0);
  out.u_ff = thxi_c_;
}

void LinearFelLaw::continuousErrorModel(const LawOutput& out, const LawFeedback& fb,
                                        const Eigen::Ref<const Vec>& x) const {
  // [xi~; (1/ell) u] = C x_reg + D [y; u_learn]; eps = (1/ell) u - Theta xi~.
  regressorInput(out, fb, yu_c_);
  const StateSpace& ss = reg_.continuousModel();
  ro_c_.noalias() = ss.C * x.segment(offReg(), reg_.numStates());
  ro_c_.noalias() += ss.D * yu_c_;
  eps_c_ = ro_c_.tail(m_);
  eps_c_.noalias() -= th_c_ * ro_c_.head(th_c_.cols());
}

void LinearFelLaw::continuousDerivative(const LawInput& in, const LawOutput& out, const LawFeedback& fb,
                                        const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> dx) const {
  // th_c_, xi_c_ are those of continuousOutput() at this x.
  if (nu_ > 0) {
    const StateSpace& s1 = v1_.continuous();
    dx.head(v1_.numStates()).noalias() = s1.A * x.head(v1_.numStates());
    dx.head(v1_.numStates()).noalias() += s1.B * in.r;
    v2Input(out, fb, th_c_, xi_c_, v2in_c_);
    const StateSpace& s2 = v2_.continuous();
    const int n2 = v2_.numStates();
    dx.segment(offV2(), n2).noalias() = s2.A * x.segment(offV2(), n2);
    dx.segment(offV2(), n2).noalias() += s2.B * v2in_c_;
  }
  if (!reg_.empty()) {
    continuousErrorModel(out, fb, x);
    const StateSpace& ss = reg_.continuousModel();
    const int nr = reg_.numStates();
    dx.segment(offReg(), nr).noalias() = ss.A * x.segment(offReg(), nr);
    dx.segment(offReg(), nr).noalias() += ss.B * yu_c_;
  }
  if (extraStates() > 0)
    extraDerivative(in, th_c_, x.segment(offExtra(), extraStates()), dx.segment(offExtra(), extraStates()));
  auto dq = dx.tail(dx.size() - offGain());
  if (!learning_enabled_) {
    dq.setZero();
    return;
  }
  if (reg_.empty()) {
    gain_.gradientDerivative(fb.u_fb, xi_c_, dq);
  } else {
    const auto k = th_c_.cols();
    gain_.errorModelDerivative(x.tail(x.size() - offGain()), eps_c_, ro_c_.tail(m_), ro_c_.head(k), dq);
  }
}

void LinearFelLaw::continuousSample(const LawInput& in, const LawFeedback& fb, const Eigen::Ref<const Vec>& x) {
  theta_ = th_c_;
  if (extraStates() > 0) extraSample(in, x.segment(offExtra(), extraStates()));
  if (!learning_enabled_) return;
  ++updates_;
  if (reg_.empty()) {
    last_eps_sq_ = fb.u_fb.squaredNorm();
  } else {
    if (seriesOutput()) out_c_.fb_reference = thxi_c_;  // same size every sample: no allocation
    continuousErrorModel(out_c_, fb, x);
    last_eps_sq_ = eps_c_.squaredNorm();
  }
}

}  // namespace fel
