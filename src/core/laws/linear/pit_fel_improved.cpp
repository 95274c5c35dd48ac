// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/linear/pit_fel_improved.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

using cd = std::complex<double>;

namespace {
/// Copies n entries to d and returns the end (the regressor's blocks by plain copies: the comma
/// initializer's per-block dispatch cost more than the copies at these sizes).
inline double* put(double* d, const double* s, Eigen::Index n) {
  for (Eigen::Index i = 0; i < n; ++i) d[i] = s[i];
  return d + n;
}
}  // namespace

PitFelImprovedLaw::PitFelImprovedLaw(LinearFelParams p, const Prefilter::Params& pre, int inputs,
                                     double Ts, const Plant* plant, const FeedbackController* ctrl)
    : LinearFelLaw("pit_fel_improved", std::move(p), pre, inputs, Ts) {
  require(inputs_ == m_, "needs a square plant (" + std::to_string(m_) + " outputs, " +
                             std::to_string(inputs_) + " inputs)");
  Polynomial ell;
  if (p_.ell.isZero()) {
    // Our choice (Ch. 4 does not give the ell of its examples; doc/reproduction/noguchi.md):
    // ell = the prefilter polynomial (of the largest degree), so (1/ell) L e = e (SISO).
    for (const auto& l : pre_.L)
      if (l.degree() == rho_max_) { ell = l; break; }
  } else {
    ell = p_.ell;
  }
  requireKey(ell.degree() >= rho_max_ && ell.degree() >= 0, "ell",
             "degree " + std::to_string(ell.degree()) + " < max prefilter degree " +
              std::to_string(rho_max_) + " makes l_j(s)/ell(s) improper");
  requireKey(ell.degree() == 0 || ell.isHurwitz(), "ell", "must be Hurwitz");
  const int a = m_ * nu_;
  const int k = a + rho_ + a + m_;
  TfMatrix tf(k + m_, 2 * m_);
  const Polynomial fl = p_.f * ell;
  int row_w = a;
  for (int j = 0; j < m_; ++j) {
    const Polynomial& lj = pre_.L[static_cast<size_t>(j)];
    for (int i = 0; i < nu_; ++i) {
      tf(j * nu_ + i, j) = tfOver(i, fl);                    // xi~_v = s^i/(f ell) y_j
      tf(a + rho_ + j * nu_ + i, m_ + j) = tfOver(i, fl);    // xi~_g = s^i/(f ell) u_j
    }
    for (int i = 0; i < rho_j_[static_cast<size_t>(j)]; ++i)
      tf(row_w + i, j) = tfOver(i, ell, lj.leading());      // xi~_w = c_j s^i/ell y_j
    row_w += rho_j_[static_cast<size_t>(j)];
    tf(a + rho_ + a + j, j) = Polynomial::near(lj, ell, 1e-12) ? TransferFunction::gain(1.0)
                                                                : TransferFunction(lj, ell);
    tf(k + j, m_ + j) = TransferFunction(Polynomial::constant(1.0), ell);  // (1/ell) u_j
  }
  setRegressor(tf);
  tieG(a + rho_, k);  // G = I_m ⊗ Ḡ (Sec. 4.2) unless g_structure: full
  initTheta(Mat::Zero(m_, k));
  driveV1ThroughPrefilter();
  if (p_.block_b) {
    requireKey(plant != nullptr && ctrl != nullptr, "block_b",
               "the Block B test loop needs the plant and the controller");
    requireKey(nu_ > 0, "block_b", "Block B isolates the loop G(t), which needs nu = deg f > 0");
    bb_plant_ = plant->clone();
    bb_plant_->reset();
    bb_ctrl_ = ctrl->clone();
    bb_ctrl_->reset();
    bb_g_ = v2Block();
    bb_g_.reset();
    if (bb_ctrl_->hasContinuousForm()) bb_K_ = bb_ctrl_->continuousModel();
  }
}

PitFelImprovedLaw::PitFelImprovedLaw(const PitFelImprovedLaw& o)
    : LinearFelLaw(o),
      bb_plant_(o.bb_plant_ ? o.bb_plant_->clone() : nullptr),
      bb_ctrl_(o.bb_ctrl_ ? o.bb_ctrl_->clone() : nullptr),
      bb_g_(o.bb_g_),
      bb_peak_(o.bb_peak_),
      bb_K_(o.bb_K_) {}

void PitFelImprovedLaw::fillRegressor(const LawInput& in, const Eigen::Ref<const Vec>& v1,
                                     const Eigen::Ref<const Vec>& v2, Vec& xi) const {
  double* d = put(xi.data(), v1.data(), v1.size());  // xi = [v1; xi_w; v2; r]
  d = put(d, in.xi_w.data(), in.xi_w.size());
  d = put(d, v2.data(), v2.size());
  put(d, in.r.data(), in.r.size());
}

