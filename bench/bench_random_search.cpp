// SPDX-License-Identifier: BSD-3-Clause
// Benchmark of the random-plant searches of Noguchi 2011 (Secs. 3.5, 4.6, 5.7), not a test:
// the three searches (50 plants x 1000 s each at Ts = 1 ms by default) through the same
// parallel runner as `fel_sim random-search`, with wall time, time per plant and per simulated
// second, each as a ratio against baselines measured in the same run: the FB-only search of
// the same plants and length (same engine, same threads, no learning law), and for the
// variable-gain laws (Ch. 4, 5) the same law with resync_steps = 1, i.e. Theta = B A^-1 by an
// LDLT solve every step (the implementation before the rank-one update).
//
// usage: bench_random_search [plants_per_table=50] [horizon_s=1000] [jobs=0 (all cores)]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/studies/random_search.hpp"

#ifndef FEL_SOURCE_DIR
#define FEL_SOURCE_DIR "."
#endif

namespace {

struct Timing {
  double wall = 0.0;
  int plants = 0;
  double sim_seconds = 0.0;
  int successes = 0;
};

Timing timeSearch(const std::vector<fel::search::RandomPlant>& plants,
                  const fel::config::SearchOptions& o, int jobs) {
  std::vector<fel::config::SearchJob> js;
  for (size_t i = 0; i < plants.size(); ++i) js.push_back({static_cast<int>(i + 1), plants[i], o});
  const auto t0 = std::chrono::steady_clock::now();
  const auto runs = fel::config::runSearch(js, jobs);
  Timing t;
  t.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  t.plants = static_cast<int>(plants.size());
  t.sim_seconds = o.horizon * static_cast<double>(plants.size());
  for (const auto& r : runs) t.successes += r.success;
  return t;
}

void print(const char* name, const Timing& t, const Timing& base) {
  std::printf("%-22s %8.2f s wall  %7.3f s/plant  %7.1f us/sim-s  %6.1fx baseline  (%d/%d ok)\n",
              name, t.wall, t.wall / t.plants, 1e6 * t.wall / t.sim_seconds, t.wall / base.wall,
              t.successes, t.plants);
}

}  // namespace

int main(int argc, char** argv) {
  const int n = argc > 1 ? std::atoi(argv[1]) : 50;
  const double horizon = argc > 2 ? std::atof(argv[2]) : 1000.0;
  const int jobs = argc > 3 ? std::atoi(argv[3]) : 0;
  const std::string data = std::string(FEL_SOURCE_DIR) + "/data/noguchi";
  const auto ids = fel::config::lawIds();
  auto has = [&](const char* id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); };

  std::printf("random search benchmark: %d plants per table x %.0f s at Ts = 1 ms, jobs %d (0 = all cores)\n",
              n, horizon, jobs);
  double total = 0.0, total_base = 0.0;
  for (int ch : {3, 4, 5}) {
    auto plants = fel::config::readPlantCsv(data + "/random_search_ch" + std::to_string(ch) + "_plants.csv");
    plants.resize(static_cast<size_t>(std::min<int>(n, static_cast<int>(plants.size()))));
    fel::config::SearchOptions o;
    o.horizon = horizon;
    o.method = "fb_only";
    const Timing base = timeSearch(plants, o, jobs);
    char label[64];
    std::snprintf(label, sizeof label, "Ch. %d fb_only (base)", ch);
    print(label, base, base);
    o.method = ch == 3 ? "pit_fel" : ch == 4 ? "pit_fel_improved" : "vfel";
    if (!has(o.method.c_str())) {
      std::printf("%-22s (law not registered in this build)\n", o.method.c_str());
      continue;
    }
    // The variable-gain laws (Ch. 4, 5) also against the LDLT solve of every step.
    Timing solve;
    if (ch != 3) {
      fel::config::SearchOptions os = o;
      os.resync_steps = 1;
      solve = timeSearch(plants, os, jobs);
      std::snprintf(label, sizeof label, "Ch. %d solve/step", ch);
      print(label, solve, base);
    }
    const Timing t = timeSearch(plants, o, jobs);
    std::snprintf(label, sizeof label, "Ch. %d %s", ch, o.method.c_str());
    print(label, t, base);
    if (solve.plants > 0)
      std::printf("%-22s %.2fx faster than the solve of every step\n", "", solve.wall / t.wall);
    total += t.wall;
    total_base += base.wall;
  }
  if (total > 0.0)
    std::printf("all three searches: %.1f s wall (%.1fx the FB-only baseline of %.1f s)\n", total,
                total / total_base, total_base);
  return 0;
}
