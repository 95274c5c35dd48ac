// SPDX-License-Identifier: BSD-3-Clause
// YAML of the feedback controllers (`feedback_controller.type`): tf, static_gain, pd, pi,
// parallel_pid (Noguchi's loops and the textbook), pid and pole_placement_pid (Morita's discrete
// PID). Keys and defaults: doc/configuration.md ("feedback_controller"). The disturbance
// observer wraps any of them (`feedback_controller.disturbance_observer`, see makeController in
// experiment.cpp).
#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/config/registry.hpp"
#include "feedback_error_learning/core/controllers/parallel_pid.hpp"
#include "feedback_error_learning/core/controllers/pid.hpp"
#include "feedback_error_learning/core/controllers/lti_controller.hpp"

namespace fel {
namespace config {
namespace {

/// The pd controller's approximate-derivative time constant when `tau` is absent [s].
constexpr double kPdTau = 0.01;

/// `derivative_gain`: a number (times the identity) or a matrix of the controller's size; empty
/// when absent (no derivative feedback).
Mat derivativeGain(const ConfigNode& n, const TfMatrix& K) {
  if (!n.has("derivative_gain")) return Mat();
  const Mat kd = n["derivative_gain"].asMatrix();
  return kd.size() == 1 ? Mat(Mat::Identity(K.rows(), K.cols()) * kd(0, 0)) : kd;
}

std::unique_ptr<FeedbackController> makeTfController(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "K", "derivative_gain", "discretization"});
  LtiController::Params p;
  p.K = parseTfMatrix(n["K"], m);
  p.hold = parseHold(n.optional("discretization"), p.hold);
  p.rate_gain = derivativeGain(n, p.K);
  p.name = "tf";
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

std::unique_ptr<FeedbackController> makeStaticGain(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "K", "derivative_gain"});
  Mat K = n["K"].asMatrix();
  if (K.size() == 1 && m > 1) K = Mat::Identity(m, m) * K(0, 0);
  LtiController::Params p;
  p.K = TfMatrix::gain(K);
  p.rate_gain = derivativeGain(n, p.K);
  p.name = "static_gain";
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

// PD with approximate derivative K_p + K_d s/(tau s + 1) = ((K_p tau + K_d) s + K_p)/(tau s + 1).
std::unique_ptr<FeedbackController> makePd(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Kd", "tau", "discretization"});
  const double kp = n["Kp"].asDouble(), kd = n["Kd"].asDouble(), tau = n.get("tau", kPdTau);
  if (tau <= 0.0) n["tau"].fail("must be > 0 [s] (approximate derivative s/(tau s + 1))");
  const TransferFunction g(Polynomial({kp * tau + kd, kp}), Polynomial({tau, 1.0}));
  LtiController::Params p;
  p.K = TfMatrix::diagonal(std::vector<TransferFunction>(static_cast<size_t>(m), g));
  p.name = "pd";
  p.hold = parseHold(n.optional("discretization"), p.hold);
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

// PI K_p + K_i / s.
std::unique_ptr<FeedbackController> makePi(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Ki", "discretization"});
  const double kp = n["Kp"].asDouble(), ki = n["Ki"].asDouble();
  const TransferFunction g(Polynomial({kp, ki}), Polynomial({1.0, 0.0}));
  LtiController::Params p;
  p.K = TfMatrix::diagonal(std::vector<TransferFunction>(static_cast<size_t>(m), g));
  p.name = "pi";
  p.hold = parseHold(n.optional("discretization"), p.hold);
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new LtiController(p, Ts)); });
}

