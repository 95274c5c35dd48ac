// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/transfer_function.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace fel {

TransferFunction::TransferFunction(Polynomial num, Polynomial den)
    : num_(std::move(num)), den_(std::move(den)) {
  require(!den_.isZero(), "transfer function: denominator is zero");
}

int TransferFunction::relativeDegree() const {
  if (num_.isZero()) return den_.degree() + 1;
  return den_.degree() - num_.degree();
}

std::vector<std::complex<double>> TransferFunction::zeros() const {
  if (num_.isZero()) return {};
  return num_.roots();
}

double TransferFunction::dcGain() const {
  const double d = den_(0.0), n = num_(0.0);
  if (d == 0.0) {
    if (n == 0.0) return std::numeric_limits<double>::quiet_NaN();
    return n > 0 ? std::numeric_limits<double>::infinity() : -std::numeric_limits<double>::infinity();
  }
  return n / d;
}

bool TransferFunction::isMinimumPhase() const {
  if (num_.isZero()) return true;
  return num_.isHurwitz();
}

TransferFunction TransferFunction::operator*(const TransferFunction& o) const {
  return {num_ * o.num_, den_ * o.den_};
}

TransferFunction TransferFunction::operator+(const TransferFunction& o) const {
  if (den_ == o.den_) return {num_ + o.num_, den_};
  return {num_ * o.den_ + o.num_ * den_, den_ * o.den_};
}

TransferFunction TransferFunction::inverse() const {
  require(!num_.isZero(), "transfer function: cannot invert zero");
  return {den_, num_};
}

TransferFunction TransferFunction::feedback() const { return {num_, den_ + num_}; }

StateSpace TransferFunction::realize() const {
  require(isProper(), "transfer function: cannot realize an improper transfer function");
  const Polynomial d = den_.monic();
  const Polynomial nm = num_ * (1.0 / den_.leading());
  const int n = d.degree();
  StateSpace ss;
  ss.A = Mat::Zero(n, n);
  ss.B = Mat::Zero(n, 1);
  ss.C = Mat::Zero(1, n);
  ss.D = Mat::Constant(1, 1, nm.coeff(n));
  if (n == 0) return ss;
  for (int i = 0; i + 1 < n; ++i) ss.A(i, i + 1) = 1.0;
  for (int j = 0; j < n; ++j) ss.A(n - 1, j) = -d.coeff(j);
  ss.B(n - 1, 0) = 1.0;
  const double b0 = nm.coeff(n);
  for (int j = 0; j < n; ++j) ss.C(0, j) = nm.coeff(j) - b0 * d.coeff(j);
  return ss;
}

TfMatrix::TfMatrix(int rows, int cols)
    : rows_(rows), cols_(cols), g_(static_cast<size_t>(rows * cols)) {
  require(rows >= 0 && cols >= 0, "TF matrix: negative size");
}

TfMatrix::TfMatrix(const TransferFunction& siso) : rows_(1), cols_(1), g_{siso} {}

TfMatrix TfMatrix::diagonal(const std::vector<TransferFunction>& entries) {
  const int n = static_cast<int>(entries.size());
  TfMatrix m(n, n);
  for (int i = 0; i < n; ++i) m(i, i) = entries[static_cast<size_t>(i)];
  return m;
}

TfMatrix TfMatrix::gain(const Mat& K) {
  TfMatrix m(static_cast<int>(K.rows()), static_cast<int>(K.cols()));
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) m(i, j) = TransferFunction::gain(K(i, j));
  return m;
}

Eigen::MatrixXcd TfMatrix::operator()(std::complex<double> s) const {
  Eigen::MatrixXcd v(rows_, cols_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) v(i, j) = (*this)(i, j)(s);
  return v;
}

bool TfMatrix::isProper() const {
  for (const auto& g : g_)
    if (!g.isProper()) return false;
  return true;
}

bool TfMatrix::isStrictlyProper() const {
  for (const auto& g : g_)
    if (!g.isStrictlyProper()) return false;
  return true;
}

std::vector<int> TfMatrix::rowRelativeDegrees() const {
  std::vector<int> rho(static_cast<size_t>(rows_), std::numeric_limits<int>::max());
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) {
      const auto& g = (*this)(i, j);
      if (!g.num().isZero()) rho[static_cast<size_t>(i)] = std::min(rho[static_cast<size_t>(i)], g.relativeDegree());
    }
  return rho;
}

Mat TfMatrix::dcGain() const {
  Mat k(rows_, cols_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) k(i, j) = (*this)(i, j).dcGain();
  return k;
}

