// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/controllers/lti_controller.hpp"

#include <cmath>
#include <complex>

namespace fel {

void LtiController::Params::validate() const {
  require(K.rows() > 0 && K.cols() > 0, "feedback_controller: empty transfer matrix");
  require(K.isProper(), "feedback_controller: every entry must be proper");
  require(rate_gain.size() == 0 || (rate_gain.rows() == K.rows() && rate_gain.cols() == K.cols()),
          "feedback_controller.derivative_gain: must have the size of the controller");
}

LtiController::LtiController(Params p, double Ts) : p_(std::move(p)), Ts_(Ts) {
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

std::vector<TunableGain> LtiController::gains() const {
  if (p_.name != "static_gain") return {};
  std::vector<TunableGain> g;
  const GainRange finite;
  const bool siso = p_.K.rows() == 1 && p_.K.cols() == 1;
  for (int i = 0; i < p_.K.rows(); ++i)
    for (int j = 0; j < p_.K.cols(); ++j)
      g.push_back({siso ? std::string("K") : "K[" + std::to_string(i) + "][" + std::to_string(j) + "]",
                   p_.K(i, j)(std::complex<double>(0.0)).real(), finite,
                   "static feedback gain"});
  return g;
}

void LtiController::setGain(const std::string& name, double value) {
  const auto g = gains();
  int idx = -1;
  for (size_t k = 0; k < g.size(); ++k)
    if (g[k].name == name) idx = static_cast<int>(k);
  if (idx < 0) throw unknownGain(name);
  requireKey(std::isfinite(value), name, "must be finite");
  Mat K(p_.K.rows(), p_.K.cols());
  for (size_t k = 0; k < g.size(); ++k) K(static_cast<int>(k) / p_.K.cols(), static_cast<int>(k) % p_.K.cols()) = g[k].value;
  K(idx / p_.K.cols(), idx % p_.K.cols()) = value;
  Params p = p_;
  p.K = TfMatrix::gain(K);
  p.validate();
  block_ = LtiBlock(p.K.realize(), Ts_, p.hold);  // a static gain has no state to keep
  p_ = p;
}

}  // namespace fel
