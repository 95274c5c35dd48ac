// SPDX-License-Identifier: BSD-3-Clause
// Shared harness of the Noguchi 2011 reproduction tests: runs experiment files (with --set
// style overrides) in parallel threads and measures the tracking error e~ = w - y (the
// thesis's error in Ch. 3/4, and the virtual error of Ch. 5).
//
// Metrics (doc/reproduction/noguchi.md; the thesis reads its results from plots):
//  - e~^2 (Euclidean over channels) is averaged over 10 ms blocks (a multiple of every Ts
//    used), so the metrics do not depend on the sampling beyond discretization error;
//  - rms(t, T): RMS of e~ over the window [t - T, t) (T = one reference period);
//  - settleTime(level, T): the earliest t after which rms(., T) stays <= level up to the
//    horizon (+inf when the last window is above the level) — "convergence time";
//  - a run "diverges" when the engine stops it (|e|, |u| or |y| above the divergence bound) or
//    its final rms exceeds twice the FB-only level.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/true_values.hpp"
#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"

namespace noguchi {

using fel::Mat;
using fel::Vec;

constexpr double kBlock = 0.01;  // [s]

struct RunSpec {
  std::string file;
  std::vector<std::string> sets;
  double horizon = -1.0;  ///< < 0: the file's
  double Ts = -1.0;       ///< < 0: the file's
  double theta_every = 1.0;  ///< [s] Theta sampling
};

struct RunOut {
  RunSpec spec;
  bool diverged = false;
  double diverged_at = -1.0;
  double horizon = 0.0;
  double Ts = 0.0;
  std::vector<double> ms;  ///< mean e~^2 per 10 ms block
  double max_abs_u = 0.0, max_abs_x0 = 0.0, max_abs_y = 0.0;
  std::vector<std::pair<double, Mat>> theta;  ///< (t, Theta)
  double block_b_peak = 0.0;
  std::string law;

