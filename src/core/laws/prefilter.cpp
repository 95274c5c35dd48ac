// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/prefilter.hpp"

#include <algorithm>

namespace fel {

void Prefilter::Params::validate() const {
  require(!L.empty(), "compensator.prefilter: needs one polynomial per channel");
  for (size_t i = 0; i < L.size(); ++i) {
    require(!L[i].isZero(), "compensator.prefilter.L[" + std::to_string(i) + "]: is zero");
    require(L[i].degree() == 0 || L[i].isHurwitz(),
            "compensator.prefilter.L[" + std::to_string(i) + "]: must be Hurwitz");
  }
}

Prefilter::Prefilter(Params p, double Ts) : p_(std::move(p)) {
  p_.validate();
  for (const auto& l : p_.L) {
    lead_.push_back(l.leading());
    monic_.push_back(l.monic().ascending(l.degree()));
    if (l.degree() == 0) {
      ch_.emplace_back();
      continue;
    }
    StateSpace ss = TransferFunction(Polynomial::constant(1.0), l.monic()).realize();
    ss.C = Mat::Identity(ss.numStates(), ss.numStates());
    ss.D = Mat::Zero(ss.numStates(), 1);
    ch_.emplace_back(ss, Ts);
  }
  for (const auto& l : p_.L) num_states_ += l.degree();
}


Vec Prefilter::output(const Vec& r) const {
  Vec w;
  outputInto(r, w);
  return w;
}

void Prefilter::outputInto(const Vec& r, Vec& w) const {
  if (r.size() != size())
    throw Error("prefilter: reference has size " + std::to_string(r.size()) + ", expected " +
                std::to_string(size()));
  const int m = size();
  if (w.size() != m) w.resize(m);
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<size_t>(i);
    w[i] = p_.L[ui].degree() == 0 ? r[i] / lead_[ui] : ch_[ui].state()[0] / lead_[ui];
  }
}

Mat Prefilter::derivatives(const Vec& r, int max_order) const {
  Mat d;
  derivativesInto(r, max_order, d);
  return d;
}

void Prefilter::derivativesInto(const Vec& r, int max_order, Mat& d) const {
  if (r.size() != size()) throw Error("prefilter: reference has wrong size");
  // = d.setZero(max_order + 1, size()), entry by entry (every step; no resize once sized)
  const Eigen::Index rows = max_order + 1, cols = size();
  if (d.rows() != rows || d.cols() != cols) d.resize(rows, cols);
  double* dd = d.data();
  for (Eigen::Index k = 0; k < rows * cols; ++k) dd[k] = 0.0;
  for (int i = 0; i < size(); ++i) {
    const auto& b = ch_[static_cast<size_t>(i)];
    channelDerivatives(i, b.numStates() ? b.state().data() : nullptr, r(i), max_order, d);
  }
}

void Prefilter::channelDerivatives(int i, const double* x, double r, int max_order, Mat& d) const {
  const auto ui = static_cast<size_t>(i);
  const int rho = p_.L[ui].degree();
  const double c = lead_[ui];
  if (rho == 0) {
    d(0, i) = r / c;
    return;
  }
  const std::vector<double>& lm = monic_[ui];
  for (int j = 0; j <= std::min(max_order, rho); ++j) {
    if (j < rho) {
      d(j, i) = x[j] / c;
    } else {
      double s = r;
      for (int k = 0; k < rho; ++k) s -= lm[static_cast<size_t>(k)] * x[k];
      d(j, i) = s / c;
    }
  }
}

void Prefilter::derivativesAt(const Eigen::Ref<const Vec>& xi, const Vec& r, int max_order, Mat& d) const {
  d.setZero(max_order + 1, size());
  int o = 0;
  for (int i = 0; i < size(); ++i) {
    channelDerivatives(i, xi.data() + o, r(i), max_order, d);
    o += degree(i);
  }
}

void Prefilter::outputAt(const Eigen::Ref<const Vec>& xi, const Vec& r, Vec& w) const {
  w.resize(size());
  int o = 0;
  for (int i = 0; i < size(); ++i) {
    const auto ui = static_cast<size_t>(i);
    w(i) = p_.L[ui].degree() == 0 ? r(i) / lead_[ui] : xi(o) / lead_[ui];
    o += degree(i);
  }
}

