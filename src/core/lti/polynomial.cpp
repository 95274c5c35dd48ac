// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/polynomial.hpp"

#include <algorithm>
#include <cmath>

namespace fel {

Polynomial::Polynomial(std::vector<double> coeffs) : c_(std::move(coeffs)) {
  for (double v : c_) require(std::isfinite(v), "polynomial coefficient is not finite");
  trim();
}

void Polynomial::trim() {
  size_t i = 0;
  while (i + 1 < c_.size() && c_[i] == 0.0) ++i;
  c_.erase(c_.begin(), c_.begin() + static_cast<long>(i));
  if (c_.empty()) c_.push_back(0.0);
}

Polynomial Polynomial::monomial(int k) {
  require(k >= 0, "monomial degree must be >= 0");
  std::vector<double> c(static_cast<size_t>(k) + 1, 0.0);
  c[0] = 1.0;
  return Polynomial(c);
}

Polynomial Polynomial::fromRoots(const std::vector<std::complex<double>>& roots) {
  std::vector<std::complex<double>> c{1.0};
  for (const auto& r : roots) {
    std::vector<std::complex<double>> n(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      n[i] += c[i];
      n[i + 1] -= c[i] * r;
    }
    c = n;
  }
  std::vector<double> re(c.size());
  for (size_t i = 0; i < c.size(); ++i) re[i] = c[i].real();
  return Polynomial(re);
}

double Polynomial::coeff(int k) const {
  const int n = degree();
  if (k < 0 || k > n) return 0.0;
  return c_[static_cast<size_t>(n - k)];
}

std::vector<double> Polynomial::ascending(int size) const {
  std::vector<double> a(static_cast<size_t>(std::max(size, 0)), 0.0);
  for (int k = 0; k < size; ++k) a[static_cast<size_t>(k)] = coeff(k);
  return a;
}

double Polynomial::operator()(double s) const {
  double v = 0.0;
  for (double c : c_) v = v * s + c;
  return v;
}

std::complex<double> Polynomial::operator()(std::complex<double> s) const {
  std::complex<double> v = 0.0;
  for (double c : c_) v = v * s + c;
  return v;
}

Polynomial Polynomial::operator+(const Polynomial& o) const {
  const int n = std::max(degree(), o.degree());
  std::vector<double> c(static_cast<size_t>(n) + 1, 0.0);
  for (int k = 0; k <= n; ++k) c[static_cast<size_t>(n - k)] = coeff(k) + o.coeff(k);
  return Polynomial(c);
}

Polynomial Polynomial::operator-(const Polynomial& o) const { return *this + o * -1.0; }

Polynomial Polynomial::operator*(const Polynomial& o) const {
  std::vector<double> c(c_.size() + o.c_.size() - 1, 0.0);
  for (size_t i = 0; i < c_.size(); ++i)
    for (size_t j = 0; j < o.c_.size(); ++j) c[i + j] += c_[i] * o.c_[j];
  return Polynomial(c);
}

Polynomial Polynomial::operator*(double k) const {
  std::vector<double> c = c_;
  for (double& v : c) v *= k;
  return Polynomial(c);
}

void Polynomial::divide(const Polynomial& d, Polynomial& q, Polynomial& r) const {
  require(!d.isZero(), "polynomial division by zero");
  std::vector<double> rem = c_;
  const int nd = d.degree();
  const int nn = degree();
  if (nn < nd) {
    q = Polynomial::constant(0.0);
    r = *this;
    return;
  }
  std::vector<double> quo(static_cast<size_t>(nn - nd) + 1, 0.0);
  for (int i = 0; i <= nn - nd; ++i) {
    const double f = rem[static_cast<size_t>(i)] / d.c_[0];
    quo[static_cast<size_t>(i)] = f;
    for (int j = 0; j <= nd; ++j) rem[static_cast<size_t>(i + j)] -= f * d.c_[static_cast<size_t>(j)];
    rem[static_cast<size_t>(i)] = 0.0;
  }
  q = Polynomial(quo);
  std::vector<double> rr(rem.begin() + (nn - nd + 1), rem.end());
  r = Polynomial(rr);
}

Polynomial Polynomial::derivative() const {
  const int n = degree();
  if (n == 0) return Polynomial::constant(0.0);
  std::vector<double> c(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) c[static_cast<size_t>(i)] = c_[static_cast<size_t>(i)] * (n - i);
  return Polynomial(c);
}

Polynomial Polynomial::monic() const {
  require(!isZero(), "the zero polynomial has no monic form");
  return *this * (1.0 / c_[0]);
}

std::vector<std::complex<double>> Polynomial::roots() const {
  const int n = degree();
  std::vector<std::complex<double>> out;
  if (n <= 0) return out;
  Mat comp = Mat::Zero(n, n);
  for (int j = 0; j < n; ++j) comp(0, j) = -c_[static_cast<size_t>(j) + 1] / c_[0];
  for (int i = 1; i < n; ++i) comp(i, i - 1) = 1.0;
  Eigen::EigenSolver<Mat> es(comp, false);
  const Eigen::VectorXcd ev = es.eigenvalues();
  for (int i = 0; i < n; ++i) out.push_back(ev(i));
  return out;
}

bool Polynomial::isHurwitz(double margin) const {
  if (isZero()) return false;
  for (const auto& r : roots())
    if (!(r.real() < -margin)) return false;
  return true;
}

bool Polynomial::near(const Polynomial& a, const Polynomial& b, double tol) {
  const int n = std::max(a.degree(), b.degree());
  for (int k = 0; k <= n; ++k) {
    const double x = a.coeff(k), y = b.coeff(k);
    if (std::abs(x - y) > tol * std::max({1.0, std::abs(x), std::abs(y)})) return false;
  }
  return true;
}

}  // namespace fel
