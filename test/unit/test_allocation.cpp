// SPDX-License-Identifier: BSD-3-Clause
// The per-step path allocates nothing (issue #12): a counting malloc over a run of every
// experiment file. After a short warm-up (buffers take their sizes on the first steps), no
// step may allocate: not the plant, reference, prefilter, law, controller, engine or
// its metric histories, nor the periodic work of update 1000 that the 1000 counted steps hold:
// the divergence guard's checkpoint and the variable gains' LDLT resync. Scheduled events (a
// plant parameter change rebuilds the model, a law switch may warm a filter) are not per-step
// work and are removed from the runs.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "allocation_count.hpp"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/lti/polynomial.hpp"

// Every heap allocation of the process goes through malloc / calloc / realloc (operator new,
// std::string and Eigen's aligned allocator call malloc), so the test counts there: the binary's
// definitions interpose on glibc's and forward to its __libc_* entry points.
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
}

namespace {
std::atomic<unsigned long long> g_news{0};
}  // namespace

extern "C" void* malloc(std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  return __libc_malloc(n);
}
extern "C" void* calloc(std::size_t n, std::size_t size) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  return __libc_calloc(n, size);
}
extern "C" void* realloc(void* p, std::size_t n) {
  g_news.fetch_add(1, std::memory_order_relaxed);
  return __libc_realloc(p, n);
}

unsigned long long fel_test::allocations() { return g_news.load(); }

namespace {

using fel::Simulation;

std::string src(const std::string& rel) { return std::string(FEL_SOURCE_DIR) + "/" + rel; }

/// Allocations during `steps` steps after `warmup` steps of experiment `file`.
unsigned long long allocationsPerRun(const std::string& file, unsigned long long warmup,
                                     unsigned long long steps) {
  YAML::Node y = fel::config::loadYamlFile(file);
  y["simulation"].remove("events");
  y["simulation"]["horizon"] = (warmup + steps + 10) * y["simulation"]["Ts"].as<double>(1e-3);
  const std::string cwd = std::filesystem::current_path().string();
  std::filesystem::current_path(FEL_SOURCE_DIR);  // weights_file paths are relative to the package
  const fel::config::Experiment ex = fel::config::loadExperiment(y, "alloc");
  std::filesystem::current_path(cwd);
  Simulation sim = ex.makeSimulation();
  for (unsigned long long k = 0; k < warmup; ++k) sim.stepOnce();
  const unsigned long long before = g_news.load();
  for (unsigned long long k = 0; k < steps; ++k) sim.stepOnce();
  return g_news.load() - before;
}

}  // namespace

TEST(Allocation, NoStepOfAnyExperimentAllocates) {
  int files = 0;
  std::string bad;
  for (const auto& e : std::filesystem::directory_iterator(src("config/experiments"))) {
    if (e.path().extension() != ".yaml") continue;
    const unsigned long long n = allocationsPerRun(e.path().string(), 50, 1000);  // steps 50..1049
    std::printf("%-40s %llu allocations in 1000 steps\n", e.path().stem().c_str(), n);
    if (n != 0) bad += " " + e.path().stem().string();
    ++files;
  }
  EXPECT_GT(files, 20);
  EXPECT_TRUE(bad.empty()) << "these experiments allocate per step:" << bad;
}

TEST(Allocation, TheCounterSeesAnAllocation) {
  // Polynomial::roots() allocates inside the core library (opaque to the optimizer here).
  const unsigned long long before = g_news.load();
  const auto r = fel::Polynomial({1.0, 3.0, 2.0}).roots();
  EXPECT_EQ(r.size(), 2);
  EXPECT_GE(g_news.load() - before, 1u);
}

// simulation.integrator: continuous (issue #13): the solver's steps and the samples allocate
// nothing either. A run allocates a fixed amount when it starts (the loop, the solver, the
// stepper of each segment); doubling the horizon of an experiment without events or reference
// jumps must not add a single allocation.
TEST(Allocation, ContinuousRunsDoNotAllocatePerStepOrSample) {
  std::string bad;
  for (const char* f : {"noguchi_3_3_alpha3.yaml", "noguchi_3_4_4_carts.yaml", "noguchi_4_4_1.yaml", "noguchi_4_5_2_carts.yaml",
                        "noguchi_5_6_1_car.yaml"}) {
    auto count = [&](double horizon) {
      YAML::Node y = fel::config::loadYamlFile(src("config/experiments/") + f);
      y["simulation"].remove("events");
      y["simulation"].remove("metrics");
      y["simulation"]["record_history"] = false;
      y["simulation"]["integrator"] = "continuous";
      y["simulation"]["horizon"] = horizon;
      const fel::config::Experiment ex = fel::config::loadExperiment(y, "alloc");
      Simulation sim = ex.makeSimulation();
      unsigned long long steps = 0;
      const unsigned long long before = g_news.load();
      const fel::SimulationResult r = sim.run();
      const unsigned long long n = g_news.load() - before;
      steps = r.solver.steps;
      return std::make_pair(n, steps);
    };
    const auto a = count(2.0), b = count(4.0);
    std::printf("%-40s continuous: %llu allocations in 2 s (%llu solver steps), %llu in 4 s (%llu steps)\n", f,
                a.first, a.second, b.first, b.second);
    EXPECT_GT(b.second, a.second);
    if (b.first != a.first) bad += std::string(" ") + f;
  }
  EXPECT_TRUE(bad.empty()) << "these continuous runs allocate per step:" << bad;
}
