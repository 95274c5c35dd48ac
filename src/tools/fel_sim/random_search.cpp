// SPDX-License-Identifier: BSD-3-Clause
// fel_sim random-search: the random-plant search of Noguchi 2011 (Secs. 3.5, 4.6, 5.7) on a
// plant table (or freshly drawn plants), in parallel, with the thesis's setting as defaults.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/studies/random_search.hpp"
#include "subcommand.hpp"

#ifndef FEL_DATA_DIR
#define FEL_DATA_DIR "data/noguchi"
#endif

namespace fel {
namespace sim {
namespace {

struct SearchCli {
  config::SearchOptions o;
  std::string plants_file;
  int generate = 0;
  unsigned long long seed = 1;
  std::string write_plants;
  bool no_run = false;
  int jobs = 0;
  std::string out;
  std::string data_dir = FEL_DATA_DIR;
  int chapter = 0;  // 0 = detect from the plant table
  bool retuned = false;
  std::vector<int> only;
  std::string kfb;  // "num;den", e.g. "1 1 1;1 3 3"
  bool quiet = false;
};

std::string join(const std::vector<int>& v) {
  std::string s;
  for (int x : v) s += (s.empty() ? "" : ", ") + std::to_string(x);
  return s.empty() ? "none" : s;
}

Polynomial parsePoly(const std::string& s, const std::string& what) {
  std::istringstream in(s);
  std::vector<double> c;
  double x;
  while (in >> x) c.push_back(x);
  if (c.empty() || !in.eof()) throw config::ConfigError(what, "'" + s + "' is not a list of numbers");
  return Polynomial(c);
}

/// The thesis chapter whose plant table equals `plants` (0 if none).
int detectChapter(const std::vector<search::RandomPlant>& plants, const std::string& dir) {
  for (int ch : {3, 4, 5}) {
    const std::string f = dir + "/random_search_ch" + std::to_string(ch) + "_plants.csv";
    if (::access(f.c_str(), R_OK) != 0) continue;
    if (config::readPlantCsv(f) == plants) return ch;
  }
  return 0;
}

class ProgressBar {
 public:
  explicit ProgressBar(bool on) : on_(on), t0_(std::chrono::steady_clock::now()) {}
  void operator()(size_t done, size_t total) const {
    if (!on_) return;
    const int width = 30;
    const int fill = static_cast<int>(width * done / std::max<size_t>(1, total));
    const double el = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count();
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu plants, %.1f s", fill,
                 "##############################", width - fill, "", done, total, el);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point t0_;
};

int runSearchCli(SearchCli c) {
  if (c.plants_file.empty() == (c.generate <= 0))
    throw config::ConfigError("random-search", "give exactly one of --plants FILE.csv or --generate N --seed S");
  if (!c.kfb.empty()) {
    const auto semi = c.kfb.find(';');
    if (semi == std::string::npos) throw config::ConfigError("--kfb", "expected 'num;den' (descending coefficients)");
    c.o.K = TransferFunction(parsePoly(c.kfb.substr(0, semi), "--kfb"), parsePoly(c.kfb.substr(semi + 1), "--kfb"));
  }
  if (!c.o.ell.empty() && c.o.ell != "L" && c.o.ell != "monic" && c.o.ell != "default") {
    c.o.ell_poly = parsePoly(c.o.ell, "--ell");
    c.o.ell = "poly";
  }
  c.o.validate();

  std::vector<search::RandomPlant> plants;
  if (c.generate > 0) {
    unsigned long long draws = 0;
    plants = search::generatePlants(c.generate, c.seed, search::GenerationParams(), &draws);
    std::string file = c.write_plants;
    if (file.empty()) {
      // Outputs belong under out/: without --out the plants go to out/random_search_plants.csv.
      const std::string base = c.out.empty() ? "out/random_search" : c.out.substr(0, c.out.rfind(".csv"));
      file = base + "_plants.csv";
    }
    std::ostringstream seed;
    seed << c.seed;
    config::writeFileAtomic(
        file, config::plantCsv(plants, {"drawn by fel_sim random-search --generate " +
                                            std::to_string(c.generate) + " --seed " + seed.str() +
                                            " (" + std::to_string(draws) + " draws; coefficients "
                                            "uniform in [-100, 100), rounded to 4 decimals; kept when "
                                            "minimum phase and stable with K_fb = 0.5 + 0.5 s/(0.01 s + 1))"}));
    if (!c.quiet)
      std::printf("generated %d plants from seed %s in %llu draws -> %s\n", c.generate,
                  seed.str().c_str(), draws, file.c_str());
    if (c.no_run) return kExitOk;
  } else {
    plants = config::readPlantCsv(c.plants_file);
  }
  const int chapter = c.chapter > 0 ? c.chapter : detectChapter(plants, c.data_dir);

  // Jobs: every plant (or --only), or the re-tuned rows of the chapter.
  std::vector<config::SearchJob> jobs;
  const std::set<int> only(c.only.begin(), c.only.end());
  if (c.retuned) {
    if (chapter == 0)
      throw config::ConfigError("--retuned", "needs one of the thesis plant tables (or --chapter)");
    for (const auto& r : config::readRetuned(c.data_dir + "/retuned.csv")) {
      if (r.chapter != chapter || (!only.empty() && !only.count(r.number))) continue;
      if (r.number < 1 || r.number > static_cast<int>(plants.size()))
        throw config::ConfigError("retuned.csv", "plant No. " + std::to_string(r.number) + " is not in the table");
      config::SearchJob j{r.number, plants[static_cast<size_t>(r.number - 1)], c.o};
      if (!std::isnan(r.alpha)) j.options.alpha = r.alpha;
      if (r.has_K) j.options.K = TransferFunction(r.K_num, r.K_den);
      j.options.horizon = r.horizon;
      jobs.push_back(j);
    }
  } else {
    for (size_t i = 0; i < plants.size(); ++i) {
      const int no = static_cast<int>(i + 1);
      if (!only.empty() && !only.count(no)) continue;
      jobs.push_back({no, plants[i], c.o});
    }
  }
  if (jobs.empty()) throw config::ConfigError("--only", "selects no plant");

  const ProgressBar bar(!c.quiet && ::isatty(STDERR_FILENO));
  const auto t0 = std::chrono::steady_clock::now();
  const auto runs = config::runSearch(jobs, c.jobs, [&bar](size_t d, size_t n) { bar(d, n); });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (!c.out.empty()) config::writeFileAtomic(c.out, config::searchResultCsv(runs));

  if (c.quiet) return kExitOk;
  std::vector<int> failed, diverged;
  int ok = 0;
  double sim_seconds = 0.0;
  for (const auto& r : runs) {
    if (r.success) ++ok; else failed.push_back(r.number);
    if (r.metrics.diverged) diverged.push_back(r.number);
    sim_seconds += r.horizon;
  }
  std::printf("random-search %s (%s gain%s): %d/%zu succeeded in %.1f s wall (%.3f s/plant, "
              "%.2f us per simulated second)\n",
              c.o.method.c_str(), c.o.gainType().c_str(), c.retuned ? ", re-tuned" : "", ok,
              runs.size(), wall, wall / static_cast<double>(runs.size()),
              1e6 * wall / std::max(1.0, sim_seconds));
  std::printf("  failed: %s\n  diverged: %s\n", join(failed).c_str(), join(diverged).c_str());
  std::printf("  rule: %s\n", c.o.rule.describe().c_str());
  if (chapter > 0 && !c.retuned) {
    const auto printed = config::readPrintedResults(c.data_dir + "/printed_results.csv");
    const auto a = config::compareWithPrinted(runs, printed, chapter);
    std::printf("  thesis Ch. %d table: printed %d/%d succeeded, failed %s\n", chapter,
                a.printed_success, a.plants, join(a.printed_failed).c_str());
    std::printf("  success set %s the printed one; failure set ours {%s} vs printed {%s}\n",
                a.ours_failed == a.printed_failed ? "equals" : "differs from",
                join(a.ours_failed).c_str(), join(a.printed_failed).c_str());
    std::printf("  L2 ours/printed over the %d printed successes: median %.4f, within 5 %%: %d/%d "
                "(%.0f %%)\n",
                a.printed_success, a.median_ratio, a.within5, a.printed_success,
                100.0 * a.share_within5());
  }
  if (!c.out.empty()) std::printf("  wrote %s\n", c.out.c_str());
  return kExitOk;
}

const bool kRegistered = registerSubcommand("random-search", [](CLI::App& app) -> Runner {
  auto c = std::make_shared<SearchCli>();
  app.description(
      "Noguchi 2011 random-plant search (Secs. 3.5, 4.6, 5.7): run a plant table a2,a1,a0,b1,b0 in "
      "parallel; defaults are the thesis setting");
  app.add_option("--method,-m", c->o.method, "pit_fel (Ch. 3) | pit_fel_improved (Ch. 4) | vfel (Ch. 5) | fb_only")
      ->capture_default_str();
  app.add_option("--gain", c->o.gain, "fixed | variable | forgetting (default: fixed for pit_fel, variable otherwise)");
  app.add_option("--alpha", c->o.alpha, "fixed learning rate")->capture_default_str();
  app.add_option("--sigma", c->o.sigma, "variable gain Z(0) = sigma I")->capture_default_str();
  auto* pl = app.add_option("--plants,-p", c->plants_file, "plant table CSV (a2,a1,a0,b1,b0)");
  auto* gen = app.add_option("--generate", c->generate, "draw N plants by the thesis protocol instead");
  app.add_option("--seed", c->seed, "seed of --generate")->capture_default_str();
  pl->excludes(gen);
  app.add_option("--write-plants", c->write_plants, "where --generate writes its plant CSV (default: <out>_plants.csv, or out/random_search_plants.csv without --out)");
  app.add_flag("--no-run", c->no_run, "with --generate: only write the plants");
  app.add_option("--horizon,-T", c->o.horizon, "simulated time per plant [s]")->capture_default_str();
  app.add_option("--Ts", c->o.Ts, "control period [s]")->capture_default_str();
  app.add_option("--jobs,-j", c->jobs, "threads (default: all cores)");
  app.add_option("--out,-o", c->out, "result CSV: index,l2_norm,final_rms,max_abs_e,diverged,success,...");
  app.add_option("--only", c->only, "run only these plant numbers (1-based)")->delimiter(',');
  app.add_flag("--retuned", c->retuned,
               "run the thesis's re-tuned failures of this table (data/noguchi/retuned.csv: Table 5, "
               "Sec. 4.6 K_fb, Ch. 5 No. 8), 5000 s");
  app.add_option("--kfb", c->kfb, "feedback controller 'num;den' (descending), default '0.505 0.5;0.01 1'");
  app.add_option("--ell", c->o.ell, "error-model filter: L | monic | default | coefficients, e.g. '1 5' (default: L for "
                 "pit_fel_improved, monic for vfel)");
  app.add_option("--rho-bar", c->o.rho_bar, "VFEL: highest w derivative fed forward")->capture_default_str();
  app.add_option("--regressor-hold", c->o.regressor_hold,
                 "pit_fel_improved / vfel: y in the regressor held by zoh | foh (default zoh; the "
                 "laws' own default is foh)");
  app.add_option("--kfb-hold", c->o.kfb_hold, "K_fb discretization: foh (triangle hold) | zoh")
      ->capture_default_str();
  app.add_option("--resync-steps", c->o.resync_steps,
                 "variable gain: LDLT resync of Theta = B A^-1 every N steps (0: law default 1000; 1: every step)");
  app.add_option("--theta0", c->o.theta0, "Theta(0): zero | H1 (default: the law's, 0 for FEL, H = 1 for VFEL)");
  app.add_option("--divergence-bound", c->o.divergence_bound, "stop a run when |e|, |u| or |y| exceeds this")
      ->capture_default_str();
  app.add_option("--success-window", c->o.rule.window, "success rule window [s]")->capture_default_str();
  app.add_option("--success-rms", c->o.rule.rms_max, "success: RMS of e over the last window below this")
      ->capture_default_str();
  app.add_option("--success-ratio", c->o.rule.ratio,
                 "success: final RMS <= ratio x RMS over [T/2 - window, T/2]")->capture_default_str();
  app.add_option("--success-peak", c->o.rule.peak_max, "success: max |e| over [0, T] at most this ('inf': no bound)")
      ->capture_default_str();
  app.add_option("--success-floor", c->o.rule.floor, "success: no decrease needed below this RMS")
      ->capture_default_str();
  app.add_option("--chapter", c->chapter, "compare with this chapter's printed table (default: detect)");
  app.add_option("--data-dir", c->data_dir, "the thesis tables (data/noguchi)")->capture_default_str();
  app.add_flag("--quiet,-q", c->quiet, "print nothing");
  return [c] { return runSearchCli(*c); };
});

}  // namespace
}  // namespace sim
}  // namespace fel
