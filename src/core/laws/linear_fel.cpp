// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear_fel.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

using cd = std::complex<double>;

std::string gainTypeName(GainType g) {
  switch (g) {
    case GainType::kFixed: return "fixed";
    case GainType::kVariable: return "variable";
    case GainType::kForgetting: return "forgetting";
  }
  return "fixed";
}

GainType parseGainType(const std::string& s) {
  if (s == "fixed") return GainType::kFixed;
  if (s == "variable") return GainType::kVariable;
  if (s == "forgetting") return GainType::kForgetting;
  throw Error("gain: unknown gain type '" + s + "' (expected fixed, variable or forgetting)");
}

// ---------------------------------------------------------------------------------------------
// LinearFelLaw
// ---------------------------------------------------------------------------------------------
LinearFelLaw::LinearFelLaw(std::string id, LinearFelParams p, const Prefilter::Params& pre,
                           int inputs, double Ts, int /*unused*/, const std::string& key)
    : id_(std::move(id)), key_(key), p_(std::move(p)), pre_(pre), inputs_(inputs), Ts_(Ts) {
  require(Ts > 0.0, key_ + ": Ts must be > 0");
  pre_.validate();
  m_ = static_cast<int>(pre_.L.size());
  require(inputs_ > 0, key_ + ": the plant needs at least one input");
  for (const auto& l : pre_.L) {
    rho_j_.push_back(l.degree());
    rho_ += l.degree();
    rho_max_ = std::max(rho_max_, l.degree());
  }
  // FF filter f(s): monic Hurwitz, nu = deg f (every thesis example states f).
  require(!p_.f.isZero(), key_ + ".f: must be a nonzero polynomial");
  require(std::abs(p_.f.leading() - 1.0) < 1e-12,
          key_ + ".f: must be monic (leading coefficient 1), got " + std::to_string(p_.f.leading()));
  require(p_.f.isHurwitz(), key_ + ".f: must be Hurwitz (all roots in Re s < 0)");
  nu_ = p_.f.degree();
  switch (p_.gain) {
    case GainType::kFixed:
      require(p_.alpha > 0.0 && std::isfinite(p_.alpha), key_ + ".alpha: must be > 0");
      break;
    case GainType::kForgetting:
      require(p_.lambda >= 0.0 && std::isfinite(p_.lambda), key_ + ".lambda: must be >= 0 [1/s]");
      [[fallthrough]];
    case GainType::kVariable:
      require(p_.sigma > 0.0 && std::isfinite(p_.sigma), key_ + ".sigma: must be > 0");
      require(p_.resync_steps >= 1, key_ + ".resync_steps: must be >= 1");
      break;
  }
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

LinearFelLaw::LinearFelLaw(const LinearFelLaw& o) = default;

void LinearFelLaw::initTheta(const Mat& default_theta0) {
  if (p_.theta0.size() == 0) {
    theta_init_ = default_theta0;
  } else if (p_.theta0.size() == 1 && default_theta0.size() != 1) {
    theta_init_ = Mat::Constant(default_theta0.rows(), default_theta0.cols(), p_.theta0(0, 0));
  } else {
    require(p_.theta0.rows() == default_theta0.rows() && p_.theta0.cols() == default_theta0.cols(),
            key_ + ".theta0: must be " + std::to_string(default_theta0.rows()) + "x" +
                std::to_string(default_theta0.cols()) + " (columns: the regressor), got " +
                std::to_string(p_.theta0.rows()) + "x" + std::to_string(p_.theta0.cols()));
    theta_init_ = p_.theta0;
  }
  theta_ = theta_init_;
  resetGain();
}

void LinearFelLaw::resetGain() {
  const int k = static_cast<int>(theta_.cols());
  if (p_.gain == GainType::kFixed) {
    A_.resize(0, 0);
    B_.resize(0, 0);
    return;
  }
  A_ = Mat::Identity(k, k) / p_.sigma;
  B_ = theta_init_ / p_.sigma;
  P_ = Mat::Identity(k, k) * p_.sigma;
  since_resync_ = 0;
}

void LinearFelLaw::resyncGain() {
  const Eigen::LDLT<Mat> ldlt(A_);
  P_ = ldlt.solve(Mat::Identity(A_.rows(), A_.cols()));
  theta_ = ldlt.solve(B_.transpose()).transpose();
  since_resync_ = 0;
}

void LinearFelLaw::setRegressor(const TfMatrix& tf) {
  // Inputs [y (m, first-order hold); u (ZOH)]: exp([[A, B, 0], [0, 0, I], [0, 0, 0]] Ts) gives
  // Phi, Gamma1 = int_0^Ts e^{A s} ds B and Gamma2 = int_0^Ts e^{A s} (Ts - s) ds B.
  const StateSpace ss = tf.realizeByColumn();
  const int n = ss.numStates(), p = ss.numInputs();
  Mat M = Mat::Zero(n + 2 * p, n + 2 * p);
  M.topLeftCorner(n, n) = ss.A;
  M.block(0, n, n, p) = ss.B;
  M.block(n, n + p, p, p) = Mat::Identity(p, p);
  const Mat E = expm(M * Ts_);
  reg_.Ad = E.topLeftCorner(n, n);
  const Mat B0 = E.block(0, n, n, p);
  reg_.B1 = E.block(0, n + p, n, p) / Ts_;
  reg_.B1.rightCols(p - m_).setZero();  // u / u~ columns: held exactly (ZOH)
  if (p_.regressor_hold == LinearFelParams::Hold::kZoh) reg_.B1.setZero();  // y held too
  reg_.foh = p_.regressor_hold == LinearFelParams::Hold::kFoh && reg_.B1.size() > 0;
  reg_.Bp = B0 - reg_.B1;
  reg_.C = ss.C;
  reg_.D = ss.D;
  reg_.reset();
}

const Vec& LinearFelLaw::advanceRegressor(const Vec& v) {
  require(v.size() == reg_.inputs(), "regressor: input has the wrong size");
  if (reg_.has_prev) {
    // x_k = Ad x_{k-1} + B0 v_{k-1} + B1 (v_k - v_{k-1}) = Ad x + (B0 - B1) v_{k-1} + B1 v_k
    reg_.tmp.noalias() = reg_.Ad * reg_.x;
    reg_.tmp.noalias() += reg_.Bp * reg_.prev;
    if (reg_.foh) reg_.tmp.noalias() += reg_.B1 * v;
    reg_.x.swap(reg_.tmp);
  }
  reg_.prev = v;
  reg_.has_prev = true;
  reg_.out.noalias() = reg_.C * reg_.x;
  reg_.out.noalias() += reg_.D * v;
  return reg_.out;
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

TransferFunction LinearFelLaw::tfOver(int k, const Polynomial& den, double gain) const {
  return TransferFunction(Polynomial::monomial(k) * gain, den);
}

void LinearFelLaw::reset() {
  theta_ = theta_init_;
  resetGain();
  start();
  last_eps_ = 0.0;
  updates_ = 0;
}

void LinearFelLaw::start() {
  v1_.reset();
  v2_.reset();
  if (reg_.Ad.size() > 0 || reg_.D.size() > 0) reg_.reset();
}

void LinearFelLaw::gradientStep(const Vec& teach, const Vec& xi, double Ts) {
  if (!learning_enabled_) return;
  last_eps_ = teach.norm();
  theta_.noalias() += (p_.alpha * Ts) * teach * xi.transpose();
  ++updates_;
}

void LinearFelLaw::errorModelStep(const Eigen::Ref<const Vec>& target, const Eigen::Ref<const Vec>& xit,
                                  double Ts) {
  eps_ = target;
  eps_.noalias() -= theta_ * xit;
  last_eps_ = eps_.norm();
  if (!learning_enabled_) return;
  ++updates_;
  if (p_.gain == GainType::kFixed) {
    // Exact over the period with xi~ held: along xi~, eps decays as exp(-alpha |xi~|^2 t).
    const double n2 = xit.squaredNorm();
    const double g = n2 > 1e-300 ? -std::expm1(-p_.alpha * n2 * Ts) / n2 : p_.alpha * Ts;
    theta_.noalias() += (g * eps_) * xit.transpose();
    return;
  }
  double a = 1.0, wgt = Ts;
  if (p_.gain == GainType::kForgetting && p_.lambda > 0.0) {
    a = std::exp(-p_.lambda * Ts);
    wgt = -std::expm1(-p_.lambda * Ts) / p_.lambda;
  }
  // Information form (exactly (72)-(73)): A <- a A + w xi~ xi~^T, B <- a B + w t xi~^T.
  if (a != 1.0) {
    A_ *= a;
    B_ *= a;
  }
  A_.noalias() += (wgt * xit) * xit.transpose();
  B_.noalias() += (wgt * target) * xit.transpose();
  if (++since_resync_ >= p_.resync_steps) {
    // Theta = B A^{-1}; A is symmetric positive definite (sigma^-1 I + Gram), so LDLT.
    resyncGain();
    return;
  }
  // Sherman–Morrison: with c = w / a, P_{k+1} = (P - c g g^T / (1 + c xi~^T g)) / a, g = P xi~,
  // and P_{k+1} xi~ = g / (a (1 + c xi~^T g)); Theta_{k+1} = Theta_k + w eps xi~^T P_{k+1}.
  g_.noalias() = P_ * xit;
  const double c = wgt / a;
  const double d = 1.0 + c * xit.dot(g_);
  P_.noalias() -= ((c / d) * g_) * g_.transpose();
  if (a != 1.0) P_ /= a;
  theta_.noalias() += ((wgt / (a * d)) * eps_) * g_.transpose();
}

LawOutput LinearFelLaw::output(const LawInput& in) const {
  LawOutput o;
  o.fb_reference = in.w;
  if (in.w_derivs.rows() > 1) o.fb_reference_dot = in.w_derivs.row(1).transpose();
  o.u_ff.noalias() = theta_ * regressorBuffer(in);
  return o;
}

LawStatus LinearFelLaw::status() const {
  LawStatus s = LearningLaw::status();
  s.gain_type = gainTypeName(p_.gain);
  s.epsilon_norm = last_eps_;
  return s;
}

std::map<std::string, Mat> LinearFelLaw::parameters() const {
  std::map<std::string, Mat> p{{"theta", theta_}};
  if (p_.gain != GainType::kFixed) {
    p["A"] = A_;
    p["B"] = B_;
  }
  return p;
}

void LinearFelLaw::setParameters(const std::map<std::string, Mat>& p) {
  const int k = static_cast<int>(theta_.cols());
  for (const auto& kv : p) {
    const Mat& v = kv.second;
    if (kv.first == "theta") {
      require(v.rows() == m_ && v.cols() == k, "law '" + id() + "': block 'theta' must be " +
                                                   std::to_string(m_) + "x" + std::to_string(k));
    } else if ((kv.first == "A" || kv.first == "B") && p_.gain != GainType::kFixed) {
      const int rows = kv.first == "A" ? k : m_;
      require(v.rows() == rows && v.cols() == k, "law '" + id() + "': block '" + kv.first +
                                                     "' must be " + std::to_string(rows) + "x" +
                                                     std::to_string(k));
    } else {
      throw Error("law '" + id() + "' has no parameter block '" + kv.first + "' (blocks: theta" +
                  (p_.gain != GainType::kFixed ? ", A, B" : "") + ")");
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
  if (hasA) {
    A_ = p.at("A");
    B_ = p.at("B");
    resyncGain();
  }
  if (p.count("theta")) {
    theta_ = p.at("theta");
    if (p_.gain != GainType::kFixed) {
      B_ = theta_ * A_;  // keep Theta = B A^{-1}
      resyncGain();
    }
  }
}

std::vector<cd> LinearFelLaw::samplePoints() {
  return {cd(0.0, 0.3), cd(0.0, 0.8), cd(0.0, 1.7), cd(0.0, 3.1), cd(0.0, 6.0),
          cd(0.0, 11.0), cd(0.4, 0.5), cd(1.0, 1.0), cd(2.0, -3.0), cd(0.7, 0.0),
          cd(3.0, 7.0), cd(0.2, 2.4), cd(5.0, 0.0), cd(1.5, 4.5)};
}

CMat LinearFelLaw::prefilterAt(cd s) const {
  CMat W = CMat::Zero(m_, m_);
  for (int j = 0; j < m_; ++j) W(j, j) = 1.0 / pre_.L[static_cast<size_t>(j)](s);
  return W;
}

CMat LinearFelLaw::vAt(cd s) const {
  CMat V = CMat::Zero(m_ * nu_, m_);
  const cd fs = p_.f(s);
  for (int j = 0; j < m_; ++j)
    for (int k = 0; k < nu_; ++k) V(j * nu_ + k, j) = std::pow(s, k) / fs;
  return V;
}

CMat LinearFelLaw::xwAt(cd s) const {
  CMat X = CMat::Zero(rho_, m_);
  int o = 0;
  for (int j = 0; j < m_; ++j) {
    const Polynomial lm = pre_.L[static_cast<size_t>(j)].degree() > 0
                              ? pre_.L[static_cast<size_t>(j)].monic()
                              : Polynomial::constant(1.0);
    for (int k = 0; k < rho_j_[static_cast<size_t>(j)]; ++k) X(o + k, j) = std::pow(s, k) / lm(s);
    o += rho_j_[static_cast<size_t>(j)];
  }
  return X;
}

namespace {

/// Solves Theta * basis(s) = target(s) over the sample points in least squares (Theta real,
/// min-norm in column-normalised coordinates), with nullity and relative residual.
TrueValues solveIdentity(int m, int kappa, const std::function<CMat(cd)>& basis,
                         const std::function<CMat(cd)>& target) {
  const auto pts = LinearFelLaw::samplePoints();
  const int cols_per = 2 * m;
  Mat X(kappa, static_cast<int>(pts.size()) * cols_per);
  Mat T(m, X.cols());
  for (size_t i = 0; i < pts.size(); ++i) {
    const CMat b = basis(pts[i]);
    const CMat t = target(pts[i]);
    require(b.rows() == kappa && b.cols() == m && t.rows() == m && t.cols() == m,
            "true values: inconsistent basis size");
    // Weight each sample so that large |target| does not dominate.
    const double w = 1.0 / std::max(1.0, t.cwiseAbs().maxCoeff());
    const int c0 = static_cast<int>(i) * cols_per;
    X.block(0, c0, kappa, m) = w * b.real();
    X.block(0, c0 + m, kappa, m) = w * b.imag();
    T.block(0, c0, m, m) = w * t.real();
    T.block(0, c0 + m, m, m) = w * t.imag();
  }
  TrueValues tv;
  if (kappa == 0) {
    tv.theta = Mat::Zero(m, 0);
    tv.residual = T.cwiseAbs().maxCoeff();
    return tv;
  }
  Vec scale(kappa);
  for (int r = 0; r < kappa; ++r) scale(r) = std::max(X.row(r).norm(), 1e-300);
  const Mat Xs = scale.cwiseInverse().asDiagonal() * X;
  Eigen::JacobiSVD<Mat> svd(Xs.transpose(), Eigen::ComputeThinU | Eigen::ComputeThinV);
  svd.setThreshold(1e-9);
  const Mat thetaS = svd.solve(T.transpose()).transpose();  // m x kappa (scaled coordinates)
  tv.theta = thetaS * scale.cwiseInverse().asDiagonal();
  tv.nullity = kappa - static_cast<int>(svd.rank());
  const Mat res = tv.theta * X - T;
  tv.residual = res.cwiseAbs().maxCoeff() / std::max(1.0, T.cwiseAbs().maxCoeff());
  // Tidy exact zeros / integers printed from round-off.
  for (int i = 0; i < tv.theta.size(); ++i)
    if (std::abs(tv.theta(i)) < 1e-11) tv.theta(i) = 0.0;
  return tv;
}

CMat solveLeft(const CMat& A, const CMat& B) { return A.partialPivLu().solve(B); }

}  // namespace

TrueValues LinearFelLaw::trueValues(const InverseModel&) const {
  throw Error("law '" + id() + "': no true-value structure");
}

double LinearFelLaw::identityError(const Mat& theta, const InverseModel& inv) const {
  double err = 0.0;
  for (const cd s : samplePoints()) {
    const CMat target = inv.inverse(s) * prefilterAt(s);
    const CMat q = feedforwardAt(theta, s);
    err = std::max(err, (q - target).cwiseAbs().maxCoeff() / std::max(1.0, target.cwiseAbs().maxCoeff()));
  }
  return err;
}

// ---------------------------------------------------------------------------------------------
// Shared column labels
// ---------------------------------------------------------------------------------------------
namespace {
void addLabels(std::vector<std::string>& v, const std::string& block, int n) {
  for (int i = 0; i < n; ++i) v.push_back(block + "[" + std::to_string(i) + "]");
}
}  // namespace

// ---------------------------------------------------------------------------------------------
// fel_gradient
// ---------------------------------------------------------------------------------------------
FelGradientLaw::FelGradientLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("fel_gradient", std::move(p), pre, inputs, Ts, 0, "compensator.laws.fel_gradient") {
  require(p_.gain == GainType::kFixed, key_ + ".gain: the gradient law (4) has a fixed gain only");
  require(inputs_ == m_, key_ + ": needs a square plant (" + std::to_string(m_) + " outputs, " +
                             std::to_string(inputs_) + " inputs)");
  initTheta(Mat::Zero(m_, 2 * m_ * nu_ + m_));
}

void FelGradientLaw::fillRegressor(const LawInput& in, Vec& xi) const {
  xi << v1State(), v2State(), in.r;
}


void FelGradientLaw::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) {
  const Vec& xi = regressorBuffer(in);
  gradientStep(fb.u_fb, xi, Ts);
  stepV1(in.r);
  stepV2(out.u_ff);
}

std::vector<std::string> FelGradientLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "C", m_ * nu_);
  addLabels(v, "D", m_ * nu_);
  addLabels(v, "K", m_);
  return v;
}

CMat FelGradientLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s);
  const CMat C = th.leftCols(a).cast<cd>(), D = th.middleCols(a, a).cast<cd>(),
             K = th.rightCols(m_).cast<cd>();
  return solveLeft(CMat::Identity(m_, m_) - D * V, C * V + K);
}