  /// RMS of e~ over [t - T, t).
  double rms(double t, double T) const {
    const long n = std::lround(T / kBlock);
    long j1 = std::min<long>(std::lround(t / kBlock), static_cast<long>(ms.size()));
    const long j0 = std::max<long>(0, j1 - n);
    if (j1 <= j0) return std::numeric_limits<double>::infinity();
    double s = 0.0;
    for (long j = j0; j < j1; ++j) s += ms[static_cast<size_t>(j)];
    return std::sqrt(s / static_cast<double>(j1 - j0));
  }
  double finalRms(double T) const {
    if (diverged) return std::numeric_limits<double>::infinity();
    return rms(static_cast<double>(ms.size()) * kBlock, T);
  }
  /// Earliest t after which rms(., T) stays <= level up to the end (inf if never).
  double settleTime(double level, double T) const {
    if (diverged) return std::numeric_limits<double>::infinity();
    const long n = std::lround(T / kBlock);
    const long N = static_cast<long>(ms.size());
    if (N < n) return std::numeric_limits<double>::infinity();
    double s = 0.0;
    for (long j = 0; j < n; ++j) s += ms[static_cast<size_t>(j)];
    long last_bad = -1;  // window end index (exclusive) of the last window above the level
    for (long end = n;; ++end) {
      if (std::sqrt(s / static_cast<double>(n)) > level) last_bad = end;
      if (end == N) break;
      s += ms[static_cast<size_t>(end)] - ms[static_cast<size_t>(end - n)];
    }
    if (last_bad == N) return std::numeric_limits<double>::infinity();
    // Never above: settled from the first full window on.
    return static_cast<double>(last_bad < 0 ? n : last_bad) * kBlock;
  }
  const Mat& finalTheta() const { return theta.back().second; }
  /// Theta at the sample closest to t.
  const Mat& thetaAt(double t) const {
    size_t best = 0;
    for (size_t i = 0; i < theta.size(); ++i)
      if (std::abs(theta[i].first - t) < std::abs(theta[best].first - t)) best = i;
    return theta[best].second;
  }
  /// max |Theta(t) - Theta(end)| over t in [from, end].
  double thetaDrift(double from) const {
    double d = 0.0;
    for (const auto& p : theta)
      if (p.first >= from) d = std::max(d, (p.second - finalTheta()).cwiseAbs().maxCoeff());
    return d;
  }
};

inline std::string path(const std::string& file) {
  return std::string(FEL_SOURCE_DIR) + "/config/experiments/" + file;
}

inline fel::config::Experiment load(const RunSpec& s) {
  YAML::Node root = fel::config::loadYamlFile(path(s.file));
  // The claims are about the laws themselves (several say a law diverges): the divergence guard
  // (compensator.guard) would turn a divergence into an FB-only run.
  fel::config::applyOverride(root, "compensator.guard.enabled=false");
  // FEL_REPRO_INTEGRATOR=continuous runs every claim in the thesis's continuous-time setting
  // (the continuous column of doc/reproduction/noguchi.md); a spec's own sets still override it.
  // A diverging run (5.5.1's Ch. 4 law) needs ever smaller steps: 1000 steps per 1 ms sample
  // report it as diverged (at 41.05 s) where the default 100000 grinds on for many minutes.
  if (const char* integrator = std::getenv("FEL_REPRO_INTEGRATOR")) {
    fel::config::applyOverride(root, std::string("simulation.integrator=") + integrator);
    fel::config::applyOverride(root, "simulation.continuous.max_steps_per_sample=1000");
  }
  for (const auto& a : s.sets) fel::config::applyOverride(root, a);
  if (s.horizon > 0) fel::config::applyOverride(root, "simulation.horizon=" + std::to_string(s.horizon));
  if (s.Ts > 0) {
    char buf[64];
    std::snprintf(buf, sizeof(buf), "simulation.Ts=%.17g", s.Ts);
    fel::config::applyOverride(root, buf);
  }
  return fel::config::loadExperiment(root, s.file);
}

inline RunOut run(const RunSpec& spec) {
  const fel::config::Experiment ex = load(spec);
  fel::Simulation sim = ex.makeSimulation();
  RunOut o;
  o.spec = spec;
  o.Ts = ex.sim.Ts;
  o.horizon = ex.sim.horizon;
  o.law = sim.compensator().activeId();
  const long per_block = std::lround(kBlock / o.Ts);
  const long theta_every = std::max<long>(1, std::lround(spec.theta_every / o.Ts));
  double acc = 0.0;
  long in_block = 0;
  auto sampleTheta = [&](double t) {
    o.theta.emplace_back(t, sim.compensator().active().status().theta);
  };
  sampleTheta(0.0);
  const fel::SimulationResult r = sim.run([&](const fel::StepSignals& s) {
    const double e2 = (s.w - s.y).squaredNorm();
    acc += e2;
    if (++in_block == per_block) {
      o.ms.push_back(acc / static_cast<double>(per_block));
      acc = 0.0;
      in_block = 0;
    }
    if (s.u.allFinite()) o.max_abs_u = std::max(o.max_abs_u, s.u.cwiseAbs().maxCoeff());
    if (s.y.allFinite()) o.max_abs_y = std::max(o.max_abs_y, s.y.cwiseAbs().maxCoeff());
    if (s.x.size() > 0 && std::isfinite(s.x(0))) o.max_abs_x0 = std::max(o.max_abs_x0, std::abs(s.x(0)));
    if ((static_cast<long>(s.k) + 1) % theta_every == 0) sampleTheta(s.t + o.Ts);
  });
  o.diverged = r.diverged;
  o.diverged_at = r.diverged_at;
  const fel::LawStatus st = sim.compensator().active().status();
  auto it = st.values.find("block_b_y2_peak");
  if (it != st.values.end()) o.block_b_peak = it->second;
  return o;
}

/// Runs the specs on two worker threads (the CI machine has 2 cores).
inline std::vector<RunOut> runAll(const std::vector<RunSpec>& specs, unsigned workers = 2) {
  std::vector<RunOut> out(specs.size());
  std::atomic<size_t> next{0};
  std::mutex err_mutex;
  std::string err;
  auto worker = [&] {
    for (size_t i; (i = next++) < specs.size();) {
      try {
        out[i] = run(specs[i]);
      } catch (const std::exception& e) {
        std::lock_guard<std::mutex> lk(err_mutex);
        err += specs[i].file + ": " + e.what() + "\n";
      }
    }
  };
  std::vector<std::thread> th;
  for (unsigned w = 0; w < std::max(1u, workers); ++w) th.emplace_back(worker);
  for (auto& t : th) t.join();
  if (!err.empty()) throw std::runtime_error(err);
  return out;
}

/// Prints and records one measured number (shows up in the JUnit XML).
inline void report(const std::string& key, double v) {
  std::printf("  [measured] %-48s %.6g\n", key.c_str(), v);
  ::testing::Test::RecordProperty(key, std::to_string(v));
}

/// Relative distance of Theta from the true Theta_0 (max-norm ratio).
inline double relDistance(const Mat& th, const Mat& th0) {
  return (th - th0).cwiseAbs().maxCoeff() / std::max(1.0, th0.cwiseAbs().maxCoeff());
}

}  // namespace noguchi