void PitFelImprovedLaw::v2Input(const LawOutput&, const LawFeedback& fb, const Mat&, const Vec&,
                                Vec& v) const {
  v = fb.u;
}


void PitFelImprovedLaw::update(const LawInput& in, const LawOutput&, const LawFeedback& fb, double Ts) {
  const int a = m_ * nu_;
  if (bb_plant_) {
    // Block B (Fig. 82): the same closed-loop core with only the loop G(t), G(t) = G_k.
    const Vec y2 = bb_plant_->output();
    ControllerInput ci;
    ci.e = in.w - y2;
    const Vec u2 = bb_ctrl_->output(ci) + theta().middleCols(a + rho_, a) * bb_g_.state();
    bb_peak_ = std::max(bb_peak_, y2.allFinite() ? y2.cwiseAbs().maxCoeff() : INFINITY);
    bb_ctrl_->step(ci);
    bb_plant_->step(u2, Ts);
    bb_g_.step(u2);
  }
  yu_.resize(fb.y.size() + fb.u.size());
  put(put(yu_.data(), fb.y.data(), fb.y.size()), fb.u.data(), fb.u.size());  // [y; u]
  errorModelStep(Ts);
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

bool PitFelImprovedLaw::hasContinuousForm() const {
  return !bb_plant_ || (bb_plant_->hasContinuousForm() && bb_ctrl_->hasContinuousForm());
}

int PitFelImprovedLaw::extraStates() const {
  return bb_plant_ ? bb_plant_->numStates() + bb_K_.numStates() + bb_g_.numStates() : 0;
}

void PitFelImprovedLaw::packExtra(Eigen::Ref<Vec> x) const {
  if (!bb_plant_) return;
  const int np = bb_plant_->numStates(), nk = bb_K_.numStates();
  x.head(np) = bb_plant_->state();
  // The controller starts at rest with the law (start() and reset() reset Block B).
  x.segment(np, nk).setZero();
  x.tail(bb_g_.numStates()) = bb_g_.state();
}

void PitFelImprovedLaw::unpackExtra(const Eigen::Ref<const Vec>& x) {
  if (!bb_plant_) return;
  const int np = bb_plant_->numStates();
  bb_plant_->setStateAt(x.head(np), bb_plant_->time());
  bb_g_.setState(x.tail(bb_g_.numStates()));
  // (Block B's controller keeps its sampled state: only y_2 and G's filter are reported.)
}

void PitFelImprovedLaw::extraDerivative(const LawInput& in, const Mat& theta,
                                        const Eigen::Ref<const Vec>& x, Eigen::Ref<Vec> dx) const {
  // u_2 = K_fb (w - y_2) + G(t) xi_g2, xi_g2' = A_f xi_g2 + B_f u_2, y_2 = P u_2 (Fig. 82).
  const int a = m_ * nu_, np = bb_plant_->numStates(), nk = bb_K_.numStates(), ng = bb_g_.numStates();
  bb_plant_->outputAt(x.head(np), bb_y_);
  bb_e_ = in.w - bb_y_;
  bb_u_.noalias() = bb_K_.D * bb_e_;
  if (nk) bb_u_.noalias() += bb_K_.C * x.segment(np, nk);
  bb_u_.noalias() += theta.middleCols(a + rho_, a) * x.tail(ng);
  bb_plant_->derivativeAt(in.t, x.head(np), bb_u_, dx.head(np));
  if (nk) {
    dx.segment(np, nk).noalias() = bb_K_.A * x.segment(np, nk);
    dx.segment(np, nk).noalias() += bb_K_.B * bb_e_;
  }
  const StateSpace& g = bb_g_.continuous();
  dx.tail(ng).noalias() = g.A * x.tail(ng);
  dx.tail(ng).noalias() += g.B * bb_u_;
}

void PitFelImprovedLaw::extraSample(const LawInput&, const Eigen::Ref<const Vec>& x) {
  bb_plant_->outputAt(x.head(bb_plant_->numStates()), bb_y_);
  bb_peak_ = std::max(bb_peak_, bb_y_.allFinite() ? bb_y_.cwiseAbs().maxCoeff() : INFINITY);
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
  const auto basis = [&](cd s) {
    const CMat W = prefilterAt(s);
    const CMat T = inv.inverse(s) * W;
    const CMat V = vAt(s);
    CMat b(k, m_);
    b << V * W, xwAt(s), V * T, CMat::Identity(m_, m_);
    return b;
  };
  const auto target = [&](cd s) { return CMat(inv.inverse(s) * prefilterAt(s)); };
  // With G = I_m ⊗ Ḡ the true values are those of the tied parameterisation (Sec. 4.2).
  if (gain().structured()) return solveIdentity(gain().structure(), basis, target);
  return solveIdentity(m_, k, basis, target);
}

}  // namespace fel