TrueValues FelGradientLaw::trueValues(const InverseModel& inv) const {
  const int a = m_ * nu_;
  return solveIdentity(m_, 2 * a + m_,
                       [&](cd s) {
                         const CMat T = inv.inverse(s) * prefilterAt(s);
                         const CMat V = vAt(s);
                         CMat b(2 * a + m_, m_);
                         b << V, V * T, CMat::Identity(m_, m_);
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

// ---------------------------------------------------------------------------------------------
// fel_muramatsu
// ---------------------------------------------------------------------------------------------
FelMuramatsuLaw::FelMuramatsuLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("fel_muramatsu", std::move(p), pre, inputs, Ts, 0, "compensator.laws.fel_muramatsu") {
  require(m_ == 1 && inputs_ == 1,
          key_ + ": Muramatsu–Watanabe FEL is SISO (the plant has " + std::to_string(m_) + " outputs)");
  const Polynomial& L = pre_.L[0];
  ell_ = p_.ell.isZero() ? L : p_.ell;
  require(ell_.isHurwitz(), key_ + ".ell: must be Hurwitz");
  require(ell_.degree() >= L.degree(), key_ + ".ell: degree " + std::to_string(ell_.degree()) +
                                           " < prefilter degree " + std::to_string(L.degree()) +
                                           " makes L(s)/ell(s) improper");
  const bool same = Polynomial::near(ell_, L, 1e-12);
  const int k = 2 * nu_ + 1;
  TfMatrix tf(k + 1, 2);
  const Polynomial fl = p_.f * ell_;
  for (int i = 0; i < nu_; ++i) {
    tf(i, 0) = same ? tfOver(i, p_.f) : TransferFunction(Polynomial::monomial(i) * L, fl);
    tf(nu_ + i, 1) = tfOver(i, fl);
  }
  tf(2 * nu_, 0) = same ? TransferFunction::gain(1.0) : TransferFunction(L, ell_);
  tf(k, 1) = TransferFunction(Polynomial::constant(1.0), ell_);
  setRegressor(tf);
  initTheta(Mat::Zero(1, k));
}

void FelMuramatsuLaw::fillRegressor(const LawInput& in, Vec& xi) const {
  xi << v1State(), v2State(), in.r;
}


void FelMuramatsuLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  yu_.resize(2);
  yu_ << fb.y, fb.u;
  const Vec& ro = advanceRegressor(yu_);
  const int k = static_cast<int>(theta_.cols());
  errorModelStep(ro.tail(1), ro.head(k), Ts);
  stepV1(in.r);
  stepV2(fb.u);
}

std::vector<std::string> FelMuramatsuLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "c", nu_);
  addLabels(v, "d", nu_);
  addLabels(v, "k", 1);
  return v;
}

