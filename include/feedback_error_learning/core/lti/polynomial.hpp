// SPDX-License-Identifier: BSD-3-Clause
/// @file polynomial.hpp
/// Real polynomials with coefficients in descending powers (MATLAB order):
/// p(s) = c[0] s^n + c[1] s^{n-1} + ... + c[n].
#pragma once

#include <complex>
#include <vector>

#include "feedback_error_learning/core/types.hpp"

namespace fel {

class Polynomial {
 public:
  Polynomial() : c_{0.0} {}
  /// @param coeffs descending powers; leading zeros are removed. An empty list is the zero
  ///        polynomial.
  explicit Polynomial(std::vector<double> coeffs);
  /// The constant polynomial `value`.
  static Polynomial constant(double value) { return Polynomial({value}); }
  /// The monomial s^k.
  static Polynomial monomial(int k);
  /// The monic polynomial with the given roots (complex roots must come in conjugate pairs).
  static Polynomial fromRoots(const std::vector<std::complex<double>>& roots);

  /// Degree; the zero polynomial has degree 0 (check isZero()).
  int degree() const { return static_cast<int>(c_.size()) - 1; }
  bool isZero() const { return c_.size() == 1 && c_[0] == 0.0; }
  /// Coefficients, descending powers.
  const std::vector<double>& coeffs() const { return c_; }
  /// Coefficient of s^k (0 when k > degree).
  double coeff(int k) const;
  /// Ascending-power coefficients padded to `size` entries (constant term first).
  std::vector<double> ascending(int size) const;
  double leading() const { return c_.front(); }

  double operator()(double s) const;
  std::complex<double> operator()(std::complex<double> s) const;

  Polynomial operator+(const Polynomial& o) const;
  Polynomial operator-(const Polynomial& o) const;
  Polynomial operator*(const Polynomial& o) const;
  Polynomial operator*(double k) const;
  Polynomial operator-() const { return *this * -1.0; }
  bool operator==(const Polynomial& o) const { return c_ == o.c_; }

  /// Polynomial division: *this = q * d + r with deg r < deg d. @throws Error if d is zero.
  void divide(const Polynomial& d, Polynomial& q, Polynomial& r) const;
  Polynomial derivative() const;
  /// This polynomial divided by its leading coefficient. @throws Error for the zero polynomial.
  Polynomial monic() const;
  /// Roots by the eigenvalues of the companion matrix.
  std::vector<std::complex<double>> roots() const;
  /// All roots with real part < -margin (strictly Hurwitz). Constants are Hurwitz.
  bool isHurwitz(double margin = 0.0) const;

  /// True when |a - b| <= tol * max(1, |coefficients|) entry by entry.
  static bool near(const Polynomial& a, const Polynomial& b, double tol = 1e-9);

 private:
  void trim();
  std::vector<double> c_;
};

}  // namespace fel
