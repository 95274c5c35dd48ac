// SPDX-License-Identifier: BSD-3-Clause
// Benchmark of the engine's per-step cost (not a test). Prints the time per step of a full
// Simulation (plant, reference, prefilter, fb_only compensator, controller, metric histories)
// as a ratio against a baseline measured in the same run: the same plant and controller
// stepped by a hand-written loop over their discrete matrices (no engine, no allocation).
// Each is timed `reps` times (default 5), alternating, in the thread's CPU time, and the fastest
// run of each is reported: on a shared machine a single wall-clock run of the 3-ms hand loop is
// easily preempted.
//
// usage: bench_engine [horizon_s=200] [reps=5]
#include <algorithm>
#include <ctime>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "feedback_error_learning/config/experiment.hpp"

int main(int argc, char** argv) {
  // The thread's CPU time (time spent preempted by other processes is not the loop's cost).
  auto now = [] {
    timespec ts;
    clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
    return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
  };
  const double horizon = argc > 1 ? std::atof(argv[1]) : 200.0;
  const int reps = argc > 2 ? std::max(1, std::atoi(argv[2])) : 5;
  const char* yaml = R"(
simulation: {Ts: 0.001, horizon: 1.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, amplitude: 1.0, period: 5.0}
feedback_controller: {type: pd, Kp: 20, Kd: 1, tau: 0.01}
compensator: {prefilter: [1, 4, 4], law: fb_only}
)";
  YAML::Node root = YAML::Load(yaml);
  root["simulation"]["horizon"] = horizon;
  const auto ex = fel::config::loadExperiment(root, "bench");
  const auto n = ex.sim.numSteps();

  // Baseline: the same discrete blocks stepped by hand.
  fel::LtiBlock P(fel::TransferFunction(fel::Polynomial({1}), fel::Polynomial({1, 7, 12})), 1e-3);
  fel::LtiBlock K(fel::TransferFunction(fel::Polynomial({20 * 0.01 + 1, 20}), fel::Polynomial({0.01, 1})), 1e-3);
  fel::LtiBlock W(fel::TransferFunction(fel::Polynomial({1}), fel::Polynomial({1, 4, 4})), 1e-3);
  const Eigen::Matrix2d Pa = P.discrete().Ad, Wa = W.discrete().Ad;
  const Eigen::Vector2d Pb = P.discrete().Bd, Wb = W.discrete().Bd;
  const Eigen::RowVector2d Pc = P.discrete().C, Wc = W.discrete().C;
  const double Ka = K.discrete().Ad(0, 0), Kb = K.discrete().Bd(0, 0), Kc = K.discrete().C(0, 0),
               Kd = K.discrete().D(0, 0);
  double base = 1e300, eng = 1e300, acc = 0.0;
  fel::SimulationResult res;
  for (int rep = 0; rep < reps; ++rep) {
    Eigen::Vector2d xp = Eigen::Vector2d::Zero(), xw = Eigen::Vector2d::Zero();
    double xk = 0;
    acc = 0;
    double t0 = now();
    for (unsigned long long k = 0; k < n; ++k) {
      const double t = static_cast<double>(k) * 1e-3;
      const double r = std::sin(2 * M_PI * t / 5.0);
      const double w = Wc * xw, y = Pc * xp, e = w - y;
      const double u = Kc * xk + Kd * e;
      acc += e * e;
      xw = Wa * xw + Wb * r;
      xk = Ka * xk + Kb * e;
      xp = Pa * xp + Pb * u;
    }
    base = std::min(base, now() - t0);

    fel::Simulation sim = ex.makeSimulation();
    t0 = now();
    res = sim.run();
    eng = std::min(eng, now() - t0);
  }
  const double dn = static_cast<double>(n);
  std::printf("steps: %llu (%.0f s simulated), fastest of %d runs each\n", n, horizon, reps);
  std::printf("baseline hand loop: %8.1f ns/step   (check %.6g)\n", 1e9 * base / dn, std::sqrt(acc * 1e-3));
  std::printf("engine (fb_only):   %8.1f ns/step   (l2_e %.6g)\n", 1e9 * eng / dn, res.metrics[0].second);
  std::printf("ratio engine / baseline: %.1f\n", eng / base);
  std::printf("simulated seconds per CPU second: %.0f\n", horizon / eng);
  return 0;
}