CMat FelMuramatsuLaw::feedforwardAt(const Mat& th, cd s) const {
  const CMat V = vAt(s);
  const CMat C = th.leftCols(nu_).cast<cd>(), D = th.middleCols(nu_, nu_).cast<cd>(),
             K = th.rightCols(1).cast<cd>();
  return solveLeft(CMat::Identity(1, 1) - D * V, C * V + K);
}

TrueValues FelMuramatsuLaw::trueValues(const InverseModel& inv) const {
  return solveIdentity(1, 2 * nu_ + 1,
                       [&](cd s) {
                         const CMat T = inv.inverse(s) * prefilterAt(s);
                         const CMat V = vAt(s);
                         CMat b(2 * nu_ + 1, 1);
                         b << V, V * T, CMat::Identity(1, 1);
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

// ---------------------------------------------------------------------------------------------
// pit_fel
// ---------------------------------------------------------------------------------------------
PitFelLaw::PitFelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("pit_fel", std::move(p), pre, inputs, Ts, 0, "compensator.laws.pit_fel") {
  require(p_.gain == GainType::kFixed,
          key_ + ".gain: PIT-FEL (Ch. 3) uses the gradient law (35) with a fixed gain only");
  require(inputs_ == m_, key_ + ": needs a square plant (" + std::to_string(m_) + " outputs, " +
                             std::to_string(inputs_) + " inputs)");
  initTheta(Mat::Zero(m_, 2 * m_ * nu_ + m_ + rho_));
  driveV1ThroughPrefilter();
}

void PitFelLaw::fillRegressor(const LawInput& in, Vec& xi) const {
  xi << v1State(), v2State(), in.r, in.xi_w;
}


void PitFelLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  const Vec& xi = regressorBuffer(in);
  const int a = m_ * nu_;
  // u_g = F xi_f + G xi_g with Theta_k (the internal loop of (31), not the plant input).
  if (nu_ > 0) ug_.noalias() = theta_.leftCols(2 * a) * xi.head(2 * a);
  gradientStep(fb.u_fb, xi, Ts);
  stepV1(in.r);
  stepV2(ug_);
}

std::vector<std::string> PitFelLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "F", m_ * nu_);
  addLabels(v, "G", m_ * nu_);
  addLabels(v, "H", m_);
  addLabels(v, "J", rho_);
  return v;
}

