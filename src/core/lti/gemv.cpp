// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti/gemv.hpp"

namespace fel {
namespace detail {

void gemvAddLarge(const Mat& A, const Vec& x, Vec& y) { y.noalias() += A * x; }

void gemvLarge(const Mat& A, const Vec& x, Vec& y) {
  y.setZero(A.rows());
  y.noalias() += A * x;
}

}  // namespace detail
}  // namespace fel
