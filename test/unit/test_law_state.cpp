// SPDX-License-Identifier: BSD-3-Clause
// Checkpointed law state (issue #11 item 3, a restarted compensator resumes learning): the
// compensator's dynamic state (prefilter, the active law's filters, gain matrices and
// counters) goes into a version 3 checkpoint file with the learned parameters; a fresh
// compensator of the same configuration loaded from that file, put in place of the running one
// after N steps, gives the next M steps bit for bit as the uninterrupted run. Each test prints
// its figures.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/core/laws/linear/pit_fel_improved.hpp"

using namespace fel;
namespace fs = std::filesystem;

namespace {

std::string src(const std::string& rel) { return std::string(FEL_SOURCE_DIR) + "/" + rel; }

fs::path scratch(const std::string& name) {
  const char* t = std::getenv("FEL_TEST_TMP");
  fs::path d = fs::path(t ? t : fs::temp_directory_path().string()) / ("unit_law_state_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

bool same(const StepSignals& a, const StepSignals& b) {
  return a.y == b.y && a.u == b.u && a.u_ff == b.u_ff && a.u_fb == b.u_fb && a.fb_reference == b.fb_reference &&
         a.w == b.w;
}

/// The active law's parameters and the compensator's state written to a checkpoint file, read
/// back into a fresh compensator of the experiment `y`.
Compensator restoredFromFile(const YAML::Node& y, const Compensator& running, const fs::path& file) {
  const StateBlocks st = running.state();
  config::saveParameters(file.string(), running.activeId(), running.active().parameters(), &st,
                         static_cast<long long>(running.steps()));
  std::string law;
  StateBlocks loaded;
  long long step = -1;
  const auto blocks = config::loadParameters(file.string(), &law, &loaded, &step);
  EXPECT_EQ(step, static_cast<long long>(running.steps()));
  Compensator fresh = config::loadExperiment(y, "fresh").compensator;
  fresh.activate(law);
  fresh.law(law).setParameters(blocks);
  fresh.setState(loaded);
  return fresh;
}

struct Chdir {  // experiment files name data files relative to the package
  fs::path old = fs::current_path();
  Chdir() { fs::current_path(FEL_SOURCE_DIR); }
  ~Chdir() { fs::current_path(old); }
};

}  // namespace

TEST(LawState, ACheckpointedCompensatorGoesOnBitForBitInEveryShippedExperiment) {
  Chdir cwd;
  const fs::path d = scratch("shipped");
  const unsigned long long N = 1500, M = 1000;
  int checked = 0, skipped = 0;
  for (const auto& e : fs::directory_iterator(src("config/experiments"))) {
    if (e.path().extension() != ".yaml") continue;
    YAML::Node y = config::loadYamlFile(e.path().string());
    const config::Experiment ex0 = config::loadExperiment(y, "probe");
    const double T = static_cast<double>(N + M) * ex0.sim.Ts;
    y["simulation"]["horizon"] = T;
    y["simulation"].remove("metrics");
    const config::Experiment ex = config::loadExperiment(y, "a");
    if (ex.sim.integrator == SimulationParams::Integrator::kContinuous) {  // the law's state lives in the ODE
      std::printf("%-34s skipped: continuous-time integrator\n", e.path().stem().c_str());
      ++skipped;
      continue;
    }
    Simulation a = ex.makeSimulation(), b = config::loadExperiment(y, "b").makeSimulation();
    for (unsigned long long k = 0; k < N; ++k) {
      ASSERT_TRUE(a.stepOnce());
      ASSERT_TRUE(b.stepOnce());
    }
    const auto* improved = dynamic_cast<const PitFelImprovedLaw*>(&b.compensator().active());
    if (improved && improved->hasBlockB()) {  // its Block B simulates a closed loop of its own
      std::printf("%-34s skipped: law %s with Block B (its plant and controller are not in the state)\n",
                  e.path().stem().c_str(), b.compensator().activeId().c_str());
      ++skipped;
      continue;
    }
    const std::string law = b.compensator().activeId();
    const size_t blocks = b.compensator().state().size();
    b.compensator() = restoredFromFile(y, b.compensator(), d / (e.path().stem().string() + ".json"));
    unsigned long long equal = 0, first_diff = 0;
    bool differ = false;
    for (unsigned long long k = 0; k < M; ++k) {
      const bool ra = a.stepOnce(), rb = b.stepOnce();
      ASSERT_EQ(ra, rb);
      if (!ra) break;
      if (same(a.last(), b.last())) {
        ++equal;
      } else if (!differ) {
        differ = true;
        first_diff = a.last().k;
      }
    }
    std::printf("%-34s law %-18s %2zu state blocks: steps %llu..%llu after the restore: %llu of %llu bit-identical%s\n",
                e.path().stem().c_str(), law.c_str(), blocks, N, N + M - 1, equal, M,
                differ ? (" (first difference at step " + std::to_string(first_diff) + ")").c_str() : "");
    EXPECT_EQ(equal, M) << e.path().stem() << " law " << law;
    ++checked;
  }
  std::printf("%d experiments checked, %d skipped\n", checked, skipped);
  EXPECT_GT(checked, 20);
}

TEST(LawState, WithoutTheStateARestoredCompensatorDiffers) {
  // The check above can fail: Theta alone (a version 2 checkpoint) restarts the filters from
  // rest and the next steps differ (Noguchi Sec. 3.3, PIT-FEL alpha = 3).
  Chdir cwd;
  YAML::Node y = config::loadYamlFile(src("config/experiments/noguchi_3_3_alpha3.yaml"));
  y["simulation"]["horizon"] = 2.5;
  y["simulation"].remove("metrics");
  Simulation a = config::loadExperiment(y, "a").makeSimulation(), b = config::loadExperiment(y, "b").makeSimulation();
  for (int k = 0; k < 1500; ++k) {
    a.stepOnce();
    b.stepOnce();
  }
  Compensator fresh = config::loadExperiment(y, "fresh").compensator;
  fresh.law(b.compensator().activeId()).setParameters(b.compensator().active().parameters());
  b.compensator() = std::move(fresh);
  double worst_w = 0.0;
  for (int k = 0; k < 1000; ++k) {
    a.stepOnce();
    b.stepOnce();
    worst_w = std::max(worst_w, (a.last().w - b.last().w).cwiseAbs().maxCoeff());
  }
  std::printf("Theta alone: max |w - w uninterrupted| over the next 1000 steps = %.3g\n", worst_w);
  EXPECT_GT(worst_w, 0.0);
}

TEST(LawState, AWrongStateIsRefusedNamingTheBlockAndChangesNothing) {
  Chdir cwd;
  YAML::Node y = config::loadYamlFile(src("config/experiments/noguchi_3_3_alpha3.yaml"));
  y["simulation"]["horizon"] = 0.5;
  y["simulation"].remove("metrics");
  Simulation a = config::loadExperiment(y, "a").makeSimulation();
  for (int k = 0; k < 300; ++k) a.stepOnce();
  const StateBlocks good = a.compensator().state();
  Compensator c = config::loadExperiment(y, "c").compensator;
  const StateBlocks before = c.state();
  auto refusal = [&c](const StateBlocks& s) {
    try {
      c.setState(s);
    } catch (const std::exception& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  StateBlocks wrong_size = good, unknown = good, missing = good, nan = good;
  wrong_size["law.v1"] = Mat::Zero(1, 1);
  unknown["law.hidden"] = Mat::Zero(1, 1);
  missing.erase("prefilter.xi_w");
  nan["law.last_eps"](0, 0) = std::nan("");
  const std::vector<std::pair<StateBlocks, std::string>> cases = {
      {wrong_size, "state block 'v1' must be"}, {unknown, "unknown state block 'hidden'"},
      {missing, "state block 'prefilter.xi_w' is missing"}, {nan, "state block 'last_eps' is not finite"}};
  for (const auto& cs : cases) {
    const std::string msg = refusal(cs.first);
    std::printf("refused: %s\n", msg.c_str());
    EXPECT_NE(msg.find(cs.second), std::string::npos) << msg;
    const StateBlocks now = c.state();
    ASSERT_EQ(now.size(), before.size());
    for (const auto& kv : before) EXPECT_EQ(now.at(kv.first), kv.second) << kv.first << " changed by a refused state";
  }
  EXPECT_EQ(refusal(good), "");
}