StateSpace Prefilter::continuousModel() const {
  const int n = numStates();
  StateSpace ss;
  ss.A = Mat::Zero(n, n);
  ss.B = Mat::Zero(n, size());
  int o = 0;
  for (int i = 0; i < size(); ++i) {
    const auto& b = ch_[static_cast<size_t>(i)];
    const int k = b.numStates();
    if (k) {
      ss.A.block(o, o, k, k) = b.continuous().A;
      ss.B.block(o, i, k, 1) = b.continuous().B;
    }
    o += k;
  }
  ss.C = Mat::Identity(n, n);
  ss.D = Mat::Zero(n, size());
  return ss;
}

void Prefilter::setState(const Vec& xi) {
  require(xi.size() == numStates(), "prefilter: state has size " + std::to_string(xi.size()) +
                                        ", expected " + std::to_string(numStates()));
  int o = 0;
  for (auto& b : ch_) {
    const int k = b.numStates();
    if (k) b.setState(xi.segment(o, k));
    o += k;
  }
}

namespace {
// inputInto() of one channel of degree rho >= 1 at state x: rows j < rho of its derivatives
// column di from the state, row rho (if asked for) from r_k, the ones above 0, every entry
// written once (the numbers of derivativesInto); its state to xo. Inline with a constant rho
// for the usual degrees (the loops unrolled).
inline __attribute__((always_inline)) void channelInput(int rho, const double* x, const double* lm,
                                                        double c, double ri, Eigen::Index rows,
                                                        double* di, double* xo) {
  if (rows <= rho) {
    for (Eigen::Index j = 0; j < rows; ++j) di[j] = x[j] / c;
  } else {
    for (int j = 0; j < rho; ++j) di[j] = x[j] / c;
    double s = ri;
    for (int k = 0; k < rho; ++k) s -= lm[k] * x[k];
    di[rho] = s / c;
    for (Eigen::Index j = rho + 1; j < rows; ++j) di[j] = 0.0;
  }
  for (int j = 0; j < rho; ++j) xo[j] = x[j];
}
}  // namespace

void Prefilter::inputInto(const Vec& r, int max_order, Vec& w, Mat& d, Vec& xi) const {
  const int m = size();
  if (r.size() != m) throw Error("prefilter: reference has wrong size");
  const Eigen::Index rows = max_order + 1;
  if (w.size() != m) w.resize(m);
  if (d.rows() != rows || d.cols() != m) d.resize(rows, m);
  if (xi.size() != num_states_) xi.resize(num_states_);
  double* xo = xi.data();
  for (int i = 0; i < m; ++i) {
    const auto ui = static_cast<size_t>(i);
    const int rho = p_.L[ui].degree();
    const double c = lead_[ui], ri = r[i];
    double* di = d.data() + static_cast<Eigen::Index>(i) * rows;  // column i
    if (rho == 0) {
      w[i] = ri / c;
      di[0] = ri / c;
      for (Eigen::Index j = 1; j < rows; ++j) di[j] = 0.0;
      continue;
    }
    const double* x = ch_[ui].state().data();
    const double* lm = monic_[ui].data();
    w[i] = x[0] / c;
    switch (rho) {
      case 1: channelInput(1, x, lm, c, ri, rows, di, xo); break;
      case 2: channelInput(2, x, lm, c, ri, rows, di, xo); break;
      case 3: channelInput(3, x, lm, c, ri, rows, di, xo); break;
      default: channelInput(rho, x, lm, c, ri, rows, di, xo); break;
    }
    xo += rho;
  }
}

Vec Prefilter::state() const {
  Vec xi;
  stateInto(xi);
  return xi;
}

void Prefilter::stateInto(Vec& xi) const {
  const int n = numStates();
  if (xi.size() != n) xi.resize(n);
  double* out = xi.data();
  for (const auto& b : ch_) {
    const int k = b.numStates();
    const double* x = b.state().data();
    for (int j = 0; j < k; ++j) *out++ = x[j];
  }
}

void Prefilter::badSize() { throw Error("prefilter: reference has wrong size"); }

void Prefilter::reset() {
  for (auto& b : ch_) b.reset();
}

}  // namespace fel
