// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/laws/fb_only.hpp"

namespace fel {

void FbOnlyLaw::outputInto(const LawInput& in, LawOutput& o) const {
  o.fb_reference = use_prefilter_ ? in.w : in.r;
  if (use_prefilter_ && in.w_derivs.rows() > 1) o.fb_reference_dot = in.w_derivs.row(1).transpose();
  else if (!use_prefilter_) o.fb_reference_dot = in.r_dot;
  else o.fb_reference_dot.resize(0);
  o.u_ff.setZero(n_);
}

}  // namespace fel
