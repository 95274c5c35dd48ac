// SPDX-License-Identifier: BSD-3-Clause
/// @file gemv.hpp
/// y = A x and y += A x for the small dynamic-size blocks of the per-step path, without Eigen's
/// general matrix-vector dispatch (a few hundred instructions per call for a 2 x 2 block), with
/// the same rounding as Eigen 3.4's product evaluators: each entry of A x is summed over the
/// columns in order, starting from 0, and then added to y; a one-row A takes Eigen's dot
/// product (summed from the first product, not from 0), as Eigen does. So the result is bit for
/// bit the one of `y.noalias() = A * x` / `y.noalias() += A * x` (checked by the engine's
/// before/after traces), at a fraction of the cost.
///
/// Blocks of up to 4 x 4 go to kernels of their fixed shape (fully unrolled, one indirect call
/// through a table); the other small blocks to a loop over the dynamic sizes; larger ones to Eigen.
#pragma once

#include "feedback_error_learning/core/types.hpp"

namespace fel {

namespace detail {
/// The large blocks' path, out of line so that the small path inlines into its callers.
void gemvAddLarge(const Mat& A, const Vec& x, Vec& y);
void gemvLarge(const Mat& A, const Vec& x, Vec& y);
/// A kernel of one fixed shape R x C: y = 0 + A x (kSet) or y += A x (kAdd), A column-major.
using GemvKernel = void (*)(const double* a, const double* x, double* y);
constexpr Eigen::Index kKernelMax = 4;
extern const GemvKernel kGemvSet[kKernelMax][kKernelMax];
extern const GemvKernel kGemvAdd[kKernelMax][kKernelMax];
/// The discrete LTI step x <- Ad x + Bd u of one fixed shape (N states, M inputs), in place.
using LtiStepKernel = void (*)(const double* ad, const double* bd, double* x, const double* u);
extern const LtiStepKernel kLtiStep[kKernelMax][kKernelMax];
/// The same for one input given as a scalar, Bd's column added as x_i += b_i u.
using LtiStepScalarKernel = void (*)(const double* ad, const double* bd, double* x, double u);
extern const LtiStepScalarKernel kLtiStepScalar[kKernelMax];
/// The output y = C x + D u of a one-output block of one fixed shape (N states, M inputs).
using LtiOutputKernel = void (*)(const double* c, const double* d, const double* x, const double* u, double* y);
extern const LtiOutputKernel kLtiOutput1[kKernelMax][kKernelMax];
/// True when a rows x cols block has a fixed-shape kernel.
inline bool hasKernel(Eigen::Index rows, Eigen::Index cols) {
  return static_cast<unsigned long>(rows - 1) < static_cast<unsigned long>(kKernelMax) &&
         static_cast<unsigned long>(cols - 1) < static_cast<unsigned long>(kKernelMax);
}

/// y = 0 + A x (kAdd false) or y += A x (kAdd true) for a dense R x cols A (column-major), R a
/// compile-time size: accumulated column by column with the R rows side by side (unrolled, so
/// the compiler can pair them in vector instructions). Each row still sums its products in
/// column order from 0, the numbers of the loops above.
template <int R, bool kAdd>
inline void gemvColumns(const double* a, int cols, const double* x, double* y) {
  double acc[R];
#pragma GCC unroll 8
  for (int i = 0; i < R; ++i) acc[i] = 0.0;
  for (int j = 0; j < cols; ++j) {
    const double xj = x[j];
    const double* col = a + j * R;
#pragma GCC unroll 8
    for (int i = 0; i < R; ++i) acc[i] += col[i] * xj;
  }
#pragma GCC unroll 8
  for (int i = 0; i < R; ++i) {
    if (kAdd) y[i] += acc[i];
    else y[i] = 0.0 + acc[i];
  }
}
}  // namespace detail

/// y += A x. @pre x.size() == A.cols(), y.size() == A.rows(), x and y do not overlap.
inline __attribute__((always_inline)) void gemvAdd(const Mat& A, const Vec& x, Vec& y) {
  const Eigen::Index rows = A.rows(), cols = A.cols();
  if (detail::hasKernel(rows, cols)) {
    detail::kGemvAdd[rows - 1][cols - 1](A.data(), x.data(), y.data());
    return;
  }
  if (rows * cols > 256) {
    detail::gemvAddLarge(A, x, y);
    return;
  }
  if (rows == 1) {
    y(0) += 1.0 * A.row(0).dot(x);
    return;
  }
  const double* a = A.data();
  const double* xs = x.data();
  double* ys = y.data();
  for (Eigen::Index i = 0; i < rows; ++i) {
    double c = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) c += a[i + j * rows] * xs[j];
    ys[i] += c;
  }
}

/// y = A x (y is resized): the same numbers as y.setZero(A.rows()) followed by gemvAdd, each
/// entry written once as 0.0 + (A x)_i (no memset).
inline __attribute__((always_inline)) void gemv(const Mat& A, const Vec& x, Vec& y) {
  const Eigen::Index rows = A.rows(), cols = A.cols();
  if (detail::hasKernel(rows, cols)) {
    if (y.size() != rows) y.resize(rows);
    detail::kGemvSet[rows - 1][cols - 1](A.data(), x.data(), y.data());
    return;
  }
  if (rows * cols > 256) {
    detail::gemvLarge(A, x, y);
    return;
  }
  if (y.size() != rows) y.resize(rows);
  if (rows == 1) {
    y(0) = 0.0 + 1.0 * A.row(0).dot(x);
    return;
  }
  const double* a = A.data();
  const double* xs = x.data();
  double* ys = y.data();
  for (Eigen::Index i = 0; i < rows; ++i) {
    double c = 0.0;
    for (Eigen::Index j = 0; j < cols; ++j) c += a[i + j * rows] * xs[j];
    ys[i] = 0.0 + c;
  }
}

/// y = C x + D u, the numbers of gemv(C, x, y); gemvAdd(D, u, y), in one fixed-shape kernel for
/// one output, up to 4 states and inputs. @pre C and D with the same rows, x and u their columns.
inline __attribute__((always_inline)) void ltiOutput(const Mat& C, const Mat& D, const Vec& x, const Vec& u, Vec& y) {
  const Eigen::Index n = C.cols(), m = D.cols();
  if (C.rows() == 1 && detail::hasKernel(n, m)) {
    if (y.size() != 1) y.resize(1);
    detail::kLtiOutput1[n - 1][m - 1](C.data(), D.data(), x.data(), u.data(), y.data());
    return;
  }
  gemv(C, x, y);
  gemvAdd(D, u, y);
}

/// x <- Ad x + Bd u, the numbers of gemv(Ad, x, tmp); gemvAdd(Bd, u, tmp); x.swap(tmp), in one
/// fixed-shape kernel for up to 4 states and inputs (tmp is then not used).
/// @pre Ad square of x's size, Bd with Ad's rows and u's size as columns.
inline __attribute__((always_inline)) void ltiStep(const Mat& Ad, const Mat& Bd, Vec& x, const Vec& u, Vec& tmp) {
  const Eigen::Index n = Ad.rows(), m = Bd.cols();
  if (detail::hasKernel(n, m)) {
    detail::kLtiStep[n - 1][m - 1](Ad.data(), Bd.data(), x.data(), u.data());
    return;
  }
  gemv(Ad, x, tmp);
  gemvAdd(Bd, u, tmp);
  x.swap(tmp);
}

}  // namespace fel
