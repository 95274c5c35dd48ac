// SPDX-License-Identifier: BSD-3-Clause
// Benchmark of each learning law's step at the theses' sizes (Google Benchmark; not a test).
// Each case steps the engine on an experiment file of config/experiments/ with its law, and the
// baseline steps the same experiment with `compensator.law: fb_only` in the same run; the law's
// own cost per step is the difference. Counters: ns_per_step of the whole loop, and for the law
// cases law_ns (the difference to the FB-only baseline measured just before) and
// law_share_of_1ms (law_ns / 1 ms: the share of a 1 kHz period one law update takes).
//
// usage: bench_laws [--benchmark_filter=...] [--benchmark_min_time=0.5s] ...
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <cstdio>
#include <map>
#include <string>

#include "feedback_error_learning/config/experiment.hpp"

#ifndef FEL_SOURCE_DIR
#define FEL_SOURCE_DIR "."
#endif

namespace {

std::map<std::string, double>& fbOnlyNs() {  // experiment -> ns per step of its FB-only baseline
  static std::map<std::string, double> m;
  return m;
}

fel::Simulation make(const std::string& exp, bool fb_only) {
  YAML::Node root = YAML::LoadFile(std::string("config/experiments/") + exp + ".yaml");
  root["simulation"]["horizon"] = 1e5;  // 1e8 steps: never reached, the benchmark decides how many
  root["simulation"]["record_history"] = false;  // no per-step histories (nor metrics): memory stays flat
  root["simulation"].remove("metrics");
  if (fb_only) root["compensator"]["law"] = "fb_only";
  return fel::config::loadExperiment(root, exp).makeSimulation();
}

void step(benchmark::State& state, const std::string& exp, bool fb_only) {
  fel::Simulation sim = make(exp, fb_only);
  for (int i = 0; i < 2000; ++i) sim.stepOnce();  // past the start-up transients and allocations
  for (auto _ : state) {
    if (!sim.stepOnce()) state.SkipWithError("the experiment ended or diverged");
  }
  state.SetItemsProcessed(static_cast<int64_t>(state.iterations()));
}

struct Case {
  const char* name;  ///< what the theses call it
  const char* exp;   ///< experiment file
};

const Case kCases[] = {
    {"fel_gradient SISO, fixed alpha (Noguchi 3.3)", "noguchi_3_3_alpha3"},
    {"pit_fel_improved SISO, variable gain (Noguchi 4.4.1)", "noguchi_4_4_1"},
    {"pit_fel_improved carts MIMO, 28 parameters (Noguchi 4.5.2)", "noguchi_4_5_2_carts"},
    {"vfel SISO (Noguchi 5.5.1)", "noguchi_5_5_1"},
    {"vfel car (Noguchi 5.6.1)", "noguchi_5_6_1_car"},
    {"nn_online, 10 hidden (Morita 5.1)", "morita_5_1_online"},
    {"nn_integrated, N_eps = 20 (Morita 6.5)", "morita_6_5_verification_after"},
};

}  // namespace

int main(int argc, char** argv) {
  if (chdir(FEL_SOURCE_DIR) != 0) std::perror("chdir " FEL_SOURCE_DIR);
  for (const Case& c : kCases) {
    const std::string exp = c.exp;
    benchmark::RegisterBenchmark((std::string("fb_only baseline: ") + exp).c_str(),
                                 [exp](benchmark::State& s) { step(s, exp, true); });
    benchmark::RegisterBenchmark((std::string(c.name) + ": " + exp).c_str(),
                                 [exp](benchmark::State& s) { step(s, exp, false); });
  }
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  // A reporter that adds law_ns and the 1-ms share to each law row from the baseline row before it.
  class Reporter : public benchmark::ConsoleReporter {
   public:
    void ReportRuns(const std::vector<Run>& runs) override {
      std::vector<Run> out = runs;
      for (Run& r : out) {
        if (r.run_type != Run::RT_Iteration || r.iterations == 0) continue;
        const double ns = r.GetAdjustedRealTime();  // in the run's time unit (ns by default)
        const std::string name = r.benchmark_name();
        const auto colon = name.rfind(": ");
        const std::string exp = name.substr(colon + 2);
        if (name.rfind("fb_only baseline", 0) == 0) {
          fbOnlyNs()[exp] = ns;
        } else if (fbOnlyNs().count(exp)) {
          const double law = ns - fbOnlyNs()[exp];
          r.counters["law_ns"] = benchmark::Counter(law);
          r.counters["law_share_of_1ms_pct"] = benchmark::Counter(100.0 * law * 1e-9 / 1e-3);
          r.counters["x_fb_only"] = benchmark::Counter(ns / fbOnlyNs()[exp]);
        }
      }
      ConsoleReporter::ReportRuns(out);
    }
  } reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  benchmark::Shutdown();
  return 0;
}