CMat PitFelLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s), W = prefilterAt(s);
  const CMat F = th.leftCols(a).cast<cd>(), G = th.middleCols(a, a).cast<cd>(),
             H = th.middleCols(2 * a, m_).cast<cd>(), J = th.rightCols(rho_).cast<cd>();
  return solveLeft(CMat::Identity(m_, m_) - G * V, F * V * W) + H + J * xwAt(s);
}

TrueValues PitFelLaw::trueValues(const InverseModel& inv) const {
  require(static_cast<bool>(inv.polynomial_part),
          "pit_fel true values need the polynomial part of P^{-1}");
  const int a = m_ * nu_;
  // [H J] [I; X_w] = M W (biproper part), [F G] [V; V R] = R (R = P^{-1} - M strictly proper).
  const TrueValues hj = solveIdentity(
      m_, m_ + rho_,
      [&](cd s) {
        CMat b(m_ + rho_, m_);
        b << CMat::Identity(m_, m_), xwAt(s);
        return b;
      },
      [&](cd s) { return CMat(inv.polynomial_part(s) * prefilterAt(s)); });
  const TrueValues fg = solveIdentity(
      m_, 2 * a,
      [&](cd s) {
        const CMat R = inv.inverse(s) - inv.polynomial_part(s);
        const CMat V = vAt(s);
        CMat b(2 * a, m_);
        b << V, V * R;
        return b;
      },
      [&](cd s) { return CMat(inv.inverse(s) - inv.polynomial_part(s)); });
  TrueValues tv;
  tv.theta.resize(m_, 2 * a + m_ + rho_);
  tv.theta << fg.theta, hj.theta;
  tv.nullity = hj.nullity + fg.nullity;
  tv.residual = std::max(hj.residual, fg.residual);
  return tv;
}

