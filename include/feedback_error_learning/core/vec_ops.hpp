// SPDX-License-Identifier: BSD-3-Clause
/// @file vec_ops.hpp
/// The per-step copies and sums of the loop's small dynamic vectors, entry by entry: Eigen's
/// general assignment costs tens of instructions for a vector of one or two entries. The same
/// numbers as d = s, d = a - b, d = a + b; d is resized only when its size differs (no
/// allocation once sized). A single entry (the SISO loops) is written without a loop, and so
/// is a copy of two: the compiler turns the loops into vector code or a memcpy/memset call,
/// whose set-up costs more than the entries.
#pragma once

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace vec {

inline void copy(Vec& d, const Vec& s) {
  const Eigen::Index n = s.size();
  if (d.size() != n) d.resize(n);
  const double* si = s.data();
  double* di = d.data();
  if (n == 1) {
    di[0] = si[0];
    return;
  }
  if (n == 2) {  // a second-order state
    di[0] = si[0];
    di[1] = si[1];
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) di[i] = si[i];
}
inline void diff(Vec& d, const Vec& a, const Vec& b) {
  const Eigen::Index n = a.size();
  if (d.size() != n) d.resize(n);
  const double *ai = a.data(), *bi = b.data();
  double* di = d.data();
  if (n == 1) {
    di[0] = ai[0] - bi[0];
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) di[i] = ai[i] - bi[i];
}
inline void sum(Vec& d, const Vec& a, const Vec& b) {
  const Eigen::Index n = a.size();
  if (d.size() != n) d.resize(n);
  const double *ai = a.data(), *bi = b.data();
  double* di = d.data();
  if (n == 1) {
    di[0] = ai[0] + bi[0];
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) di[i] = ai[i] + bi[i];
}
/// d = 0 with n entries.
inline void zero(Vec& d, Eigen::Index n) {
  if (d.size() != n) d.resize(n);
  double* di = d.data();
  if (n == 1) {
    di[0] = 0.0;
    return;
  }
  for (Eigen::Index i = 0; i < n; ++i) di[i] = 0.0;
}

}  // namespace vec
}  // namespace fel
