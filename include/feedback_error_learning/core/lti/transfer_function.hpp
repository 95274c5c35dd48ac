// SPDX-License-Identifier: BSD-3-Clause
/// @file transfer_function.hpp
/// Rational transfer functions (SISO) and matrices of them (MIMO), with realization in
/// controllable canonical form.
#pragma once

#include <vector>

#include "feedback_error_learning/core/lti/polynomial.hpp"
#include "feedback_error_learning/core/lti/state_space.hpp"

namespace fel {

/// G(s) = num(s) / den(s).
class TransferFunction {
 public:
  TransferFunction() : num_(Polynomial::constant(0.0)), den_(Polynomial::constant(1.0)) {}
  /// @throws Error if den is zero.
  TransferFunction(Polynomial num, Polynomial den);
  static TransferFunction gain(double k) { return {Polynomial::constant(k), Polynomial::constant(1.0)}; }

  const Polynomial& num() const { return num_; }
  const Polynomial& den() const { return den_; }
  /// deg den - deg num (a zero numerator counts as infinitely strictly proper: returns den degree+1).
  int relativeDegree() const;
  bool isProper() const { return relativeDegree() >= 0; }
  bool isStrictlyProper() const { return relativeDegree() >= 1; }
  std::vector<std::complex<double>> poles() const { return den_.roots(); }
  std::vector<std::complex<double>> zeros() const;
  /// G(0); +/-inf when den(0) = 0 and num(0) != 0.
  double dcGain() const;
  bool isStable() const { return den_.isHurwitz(); }
  bool isMinimumPhase() const;
  std::complex<double> operator()(std::complex<double> s) const { return num_(s) / den_(s); }

  TransferFunction operator*(const TransferFunction& o) const;
  TransferFunction operator+(const TransferFunction& o) const;
  /// 1 / G. @throws Error for G = 0.
  TransferFunction inverse() const;
  /// G / (1 + G) for a loop gain G (unity negative feedback).
  TransferFunction feedback() const;

  /// Controllable canonical realization: x1 = u/den, x_{i+1} = x_i', A companion with the last
  /// row [-a_n, ..., -a_1], B = e_n. @throws Error if improper.
  StateSpace realize() const;

 private:
  Polynomial num_, den_;
};

/// A rows x cols matrix of transfer functions (a MIMO LTI system).
class TfMatrix {
 public:
  TfMatrix() = default;
  TfMatrix(int rows, int cols);
  explicit TfMatrix(const TransferFunction& siso);
  static TfMatrix diagonal(const std::vector<TransferFunction>& entries);
  static TfMatrix gain(const Mat& K);

  int rows() const { return rows_; }
  int cols() const { return cols_; }
  TransferFunction& operator()(int i, int j) { return g_[static_cast<size_t>(i * cols_ + j)]; }
  const TransferFunction& operator()(int i, int j) const { return g_[static_cast<size_t>(i * cols_ + j)]; }
  Eigen::MatrixXcd operator()(std::complex<double> s) const;
  bool isProper() const;
  bool isStrictlyProper() const;
  /// Row relative degrees rho_i = min_j reldeg(G_ij) (Noguchi Def. 2.1 for a TF matrix).
  std::vector<int> rowRelativeDegrees() const;
  Mat dcGain() const;

  /// Realization: each column j is the block-diagonal stack of its entries' controllable
  /// canonical forms (not minimal in general, but exact and stable when every entry is).
  StateSpace realize() const;
  /// Realization with one controllable canonical form per column over the column's common
  /// denominator: the entry denominator of the largest degree, when every other entry's
  /// denominator divides it (remainder below 1e-9 of it); otherwise realize(). Controllable,
  /// deg(common denominator) states per column (e.g. 8 instead of 24 for the VFEL regressor).
  StateSpace realizeByColumn() const;
  /// The dual: one observable canonical form per row over the row's common denominator
  /// (otherwise realize()).
  StateSpace realizeByRow() const;
  /// The one of realize(), realizeByColumn(), realizeByRow() with the fewest states (ties:
  /// that order, so a SISO entry keeps its controllable canonical form). Minimal when every
  /// column or every row shares one denominator and no pole cancels, e.g. Noguchi 4.4.3's
  /// [[4, 1]/(s² + 5s); [2, 3]/(s² − s)]: 4 states instead of 8.
  StateSpace realizeCompact() const;
  TfMatrix transpose() const;

 private:
  int rows_ = 0, cols_ = 0;
  std::vector<TransferFunction> g_;
};

}  // namespace fel