// ---------------------------------------------------------------------------------------------
// pit_fel_improved
// ---------------------------------------------------------------------------------------------
PitFelImprovedLaw::PitFelImprovedLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs,
                                     double Ts, const Plant* plant, const FeedbackController* ctrl)
    : LinearFelLaw("pit_fel_improved", std::move(p), pre, inputs, Ts, 0,
                   "compensator.laws.pit_fel_improved") {
  require(inputs_ == m_, key_ + ": needs a square plant (" + std::to_string(m_) + " outputs, " +
                             std::to_string(inputs_) + " inputs)");
  if (p_.ell.isZero()) {
    // spec §10.3: ell = the prefilter polynomial (of the largest degree), so (1/ell) L e = e (SISO).
    for (const auto& l : pre_.L)
      if (l.degree() == rho_max_) { ell_ = l; break; }
  } else {
    ell_ = p_.ell;
  }
  require(ell_.degree() >= rho_max_ && ell_.degree() >= 0,
          key_ + ".ell: degree " + std::to_string(ell_.degree()) + " < max prefilter degree " +
              std::to_string(rho_max_) + " makes l_j(s)/ell(s) improper");
  require(ell_.degree() == 0 || ell_.isHurwitz(), key_ + ".ell: must be Hurwitz");
  const int a = m_ * nu_;
  const int k = a + rho_ + a + m_;
  TfMatrix tf(k + m_, 2 * m_);
  const Polynomial fl = p_.f * ell_;
  int row_w = a;
  for (int j = 0; j < m_; ++j) {
    const Polynomial& lj = pre_.L[static_cast<size_t>(j)];
    for (int i = 0; i < nu_; ++i) {
      tf(j * nu_ + i, j) = tfOver(i, fl);                    // xi~_v = s^i/(f ell) y_j
      tf(a + rho_ + j * nu_ + i, m_ + j) = tfOver(i, fl);    // xi~_g = s^i/(f ell) u_j
    }
    for (int i = 0; i < rho_j_[static_cast<size_t>(j)]; ++i)
      tf(row_w + i, j) = tfOver(i, ell_, lj.leading());      // xi~_w = c_j s^i/ell y_j
    row_w += rho_j_[static_cast<size_t>(j)];
    tf(a + rho_ + a + j, j) = Polynomial::near(lj, ell_, 1e-12) ? TransferFunction::gain(1.0)
                                                                : TransferFunction(lj, ell_);
    tf(k + j, m_ + j) = TransferFunction(Polynomial::constant(1.0), ell_);  // (1/ell) u_j
  }
  setRegressor(tf);
  initTheta(Mat::Zero(m_, k));
  driveV1ThroughPrefilter();
  if (p_.block_b) {
    require(plant != nullptr && ctrl != nullptr,
            key_ + ".block_b: the Block B test loop needs the plant and the controller");
    require(nu_ > 0, key_ + ".block_b: Block B isolates the loop G(t), which needs nu = deg f > 0");
    bb_plant_ = plant->clone();
    bb_plant_->reset();
    bb_ctrl_ = ctrl->clone();
    bb_ctrl_->reset();
    bb_g_ = v2_;
    bb_g_.reset();
  }
}

