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
      const Eigen::Index m = in.w_derivs.cols();
      if (o.fb_reference_dot.size() != m) o.fb_reference_dot.resize(m);
      for (Eigen::Index i = 0; i < m; ++i) o.fb_reference_dot[i] = in.w_derivs(1, i);
    } else {
      o.fb_reference_dot.resize(0);
    }
  }
  vec::zero(o.u_ff, n_);
}

}  // namespace fel
