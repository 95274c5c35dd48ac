// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {
namespace detail {

void gemvAddLarge(const Mat& A, const Vec& x, Vec& y) { y.noalias() += A * x; }

void gemvLarge(const Mat& A, const Vec& x, Vec& y) {
  y.setZero(A.rows());
  y.noalias() += A * x;
}

namespace {
// Row i of A x for a fixed R x C, summed as gemvAdd's dynamic path sums it: one row (Eigen's
// dot) from the first product on, more rows from 0.
template <int R, int C>
inline double rowProduct(const double* a, const double* x, int i) {
  if (R == 1) {
    double c = a[0] * x[0];
    _Pragma("GCC unroll 4") for (int j = 1; j < C; ++j) c += a[j] * x[j];
    return c;
  }
  double c = 0.0;
  _Pragma("GCC unroll 4") for (int j = 0; j < C; ++j) c += a[i + j * R] * x[j];
  return c;
}

template <int R, int C>
void setKernel(const double* a, const double* x, double* y) {
  for (int i = 0; i < R; ++i) y[i] = 0.0 + rowProduct<R, C>(a, x, i);
}

template <int R, int C>
void addKernel(const double* a, const double* x, double* y) {
  for (int i = 0; i < R; ++i) y[i] += rowProduct<R, C>(a, x, i);
}

// x <- Ad x + Bd u as gemv then gemvAdd: each new entry summed in that order from the old state
// and input, which are copied first (x is overwritten entry by entry). Formed in registers and
// stored once: a scratch array written entry by entry and copied back right away was read with
// wider loads than its stores, which the CPU cannot forward from the store buffer (a stall of
// every step, the largest single cost of these kernels).
template <int N, int M>
void ltiStepKernel(const double* ad, const double* bd, double* x, const double* u) {
  double xs[N], us[M];
  _Pragma("GCC unroll 4") for (int j = 0; j < N; ++j) xs[j] = x[j];
  _Pragma("GCC unroll 4") for (int j = 0; j < M; ++j) us[j] = u[j];
  _Pragma("GCC unroll 4") for (int i = 0; i < N; ++i) {
    double v = 0.0 + rowProduct<N, N>(ad, xs, i);
    v += rowProduct<N, M>(bd, us, i);
    x[i] = v;
  }
}

// The same with one input u, Bd's column added entry by entry (LtiBlock::stepScalar).
template <int N>
void ltiStepScalarKernel(const double* ad, const double* bd, double* x, double u) {
  double xs[N];
  _Pragma("GCC unroll 4") for (int j = 0; j < N; ++j) xs[j] = x[j];
  _Pragma("GCC unroll 4") for (int i = 0; i < N; ++i) {
    double v = 0.0 + rowProduct<N, N>(ad, xs, i);
    v += bd[i] * u;
    x[i] = v;
  }
}

// y = C x + D u with one output row: gemv's 0 + C x, then gemvAdd's += D u (each a dot product).
template <int N, int M>
void ltiOutput1Kernel(const double* c, const double* d, const double* x, const double* u, double* y) {
  double v = 0.0 + rowProduct<1, N>(c, x, 0);
  v += rowProduct<1, M>(d, u, 0);
  y[0] = v;
}

#define FEL_GEMV_ROW(K, R) {K<R, 1>, K<R, 2>, K<R, 3>, K<R, 4>}
}  // namespace

const GemvKernel kGemvSet[kKernelMax][kKernelMax] = {
    FEL_GEMV_ROW(setKernel, 1), FEL_GEMV_ROW(setKernel, 2), FEL_GEMV_ROW(setKernel, 3),
    FEL_GEMV_ROW(setKernel, 4)};
const GemvKernel kGemvAdd[kKernelMax][kKernelMax] = {
    FEL_GEMV_ROW(addKernel, 1), FEL_GEMV_ROW(addKernel, 2), FEL_GEMV_ROW(addKernel, 3),
    FEL_GEMV_ROW(addKernel, 4)};
const LtiStepKernel kLtiStep[kKernelMax][kKernelMax] = {
    FEL_GEMV_ROW(ltiStepKernel, 1), FEL_GEMV_ROW(ltiStepKernel, 2), FEL_GEMV_ROW(ltiStepKernel, 3),
    FEL_GEMV_ROW(ltiStepKernel, 4)};
const LtiStepScalarKernel kLtiStepScalar[kKernelMax] = {ltiStepScalarKernel<1>, ltiStepScalarKernel<2>,
                                                        ltiStepScalarKernel<3>, ltiStepScalarKernel<4>};
const LtiOutputKernel kLtiOutput1[kKernelMax][kKernelMax] = {
    FEL_GEMV_ROW(ltiOutput1Kernel, 1), FEL_GEMV_ROW(ltiOutput1Kernel, 2), FEL_GEMV_ROW(ltiOutput1Kernel, 3),
    FEL_GEMV_ROW(ltiOutput1Kernel, 4)};
#undef FEL_GEMV_ROW

}  // namespace detail
}  // namespace fel
