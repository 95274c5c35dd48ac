// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/fb_only.hpp"

#include "feedback_error_learning/core/vec_ops.hpp"

namespace fel {

void FbOnlyLaw::outputInto(const LawInput& in, LawOutput& o) const {
  // Entry by entry (every step; nothing is resized once the outputs are sized).
  if (!use_prefilter_) {
    vec::copy(o.fb_reference, in.r);
    vec::copy(o.fb_reference_dot, in.r_dot);
  } else {
    vec::copy(o.fb_reference, in.w);
    if (in.w_derivs.rows() > 1) {  // row 1 of w_derivs: w'
      const Eigen::Index m = in.w_derivs.cols(), rows = in.w_derivs.rows();
      if (o.fb_reference_dot.size() != m) o.fb_reference_dot.resize(m);
      const double* d = in.w_derivs.data() + 1;  // column-major: entry (1, i) at 1 + i rows
      double* f = o.fb_reference_dot.data();
      if (m == 1) f[0] = d[0];
      else for (Eigen::Index i = 0; i < m; ++i) f[i] = d[i * rows];
    } else {
      o.fb_reference_dot.resize(0);
    }
  }
  vec::zero(o.u_ff, n_);
}

}  // namespace fel