PitFelImprovedLaw::PitFelImprovedLaw(const PitFelImprovedLaw& o)
    : LinearFelLaw(o),
      bb_plant_(o.bb_plant_ ? o.bb_plant_->clone() : nullptr),
      bb_ctrl_(o.bb_ctrl_ ? o.bb_ctrl_->clone() : nullptr),
      bb_g_(o.bb_g_),
      bb_peak_(o.bb_peak_) {}

void PitFelImprovedLaw::fillRegressor(const LawInput& in, Vec& xi) const {
  xi << v1State(), in.xi_w, v2State(), in.r;
}


void PitFelImprovedLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  const int a = m_ * nu_;
  if (bb_plant_) {
    // Block B (Fig. 82): the same closed-loop core with only the loop G(t), G(t) = G_k.
    const Vec y2 = bb_plant_->output();
    ControllerInput ci;
    ci.e = in.w - y2;
    const Vec u2 = bb_ctrl_->output(ci) + theta_.middleCols(a + rho_, a) * bb_g_.state();
    bb_peak_ = std::max(bb_peak_, y2.allFinite() ? y2.cwiseAbs().maxCoeff() : INFINITY);
    bb_ctrl_->step(ci);
    bb_plant_->step(u2, Ts);
    bb_g_.step(u2);
  }
  yu_.resize(2 * m_);
  yu_ << fb.y, fb.u;
  const Vec& ro = advanceRegressor(yu_);
  const int k = static_cast<int>(theta_.cols());
  errorModelStep(ro.tail(m_), ro.head(k), Ts);
  stepV1(in.r);
  stepV2(fb.u);
}

void PitFelImprovedLaw::resetBlockB() {
  if (!bb_plant_) return;
  bb_plant_->reset();
  bb_ctrl_->reset();
  bb_g_.reset();
  bb_peak_ = 0.0;
}

void PitFelImprovedLaw::reset() {
  LinearFelLaw::reset();
  resetBlockB();
}

void PitFelImprovedLaw::start() {
  LinearFelLaw::start();
  resetBlockB();
}

Vec PitFelImprovedLaw::blockBOutput() const { return bb_plant_ ? bb_plant_->output() : Vec(); }

LawStatus PitFelImprovedLaw::status() const {
  LawStatus s = LinearFelLaw::status();
  if (bb_plant_) {
    const Vec y2 = bb_plant_->output();
    s.values["block_b_y2_abs"] = y2.size() ? y2.cwiseAbs().maxCoeff() : 0.0;
    s.values["block_b_y2_peak"] = bb_peak_;
  }
  return s;
}

std::vector<std::string> PitFelImprovedLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "F", m_ * nu_ + rho_);
  addLabels(v, "G", m_ * nu_);
  addLabels(v, "H", m_);
  return v;
}

CMat PitFelImprovedLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s), W = prefilterAt(s);
  CMat XF(a + rho_, m_);
  XF << V * W, xwAt(s);
  const CMat F = th.leftCols(a + rho_).cast<cd>(), G = th.middleCols(a + rho_, a).cast<cd>(),
             H = th.rightCols(m_).cast<cd>();
  return solveLeft(CMat::Identity(m_, m_) - G * V, F * XF + H);
}

