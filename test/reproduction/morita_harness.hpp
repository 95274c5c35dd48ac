// SPDX-License-Identifier: BSD-3-Clause
// Shared harness of the Morita (2022) reproduction tests: the shipped experiment YAMLs
// (config/experiments/morita_*.yaml) loaded and varied in-process, runs observed step by step,
// seeds in parallel threads (the two cores of CI). Every run is a 16-40 s simulation at 1 ms.
#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/core/studies/update_rule.hpp"
#include "feedback_error_learning/core/laws/neural/nn_cascade.hpp"

using namespace fel;

namespace morita {

using namespace fel;


constexpr double kDeg = 57.29577951308232;
const double kJM = 2.25e-7;

inline std::string src(const std::string& rel) { return std::string(FEL_SOURCE_DIR) + "/" + rel; }

inline YAML::Node experiment(const std::string& name) {
  return config::loadYamlFile(src("config/experiments/" + name + ".yaml"));
}

inline void set(YAML::Node& y, const std::string& kv) { config::applyOverride(y, kv); }

struct RunResult {
  std::map<std::string, double> m;
  std::vector<double> e, u_ff, u_fb;  ///< per step
  std::map<std::string, Mat> params;  ///< final parameters of the active law
  bool diverged = false;
  double max_abs_us = 0.0;            ///< nn_cascade: max |u_s| over the observed window
};

/// Runs one configuration; `observe` sees the simulation after every step.
inline RunResult run(const YAML::Node& y, const std::function<void(Simulation&, RunResult&)>& observe = {}) {
  const config::Experiment ex = config::loadExperiment(y, "test");
  Simulation sim = ex.makeSimulation();
  RunResult rr;
  const unsigned long long n = ex.sim.numSteps();
  rr.e.reserve(n);
  while (sim.step() < n) {
    const bool ok = sim.stepOnce();
    rr.e.push_back(sim.last().e(0));
    rr.u_ff.push_back(sim.last().u_ff(0));
    rr.u_fb.push_back(sim.last().u_fb(0));
    if (observe) observe(sim, rr);
    if (!ok) break;
  }
  const SimulationResult r = sim.result();
  rr.diverged = r.diverged;
  for (const auto& kv : r.metrics) rr.m[kv.first] = kv.second;
  rr.params = sim.compensator().active().parameters();
  return rr;
}

inline double maxAbs(const std::vector<double>& v, double t0, double t1, double Ts = 1e-3) {
  double m = 0;
  for (size_t k = static_cast<size_t>(std::lround(t0 / Ts)); k < v.size() && k < static_cast<size_t>(std::lround(t1 / Ts)); ++k)
    m = std::max(m, std::abs(v[k]));
  return m;
}

/// Runs fn(i) for i in [0, n) in parallel threads (the two cores of CI).
inline void parallel(int n, const std::function<void(int)>& fn) {
  std::vector<std::thread> th;
  for (int i = 0; i < n; ++i) th.emplace_back(fn, i);
  for (auto& t : th) t.join();
}

/// The 40 s online training run (Ch. 5.4.1) with `seed`; its weights are written to a file.
inline std::string trainWeights(int seed) {
  YAML::Node y = experiment("morita_5_1_online");
  set(y, "compensator.laws.nn_online.seed=" + std::to_string(seed));
  set(y, "simulation.save_parameters=[]");
  const RunResult r = run(y);
  const std::string file = std::string(FEL_BINARY_DIR) + "/morita_trained_seed" + std::to_string(seed) + ".json";
  config::saveParameters(file, "nn_online", r.params);
  return file;
}

/// morita_5_2/5_3 with law, seed and the trained weights of that seed.
inline YAML::Node loadStep(const std::string& name, const std::string& law, int seed, const std::string& weights) {
  YAML::Node y = experiment(name);
  set(y, "compensator.law=" + law);
  set(y, "compensator.laws.nn_online.seed=" + std::to_string(seed));
  set(y, "compensator.laws.nn_offline.weights_file=" + weights);
  set(y, "compensator.laws.nn_integrated.weights_file=" + weights);
  return y;
}

const int kSeeds = 4;

}  // namespace morita
