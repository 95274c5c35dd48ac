// SPDX-License-Identifier: BSD-3-Clause
// AdaptationGain in continuous time (simulation.integrator: continuous): the gain's ODE state,
// its derivative and Theta = B A^{-1} at a state. The sampled steps are in adaptation_gain.cpp.
#include "feedback_error_learning/core/laws/linear/adaptation_gain.hpp"

#include <cmath>
#include <limits>

namespace fel {
// ---------------------------------------------------------------------------------------------
// AdaptationGain: continuous time
// ---------------------------------------------------------------------------------------------
namespace {
// Packed upper triangle of a symmetric n x n matrix, column by column: (0,0), (0,1), (1,1), ...
int triSize(int n) { return n * (n + 1) / 2; }
}  // namespace

int AdaptationGain::continuousSize(int m, int k) const {
  const int p = structured_ ? s_.params : m * k;
  if (!hasInformation()) return p;
  const int n = structured_ ? s_.params : k;
  return triSize(n) + p;
}

void AdaptationGain::packContinuous(const Mat& theta, Eigen::Ref<Vec> q) const {
  if (!hasInformation()) {
    if (structured_) q = s_.toParams(theta);
    else q = Eigen::Map<const Vec>(theta.data(), theta.size());
    return;
  }
  const int n = static_cast<int>(A_.rows());
  int o = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) q(o++) = p_.sigma * A_(i, j);
  q.tail(B_.size()) = p_.sigma * Eigen::Map<const Vec>(B_.data(), B_.size());
}

void AdaptationGain::thetaAt(const Eigen::Ref<const Vec>& q, Mat& theta) const {
  if (!hasInformation()) {
    if (structured_) {
      s_.toTheta(q, theta);
    } else {
      theta.resize(m(), k());
      Eigen::Map<Vec>(theta.data(), theta.size()) = q;
    }
    return;
  }
  // Theta = B A^{-1} with A symmetric positive definite, packed as its upper triangle: a plain
  // Cholesky A = L L^T and two triangular solves per row of B (this runs at every evaluation of
  // the loop's right-hand side; n is small, so loops beat Eigen's blocked routines here).
  const int n = static_cast<int>(A_.rows());
  const int brows = static_cast<int>(B_.rows());
  const double* a = q.data();
  const double* b = q.data() + n * (n + 1) / 2;
  ahat_.resize(n, n);
  double* L = ahat_.data();  // L row by row: L[i n + k], k <= i (contiguous inner loops)
  for (int i = 0; i < n; ++i) {
    double* Li = L + i * n;
    const double* ai = a + i * (i + 1) / 2;  // packed column i: A(0..i, i) = A(i, 0..i)
    for (int j = 0; j <= i; ++j) {
      const double* Lj = L + j * n;
      double v = ai[j];
      for (int k = 0; k < j; ++k) v -= Li[k] * Lj[k];
      if (j < i) {
        Li[j] = v / Lj[j];
      } else {
        // (v <= 0 cannot happen for A = I + sigma int xi~ xi~^T; a blown-up state gives NaN,
        // which the solver reports as a divergence.)
        Li[i] = v > 0.0 ? std::sqrt(v) : std::numeric_limits<double>::quiet_NaN();
      }
    }
  }
  const int rows = structured_ ? 1 : brows;
  bhat_.resize(n, rows);  // solutions, one column per row of B (structured: b = B^T)
  for (int r = 0; r < rows; ++r) {
    double* z = bhat_.data() + r * n;
    for (int i = 0; i < n; ++i) {  // L z = b
      const double* Li = L + i * n;
      double v = b[i * brows + r];  // B(r, i), B column-major m x n
      for (int k = 0; k < i; ++k) v -= Li[k] * z[k];
      z[i] = v / Li[i];
    }
    for (int i = n - 1; i >= 0; --i) {  // L^T x = z, by columns of L^T (rows of L)
      const double* Li = L + i * n;
      z[i] /= Li[i];
      const double zi = z[i];
      for (int k = 0; k < i; ++k) z[k] -= Li[k] * zi;
    }
  }
  if (structured_) {
    s_.toTheta(bhat_.col(0), theta);
    return;
  }
  theta.resize(brows, n);
  theta = bhat_.transpose();
}

void AdaptationGain::unpackContinuous(const Eigen::Ref<const Vec>& q, Mat& theta) {
  if (!hasInformation()) {
    thetaAt(q, theta);
    if (structured_) ps_ = s_.toParams(theta);
    return;
  }
  const int n = static_cast<int>(A_.rows());
  int o = 0;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i <= j; ++i) {
      A_(i, j) = A_(j, i) = q(o) / p_.sigma;
      ++o;
    }
  B_ = Eigen::Map<const Mat>(q.data() + o, B_.rows(), B_.cols()) / p_.sigma;
  resync(theta);
}

void AdaptationGain::gradientDerivative(const Vec& teach, const Vec& xi, Eigen::Ref<Vec> dq) const {
  Eigen::Map<Mat>(dq.data(), teach.size(), xi.size()).noalias() = (p_.alpha * teach) * xi.transpose();
}

void AdaptationGain::errorModelDerivative(const Eigen::Ref<const Vec>& q, const Vec& eps,
                                          const Eigen::Ref<const Vec>& target,
                                          const Eigen::Ref<const Vec>& xit, Eigen::Ref<Vec> dq) const {
  if (structured_) structuredRegressor(xit);
  if (!hasInformation()) {
    if (structured_) dq.noalias() = (p_.alpha * phi_) * eps;
    else Eigen::Map<Mat>(dq.data(), eps.size(), xit.size()).noalias() = (p_.alpha * eps) * xit.transpose();
    return;
  }
  // sigma A' = sigma v v^T (- lambda sigma A), sigma B' = sigma t v^T (- lambda sigma B), with
  // v = xi~ (or the columns of Phi with a structure).
  const double s = p_.sigma;
  const int n = static_cast<int>(A_.rows());
  int o = 0;
  if (structured_) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= j; ++i) dq(o++) = s * phi_.row(i).dot(phi_.row(j));
    dq.segment(o, n).noalias() = s * (phi_ * target);
  } else {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i <= j; ++i) dq(o++) = s * xit(i) * xit(j);
    Eigen::Map<Mat>(dq.data() + o, target.size(), n).noalias() = (s * target) * xit.transpose();
  }
  if (p_.type == GainType::kForgetting && p_.lambda > 0.0) dq.noalias() -= p_.lambda * q;
}

}  // namespace fel