TrueValues PitFelImprovedLaw::trueValues(const InverseModel& inv) const {
  const int a = m_ * nu_;
  const int k = 2 * a + rho_ + m_;
  return solveIdentity(m_, k,
                       [&](cd s) {
                         const CMat W = prefilterAt(s);
                         const CMat T = inv.inverse(s) * W;
                         const CMat V = vAt(s);
                         CMat b(k, m_);
                         b << V * W, xwAt(s), V * T, CMat::Identity(m_, m_);
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

// ---------------------------------------------------------------------------------------------
// vfel
// ---------------------------------------------------------------------------------------------
VfelLaw::VfelLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs, double Ts)
    : LinearFelLaw("vfel", std::move(p), pre, inputs, Ts, 0, "compensator.laws.vfel") {
  rho_bar_ = p_.rho_bar < 0 ? rho_max_ : p_.rho_bar;
  for (int j = 0; j < m_; ++j)
    require(rho_j_[static_cast<size_t>(j)] >= rho_bar_,
            "compensator.prefilter[" + std::to_string(j) + "]: degree " +
                std::to_string(rho_j_[static_cast<size_t>(j)]) + " < " + key_ + ".rho_bar = " +
                std::to_string(rho_bar_) + " makes s^rho_bar W(s) improper (VFEL needs every l_i of degree rho_bar)");
  if (p_.ell.isZero()) {
    // spec §10.3: the monic version of the prefilter polynomial (Ch. 5 says monic).
    for (const auto& l : pre_.L)
      if (l.degree() == rho_max_) { ell_ = l.degree() > 0 ? l.monic() : Polynomial::constant(1.0); break; }
  } else {
    ell_ = p_.ell;
  }
  require(ell_.degree() >= rho_bar_, key_ + ".ell: degree " + std::to_string(ell_.degree()) +
                                         " < rho_bar = " + std::to_string(rho_bar_) +
                                         " makes s^rho_bar/ell(s) improper");
  require(ell_.degree() == 0 || ell_.isHurwitz(), key_ + ".ell: must be Hurwitz");
  const int a = m_ * nu_;
  const int k = 2 * a + m_ * (rho_bar_ + 1);
  TfMatrix tf(k + m_, 2 * m_);
  const Polynomial fl = p_.f * ell_;
  for (int j = 0; j < m_; ++j) {
    for (int i = 0; i < nu_; ++i) {
      tf(j * nu_ + i, j) = tfOver(i, fl);           // V (1/ell) y
      tf(a + j * nu_ + i, m_ + j) = tfOver(i, fl);  // V (1/ell) u~
    }
    for (int d = 0; d <= rho_bar_; ++d) tf(2 * a + d * m_ + j, j) = tfOver(d, ell_);  // s^d/ell y
    tf(k + j, m_ + j) = TransferFunction(Polynomial::constant(1.0), ell_);
  }
  setRegressor(tf);
  Mat th0 = Mat::Zero(m_, k);
  th0.middleCols(2 * a, m_).setIdentity();  // H(0) = I (spec §10.3): u~ = w at the start
  initTheta(th0);
  driveV1ThroughPrefilter();
}

void VfelLaw::fillRegressor(const LawInput& in, Vec& xi) const {
  const int a = m_ * nu_;
  xi.head(a) = v1State();
  xi.segment(a, a) = v2State();
  for (int d = 0; d <= rho_bar_; ++d) xi.segment(2 * a + d * m_, m_) = in.w_derivs.row(d).transpose();
}

LawOutput VfelLaw::output(const LawInput& in) const {
  LawOutput o;
  o.fb_reference.noalias() = theta_ * regressorBuffer(in);
  o.u_ff = Vec::Zero(inputs_);
  return o;
}

void VfelLaw::update(const LawInput& in, const LawOutput& out, const LawFeedback& fb, double Ts) {
  yu_.resize(2 * m_);
  yu_ << fb.y, out.fb_reference;
  const Vec& ro = advanceRegressor(yu_);
  const int k = static_cast<int>(theta_.cols());
  errorModelStep(ro.tail(m_), ro.head(k), Ts);
  stepV1(in.r);
  stepV2(out.fb_reference);
}

std::vector<std::string> VfelLaw::columnLabels() const {
  std::vector<std::string> v;
  addLabels(v, "F", m_ * nu_);
  addLabels(v, "G", m_ * nu_);
  addLabels(v, "H", m_);
  for (int d = 1; d <= rho_bar_; ++d) addLabels(v, "J" + std::to_string(d), m_);
  return v;
}

CMat VfelLaw::feedforwardAt(const Mat& th, cd s) const {
  const int a = m_ * nu_;
  const CMat V = vAt(s), W = prefilterAt(s);
  const CMat F = th.leftCols(a).cast<cd>(), G = th.middleCols(a, a).cast<cd>();
  CMat E = CMat::Zero(m_, m_);
  for (int d = 0; d <= rho_bar_; ++d) E += th.middleCols(2 * a + d * m_, m_).cast<cd>() * std::pow(s, d);
  return solveLeft(CMat::Identity(m_, m_) - G * V, F * V * W + E * W);
}

TrueValues VfelLaw::trueValues(const InverseModel& inv) const {
  const int a = m_ * nu_;
  const int k = 2 * a + m_ * (rho_bar_ + 1);
  return solveIdentity(m_, k,
                       [&](cd s) {
                         const CMat W = prefilterAt(s);
                         const CMat T = inv.inverse(s) * W;
                         const CMat V = vAt(s);
                         CMat b(k, m_);
                         b.topRows(a) = V * W;
                         b.middleRows(a, a) = V * T;
                         for (int d = 0; d <= rho_bar_; ++d) b.middleRows(2 * a + d * m_, m_) = std::pow(s, d) * W;
                         return b;
                       },
                       [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); });
}

// ---------------------------------------------------------------------------------------------
// Plant models
// ---------------------------------------------------------------------------------------------
TfMatrix ssToTf(const StateSpace& ss) {
  ss.validate();
  const int n = ss.numStates();
  // Faddeev–LeVerrier: (sI - A)^{-1} = sum_k N_k s^{n-1-k} / a(s), N_0 = I,
  // a_k = -tr(A N_{k-1}) / k, N_k = A N_{k-1} + a_k I.
  std::vector<double> a(static_cast<size_t>(n + 1), 0.0);
  a[0] = 1.0;
  std::vector<Mat> N;
  Mat Nk = Mat::Identity(n, n);
  for (int k = 1; k <= n; ++k) {
    N.push_back(Nk);
    const Mat AN = ss.A * Nk;
    a[static_cast<size_t>(k)] = -AN.trace() / k;
    Nk = AN + a[static_cast<size_t>(k)] * Mat::Identity(n, n);
  }
  const Polynomial den(a);
  TfMatrix g(ss.numOutputs(), ss.numInputs());
  for (int i = 0; i < ss.numOutputs(); ++i) {
    for (int j = 0; j < ss.numInputs(); ++j) {
      std::vector<double> num(static_cast<size_t>(n + 1), 0.0);
      for (int k = 0; k < n; ++k)
        num[static_cast<size_t>(k + 1)] = (ss.C.row(i) * N[static_cast<size_t>(k)] * ss.B.col(j))(0, 0);
      Polynomial p(num);
      p = p + den * ss.D(i, j);
      // Round-off below 1e-12 of the largest coefficient is zero (keeps the relative degree).
      std::vector<double> c = p.coeffs();
      double mx = 0.0;
      for (double v : c) mx = std::max(mx, std::abs(v));
      for (double& v : c) if (std::abs(v) < 1e-12 * mx) v = 0.0;
      g(i, j) = TransferFunction(Polynomial(c), den);
    }
  }
  return g;
}

StateSpace closedLoop(const StateSpace& P, const StateSpace& K) {
  P.validate();
  K.validate();
  require(K.numInputs() == P.numOutputs() && K.numOutputs() == P.numInputs(),
          "closed loop: controller size does not fit the plant");
  require(P.D.size() == 0 || P.D.cwiseAbs().maxCoeff() == 0.0, "closed loop: plant must be strictly proper");
  const int np = P.numStates(), nk = K.numStates();
  StateSpace cl;
  cl.A = Mat::Zero(np + nk, np + nk);
  cl.A.topLeftCorner(np, np) = P.A - P.B * K.D * P.C;
  cl.A.topRightCorner(np, nk) = P.B * K.C;
  cl.A.bottomLeftCorner(nk, np) = -K.B * P.C;
  cl.A.bottomRightCorner(nk, nk) = K.A;
  cl.B = Mat::Zero(np + nk, P.numOutputs());
  cl.B.topRows(np) = P.B * K.D;
  cl.B.bottomRows(nk) = K.B;
  cl.C = Mat::Zero(P.numOutputs(), np + nk);
  cl.C.leftCols(np) = P.C;
  cl.D = Mat::Zero(P.numOutputs(), P.numOutputs());
  return cl;
}

namespace {
TransferFunction neg(const TransferFunction& g) { return TransferFunction::gain(-1.0) * g; }
/// Drops numerator/denominator coefficients below 1e-12 of the largest (round-off from
/// cancelling leading terms in the MIMO adjugate would otherwise fake a higher degree).
Polynomial trimmed(const Polynomial& p) {
  std::vector<double> c = p.coeffs();
  double mx = 0.0;
  for (double v : c) mx = std::max(mx, std::abs(v));
  for (double& v : c) if (std::abs(v) < 1e-12 * mx) v = 0.0;
  return Polynomial(c);
}
TransferFunction trimmed(const TransferFunction& g) { return TransferFunction(trimmed(g.num()), trimmed(g.den())); }
}  // namespace

InverseModel plantInverseModel(const TfMatrix& P) {
  require(P.rows() == P.cols(), "true values: the plant must be square");
  require(P.rows() <= 2, "true values: plant inverses are implemented for m <= 2 channels");
  TfMatrix inv(P.rows(), P.cols());
  if (P.rows() == 1) {
    inv(0, 0) = trimmed(P(0, 0)).inverse();
  } else {
    const TransferFunction det = trimmed(P(0, 0) * P(1, 1) + neg(P(0, 1) * P(1, 0)));
    const TransferFunction idet = det.inverse();
    inv(0, 0) = trimmed(P(1, 1) * idet);
    inv(0, 1) = trimmed(neg(P(0, 1)) * idet);
    inv(1, 0) = trimmed(neg(P(1, 0)) * idet);
    inv(1, 1) = trimmed(P(0, 0) * idet);
  }
  TfMatrix M(P.rows(), P.cols());
  for (int i = 0; i < P.rows(); ++i)
    for (int j = 0; j < P.cols(); ++j) {
      Polynomial q, r;
      inv(i, j).num().divide(inv(i, j).den(), q, r);
      M(i, j) = TransferFunction(q, Polynomial::constant(1.0));
    }
  InverseModel im;
  im.inverse = [inv](cd s) { return CMat(inv(s)); };
  im.polynomial_part = [M](cd s) { return CMat(M(s)); };
  return im;
}

InverseModel closedLoopInverseModel(const TfMatrix& P, const TfMatrix& K) {
  require(P.rows() == K.cols() && P.cols() == K.rows(), "true values: controller size does not fit the plant");
  InverseModel im;
  im.inverse = [P, K](cd s) {
    const CMat L = CMat(P(s)) * CMat(K(s));
    return CMat(L.partialPivLu().inverse() + CMat::Identity(L.rows(), L.cols()));
  };
  return im;
}

}  // namespace fel