std::unique_ptr<FeedbackController> makeParallelPid(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Ki", "Kd", "tau", "u_min", "u_max", "anti_windup", "anti_windup_gain",
               "discretization"});
  ParallelPid::Params p;
  p.Kp = perChannel(n["Kp"], m);
  p.Ki = n.has("Ki") ? perChannel(n["Ki"], m) : Vec(Vec::Zero(m));
  p.Kd = n.has("Kd") ? perChannel(n["Kd"], m) : Vec(Vec::Zero(m));
  p.tau = n.get("tau", p.tau);
  p.hold = parseHold(n.optional("discretization"), p.hold);
  if (n.has("u_min")) p.u_min = perChannel(n["u_min"], m);
  if (n.has("u_max")) p.u_max = perChannel(n["u_max"], m);
  if (n.has("anti_windup")) {
    const std::string a = n["anti_windup"].asEnum({"none", "back_calculation", "clamping"});
    p.anti_windup = a == "back_calculation" ? ParallelPid::AntiWindup::kBackCalculation
                    : a == "clamping"       ? ParallelPid::AntiWindup::kClamping
                                            : ParallelPid::AntiWindup::kNone;
  }
  if (n.has("anti_windup_gain")) {
    if (p.anti_windup != ParallelPid::AntiWindup::kBackCalculation)
      n["anti_windup_gain"].fail("only used with anti_windup: back_calculation");
    p.Kb = n["anti_windup_gain"].asDouble();
    if (p.Kb <= 0.0) n["anti_windup_gain"].fail("must be > 0 [1/s]");
  }
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new ParallelPid(p, Ts)); });
}

PidController::Params pidOptions(const ConfigNode& n) {
  PidController::Params p;
  const std::string integ = n.has("integral") ? n["integral"].asEnum({"forward", "backward", "trapezoidal"}) : "forward";
  p.integral = integ == "backward" ? PidController::Integral::kBackward
               : integ == "trapezoidal" ? PidController::Integral::kTrapezoidal
                                        : PidController::Integral::kForward;
  const std::string der = n.has("derivative") ? n["derivative"].asEnum({"backward", "filtered", "rate"}) : "backward";
  p.derivative = der == "filtered" ? PidController::Derivative::kFiltered
                 : der == "rate"   ? PidController::Derivative::kRate
                                   : PidController::Derivative::kBackward;
  p.tau = n.get("tau", p.tau);
  return p;
}

std::unique_ptr<FeedbackController> makePid(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "Kp", "Ki", "Kd", "integral", "derivative", "tau"});
  if (m != 1) n.fail("pid is single-channel, the plant has " + std::to_string(m) + " outputs");
  PidController::Params p = pidOptions(n);
  p.gains.Kp = n["Kp"].asDouble();
  p.gains.Ki = n.get("Ki", p.gains.Ki);
  p.gains.Kd = n.get("Kd", p.gains.Kd);
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new PidController(p, Ts)); });
}

// Morita (2.56)-(2.58) for P = A/(s(Bs+1)); A, B given or from K_t, R, J (A = 1/K_t, B = JR/K_t^2).
std::unique_ptr<FeedbackController> makePolePlacementPid(const ConfigNode& n, double Ts, int m) {
  n.allowKeys({"type", "A", "B", "K_t", "R", "J", "alpha", "zeta", "omega_n", "integral",
               "derivative", "tau"});
  if (m != 1) n.fail("pole_placement_pid is single-channel, the plant has " + std::to_string(m) + " outputs");
  double A, B;
  if (n.has("A") || n.has("B")) {
    if (n.has("K_t") || n.has("R") || n.has("J")) n.fail("give either A, B or K_t, R, J, not both");
    A = n["A"].asDouble();
    B = n["B"].asDouble();
  } else {
    const double kt = n["K_t"].asDouble(), R = n["R"].asDouble(), J = n["J"].asDouble();
    if (!(kt > 0)) n["K_t"].fail("must be > 0 [N m/A]");
    if (!(R > 0)) n["R"].fail("must be > 0 [Ohm]");
    if (!(J > 0)) n["J"].fail("must be > 0 [kg m^2]");
    A = 1.0 / kt;
    B = J * R / (kt * kt);
  }
  PidController::Params p = pidOptions(n);
  p.gains = n.wrap([&] {
    return polePlacementPid(A, B, n["alpha"].asDouble(), n["zeta"].asDouble(), n["omega_n"].asDouble());
  });
  return n.wrap([&] { return std::unique_ptr<FeedbackController>(new PidController(p, Ts)); });
}

const bool kRegistered =
    registerController("tf", makeTfController) && registerController("static_gain", makeStaticGain) &&
    registerController("pd", makePd) && registerController("pi", makePi) &&
    registerController("parallel_pid", makeParallelPid) && registerController("pid", makePid) &&
    registerController("pole_placement_pid", makePolePlacementPid);

}  // namespace
}  // namespace config
}  // namespace fel
