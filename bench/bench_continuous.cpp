// SPDX-License-Identifier: BSD-3-Clause
// Benchmark of simulation.integrator: continuous, not a test: 1000-s random-search runs of
// Noguchi 2011 (Secs. 3.5, 4.6, 5.7) in continuous time against the same runs sampled at
// Ts = 1 ms (the baseline, measured in the same run: same plants, law, threads and runner as
// `fel_sim random-search`). Per chapter it prints the wall time of both searches and their
// ratio, the per-run cost (s per 1000-s run: median and worst, with the plant), the per-run
// ratios continuous / sampled (median and worst), and the solver's work (steps, evaluations,
// how many runs the stiff stepper took).
//
// usage: bench_continuous [plants_per_table=50] [horizon_s=1000] [jobs=0 (all cores)] [chapters=345]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/studies/random_search.hpp"

#ifndef FEL_SOURCE_DIR
#define FEL_SOURCE_DIR "."
#endif

namespace {

struct Search {
  double wall = 0.0;
  std::vector<fel::config::SearchRun> runs;
  int successes = 0;
};

Search timeSearch(const std::vector<fel::search::RandomPlant>& plants, const fel::config::SearchOptions& o,
                  int jobs) {
  std::vector<fel::config::SearchJob> js;
  for (size_t i = 0; i < plants.size(); ++i) js.push_back({static_cast<int>(i + 1), plants[i], o});
  const auto t0 = std::chrono::steady_clock::now();
  Search s;
  s.runs = fel::config::runSearch(js, jobs);
  s.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (const auto& r : s.runs) s.successes += r.success;
  return s;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 50;
  const double horizon = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const int jobs = argc > 3 ? std::atoi(argv[3]) : 0;
  const std::string chapters = argc > 4 ? argv[4] : "345";
  const std::string data = std::string(FEL_SOURCE_DIR) + "/data/noguchi";
  std::printf("continuous-time benchmark: %d plants per table x %.0f s, continuous vs sampled at Ts = 1 ms "
              "(the baseline), jobs %d (0 = all cores)\n", n, horizon, jobs);
  double total_c = 0.0, total_s = 0.0;
  std::vector<double> all_ratios;
  for (char chc : chapters) {
    const int ch = chc - '0';
    if (ch < 3 || ch > 5) continue;
    auto plants = fel::config::readPlantCsv(data + "/random_search_ch" + std::to_string(ch) + "_plants.csv");
    plants.resize(static_cast<size_t>(std::min<int>(n, static_cast<int>(plants.size()))));
    fel::config::SearchOptions o;
    o.horizon = horizon;
    o.method = ch == 3 ? "pit_fel" : ch == 4 ? "pit_fel_improved" : "vfel";
    const Search sampled = timeSearch(plants, o, jobs);
    o.integrator = "continuous";
    const Search cont = timeSearch(plants, o, jobs);
    std::vector<double> per_run, ratios;
    double worst = 0.0, worst_ratio = 0.0;
    int worst_no = 0, worst_ratio_no = 0, stiff = 0;
    unsigned long long steps = 0, evals = 0;
    for (size_t i = 0; i < cont.runs.size(); ++i) {
      const auto& c = cont.runs[i];
      const auto& s = sampled.runs[i];
      per_run.push_back(c.wall);
      if (c.wall > worst) worst = c.wall, worst_no = c.number;
      // A run that stops early (divergence) is not a 1000-s run: it is left out of the ratios.
      if (!c.metrics.diverged && !s.metrics.diverged && s.wall > 0.0) {
        ratios.push_back(c.wall / s.wall);
        all_ratios.push_back(c.wall / s.wall);
        if (c.wall / s.wall > worst_ratio) worst_ratio = c.wall / s.wall, worst_ratio_no = c.number;
      }
      stiff += c.solver.stepper == "rosenbrock4";
      steps += c.solver.steps;
      evals += c.solver.rhs_evaluations;
    }
    std::printf("Ch. %d %-17s sampled %7.2f s wall (%d/%zu ok), continuous %7.2f s wall (%d/%zu ok): %.2fx\n", ch,
                o.method.c_str(), sampled.wall, sampled.successes, sampled.runs.size(), cont.wall,
                cont.successes, cont.runs.size(), cont.wall / sampled.wall);
    std::printf("      continuous per run: median %.3f s, worst %.3f s (No. %d); per-run ratio continuous/sampled "
                "over the %zu runs that reach the horizon in both: median %.2fx, worst %.2fx (No. %d)\n",
                median(per_run), worst, worst_no, ratios.size(), median(ratios), worst_ratio, worst_ratio_no);
    std::printf("      solver: %.0f steps and %.0f evaluations per run on average, rosenbrock4 in %d runs\n",
                static_cast<double>(steps) / cont.runs.size(), static_cast<double>(evals) / cont.runs.size(), stiff);
    total_c += cont.wall;
    total_s += sampled.wall;
  }
  if (total_s > 0.0)
    std::printf("all: continuous %.1f s wall, sampled %.1f s wall: %.2fx; per-run ratio median %.2fx\n", total_c,
                total_s, total_c / total_s, median(all_ratios));
  return 0;
}
