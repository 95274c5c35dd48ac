// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/lti_block.hpp"

namespace fel {

LtiBlock::LtiBlock(const StateSpace& ss, double Ts) : ss_(ss), d_(discretizeZoh(ss, Ts)) {
  x_ = Vec::Zero(ss.numStates());
}

Vec LtiBlock::output(const Vec& u) const {
  require(u.size() == numInputs(), "LTI block: input has size " + std::to_string(u.size()) +
                                       ", expected " + std::to_string(numInputs()));
  return d_.C * x_ + d_.D * u;
}

void LtiBlock::step(const Vec& u) {
  require(u.size() == numInputs(), "LTI block: input has size " + std::to_string(u.size()) +
                                       ", expected " + std::to_string(numInputs()));
  x_ = d_.Ad * x_ + d_.Bd * u;
}

void LtiBlock::setState(const Vec& x) {
  require(x.size() == numStates(), "LTI block: state has size " + std::to_string(x.size()) +
                                       ", expected " + std::to_string(numStates()));
  x_ = x;
}

}  // namespace fel
