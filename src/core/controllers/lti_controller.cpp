// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/controllers/lti_controller.hpp"

namespace fel {

void LtiController::Params::validate() const {
  require(K.rows() > 0 && K.cols() > 0, "feedback_controller: empty transfer matrix");
  require(K.isProper(), "feedback_controller: every entry must be proper");
  require(rate_gain.size() == 0 || (rate_gain.rows() == K.rows() && rate_gain.cols() == K.cols()),
          "feedback_controller.derivative_gain: must have the size of the controller");
}

LtiController::LtiController(Params p, double Ts) : p_(std::move(p)) {
  p_.validate();
  block_ = LtiBlock(p_.K.realize(), Ts, p_.hold);
}

void LtiController::outputInto(const ControllerInput& in, Vec& u) const {
  block_.outputInto(in.e, u);
  if (p_.rate_gain.size()) {
    require(in.e_dot.size() == in.e.size(),
            "feedback_controller.derivative_gain: needs the error rate (a plant whose output "
            "rate is known and a law that gives the reference rate)");
    rate_.noalias() = p_.rate_gain * in.e_dot;
    u += rate_;
  }
}

}  // namespace fel