StateSpace TfMatrix::realize() const {
  require(rows_ > 0 && cols_ > 0, "TF matrix: empty");
  require(isProper(), "TF matrix: every entry must be proper to be realized");
  StateSpace total;
  bool first = true;
  for (int j = 0; j < cols_; ++j) {
    // Column j: input u_j drives every entry of the column; outputs are summed per row.
    StateSpace col;
    col.A = Mat::Zero(0, 0);
    col.B = Mat::Zero(0, 1);
    col.C = Mat::Zero(rows_, 0);
    col.D = Mat::Zero(rows_, 1);
    for (int i = 0; i < rows_; ++i) {
      const StateSpace e = (*this)(i, j).realize();
      const int n0 = col.numStates(), ne = e.numStates();
      Mat A = Mat::Zero(n0 + ne, n0 + ne);
      A.topLeftCorner(n0, n0) = col.A;
      A.bottomRightCorner(ne, ne) = e.A;
      Mat B(n0 + ne, 1);
      B << col.B, e.B;
      Mat C = Mat::Zero(rows_, n0 + ne);
      C.leftCols(n0) = col.C;
      C.block(i, n0, 1, ne) = e.C;
      col.A = A;
      col.B = B;
      col.C = C;
      col.D(i, 0) = e.D(0, 0);
    }
    if (first) {
      total = col;
      first = false;
    } else {
      // Inputs are stacked, outputs summed: append then add the output rows together.
      StateSpace app = StateSpace::append(total, col);
      StateSpace t;
      t.A = app.A;
      t.B = app.B;
      t.C = app.C.topRows(rows_) + app.C.bottomRows(rows_);
      t.D = app.D.topRows(rows_) + app.D.bottomRows(rows_);
      total = t;
    }
  }
  return total;
}

TfMatrix TfMatrix::transpose() const {
  TfMatrix t(cols_, rows_);
  for (int i = 0; i < rows_; ++i)
    for (int j = 0; j < cols_; ++j) t(j, i) = (*this)(i, j);
  return t;
}

StateSpace TfMatrix::realizeByRow() const {
  const StateSpace d = transpose().realizeByColumn();
  StateSpace ss;
  ss.A = d.A.transpose();
  ss.B = d.C.transpose();
  ss.C = d.B.transpose();
  ss.D = d.D.transpose();
  return ss;
}

StateSpace TfMatrix::realizeCompact() const {
  StateSpace best = realize();
  for (StateSpace cand : {realizeByColumn(), realizeByRow()})
    if (cand.numStates() < best.numStates()) best = cand;
  return best;
}

StateSpace TfMatrix::realizeByColumn() const {
  require(rows_ > 0 && cols_ > 0, "TF matrix: empty");
  require(isProper(), "TF matrix: every entry must be proper to be realized");
  auto maxAbs = [](const Polynomial& p) {
    double m = 0.0;
    for (double c : p.coeffs()) m = std::max(m, std::abs(c));
    return m;
  };
  std::vector<StateSpace> cols;
  int n = 0;
  for (int j = 0; j < cols_; ++j) {
    // The common denominator: the nonzero entry's denominator of the largest degree.
    Polynomial d = Polynomial::constant(1.0);
    for (int i = 0; i < rows_; ++i) {
      const TransferFunction& g = (*this)(i, j);
      if (!g.num().isZero() && g.den().degree() > d.degree()) d = g.den();
    }
    StateSpace col;
    col.C = Mat::Zero(rows_, d.degree());
    col.D = Mat::Zero(rows_, 1);
    bool have_ab = false;
    for (int i = 0; i < rows_; ++i) {
      const TransferFunction& g = (*this)(i, j);
      if (g.num().isZero()) continue;
      Polynomial q, r;
      d.divide(g.den(), q, r);
      if (maxAbs(r) > 1e-9 * maxAbs(d)) return realize();  // no common denominator: per entry
      const StateSpace e = TransferFunction(g.num() * q, d).realize();
      if (!have_ab) {
        col.A = e.A;
        col.B = e.B;
        have_ab = true;
      }
      col.C.row(i) = e.C;
      col.D(i, 0) = e.D(0, 0);
    }
    if (!have_ab) {  // an all-zero column
      col.A = Mat::Zero(0, 0);
      col.B = Mat::Zero(0, 1);
      col.C = Mat::Zero(rows_, 0);
    }
    n += col.numStates();
    cols.push_back(col);
  }
  StateSpace ss;
  ss.A = Mat::Zero(n, n);
  ss.B = Mat::Zero(n, cols_);
  ss.C = Mat::Zero(rows_, n);
  ss.D = Mat::Zero(rows_, cols_);
  int o = 0;
  for (int j = 0; j < cols_; ++j) {
    const StateSpace& c = cols[static_cast<size_t>(j)];
    const int k = c.numStates();
    ss.A.block(o, o, k, k) = c.A;
    ss.B.block(o, j, k, 1) = c.B;
    ss.C.block(0, o, rows_, k) = c.C;
    ss.D.col(j) = c.D;
    o += k;
  }
  return ss;
}

}  // namespace fel
