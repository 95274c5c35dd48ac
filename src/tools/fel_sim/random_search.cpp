// SPDX-License-Identifier: BSD-3-Clause
// fel_sim random-search: the random-plant search of Noguchi 2011 (Secs. 3.5, 4.6, 5.7) on a
// plant table (or freshly drawn plants), for one or several methods on the same plants, in
// parallel, with the thesis's setting as defaults; whole or as one shard (study.hpp).
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <cstdio>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/studies/random_search.hpp"
#include "feedback_error_learning/config/studies/search_report.hpp"
#include "feedback_error_learning/config/studies/search_results.hpp"
#include "feedback_error_learning/core/size_limits.hpp"
#include "feedback_error_learning/core/studies/shards.hpp"
#include "study.hpp"

#ifndef FEL_DATA_DIR
#define FEL_DATA_DIR "data/noguchi"
#endif
#ifndef FEL_INSTALL_DATA_DIR
#define FEL_INSTALL_DATA_DIR FEL_DATA_DIR
#endif

namespace fel {
namespace sim {
namespace {

struct SearchCli {
  config::SearchOptions o;
  std::vector<std::string> methods{"pit_fel"};
  std::string plants_file;
  int generate = 0;
  unsigned long long seed = 1;
  std::string write_plants;
  bool no_run = false;
  // The source tree's tables, or the installed copy (share/) once the source tree is gone.
  std::string data_dir = std::filesystem::is_directory(FEL_DATA_DIR) ? FEL_DATA_DIR : FEL_INSTALL_DATA_DIR;
  int chapter = 0;  // 0 = detect from the plant table
  bool retuned = false;
  std::vector<int> only;
  std::string kfb;  // "num;den", e.g. "1 1 1;1 3 3"
};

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
    std::fprintf(stderr, "\r[%.*s%*s] %zu/%zu runs, %.1f s", fill, "##############################",
                 width - fill, "", done, total, el);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  bool on_;
  std::chrono::steady_clock::time_point t0_;
};

std::string stripCsv(const std::string& out) {
  return out.size() > 4 && out.compare(out.size() - 4, 4, ".csv") == 0 ? out.substr(0, out.size() - 4) : out;
}

/// The search as a study: its units are the plants (the rows of --only or --retuned), each run
/// with every method; rows are method-major (all plants of the first method, then the next).
class SearchStudy : public Study {
 public:
  SearchStudy(SearchCli c, const StudyCli& s) : c_(std::move(c)), s_(s) {
    if (c_.plants_file.empty() == (c_.generate <= 0))
      throw config::ConfigError("random-search", "give exactly one of --plants FILE.csv or --generate N --seed S");
    if (c_.generate > limits::kMaxRandomPlants)
      throw config::ConfigError("--generate", std::to_string(c_.generate) + " plants, above the bound of " +
                                                  std::to_string(limits::kMaxRandomPlants));
    if (!c_.kfb.empty()) {
      const auto semi = c_.kfb.find(';');
      if (semi == std::string::npos) throw config::ConfigError("--kfb", "expected 'num;den' (descending coefficients)");
      c_.o.K = TransferFunction(parsePoly(c_.kfb.substr(0, semi), "--kfb"), parsePoly(c_.kfb.substr(semi + 1), "--kfb"));
    }
    if (!c_.o.ell.empty() && c_.o.ell != "L" && c_.o.ell != "monic" && c_.o.ell != "default") {
      c_.o.ell_poly = parsePoly(c_.o.ell, "--ell");
      c_.o.ell = "poly";
    }
    if (c_.methods.empty()) throw config::ConfigError("--method", "give at least one method");
    for (size_t i = 0; i < c_.methods.size(); ++i)
      for (size_t j = 0; j < i; ++j)
        if (c_.methods[i] == c_.methods[j]) throw config::ConfigError("--method", c_.methods[i] + " is given twice");
    for (const auto& m : c_.methods) {
      config::SearchOptions o = c_.o;
      o.method = m;
      o.validate();
      gains_.push_back(o.gainType());
    }
    if (c_.generate > 0) {
      plants_ = search::generatePlants(c_.generate, c_.seed, search::GenerationParams(), &draws_);
      std::ostringstream seed;
      seed << c_.seed;
      seed_ = seed.str();
    } else {
      plants_ = config::readPlantCsv(c_.plants_file);
    }
    chapter_ = c_.chapter > 0 ? c_.chapter : detectChapter(plants_, c_.data_dir);
    buildJobs();
    if (chapter_ > 0 && !c_.retuned) printed_ = config::readPrintedResults(c_.data_dir + "/printed_results.csv");
  }

  size_t units() const override { return jobs_.size(); }

  std::string configuration() const override {
    std::string text = "rule " + c_.o.rule.describe() + "\n";
    for (const auto& m : c_.methods)
      for (const auto& j : jobs_) {
        YAML::Emitter e;
        e.SetDoublePrecision(17);
        e << config::searchExperimentYaml(j.plant, withMethod(j.options, m));
        text += "--- " + m + " No. " + std::to_string(j.number) + "\n" + e.c_str() + "\n";
      }
    return text;
  }

  bool begin(bool sharded) override {
    if (c_.generate <= 0) return true;
    std::string file = c_.write_plants;
    if (file.empty() && sharded) return !c_.no_run;  // the merge writes them
    if (file.empty()) file = plantsFile(s_.out);
    config::writeFileAtomic(file, plantsCsv());
    if (!s_.quiet)
      std::printf("generated %d plants from seed %s in %llu draws -> %s\n", c_.generate, seed_.c_str(), draws_,
                  file.c_str());
    return !c_.no_run;
  }

  std::string run(const std::vector<size_t>& units, int threads, bool progress) const override {
    std::vector<config::SearchJob> jobs;
    for (const auto& m : c_.methods)
      for (size_t u : units) {
        config::SearchJob j = jobs_[u];
        j.options = withMethod(j.options, m);
        jobs.push_back(j);
      }
    const ProgressBar bar(progress);
    return config::searchResultCsv(config::runSearch(jobs, threads, [&bar](size_t d, size_t n) { bar(d, n); }));
  }

  std::string assemble(const std::vector<config::ShardPart>& parts) const override {
    std::map<std::pair<std::string, int>, std::string> rows;
    for (const auto& p : parts) {
      const auto t = config::readSearchResultCsv(p.csv, p.csv_path);
      std::set<std::pair<std::string, int>> expected;
      for (const auto& m : c_.methods)
        for (size_t u : study::shardUnits(units(), p.manifest.shard)) expected.insert({m, jobs_[u].number});
      for (size_t i = 0; i < t.runs.size(); ++i) {
        const std::pair<std::string, int> key{t.runs[i].method, t.runs[i].number};
        const std::string what = "the row of plant No. " + std::to_string(key.second) + " (" + key.first + ")";
        if (!expected.count(key))
          throw config::ConfigError(p.csv_path, what + " does not belong to shard " +
                                                    std::to_string(p.manifest.shard.index) + "/" +
                                                    std::to_string(p.manifest.shard.count));
        if (!rows.emplace(key, t.lines[i]).second) throw config::ConfigError(p.csv_path, what + " appears twice");
      }
      for (const auto& key : expected)
        if (!rows.count(key))
          throw config::ConfigError(p.csv_path, "no row of plant No. " + std::to_string(key.second) + " (" +
                                                    key.first + ")");
    }
    std::string csv = config::searchResultHeader() + "\n";
    for (const auto& m : c_.methods)
      for (const auto& j : jobs_) csv += rows.at({m, j.number}) + "\n";
    return csv;
  }

  std::string finish(const std::string& csv, const std::string& out, bool merged) const override {
    const auto table = config::readSearchResultCsv(csv, out.empty() ? "results" : out);
    if (!out.empty()) config::writeFileAtomic(out, csv);
    if (!out.empty() && merged && c_.generate > 0) config::writeFileAtomic(plantsFile(out), plantsCsv());
    config::SearchReportContext rc;
    rc.plants = c_.generate > 0 ? "drawn by --generate " + std::to_string(c_.generate) + " --seed " + seed_
                                : c_.plants_file + (c_.retuned ? ", re-tuned rows" : "");
    rc.gains = gains_;
    rc.retuned = c_.retuned;
    rc.rule = c_.o.rule.describe();
    rc.chapter = chapter_;
    rc.printed = printed_;
    std::string report = config::searchReport(table.runs, rc);
    if (!out.empty()) {
      const std::string file = stripCsv(out) + "_report.txt";
      config::writeFileAtomic(file, report);
      report += "\nwrote " + out + " and " + file + "\n";
    }
    return report;
  }

  std::string timing(const std::string& csv, double wall, int threads) const override {
    const auto table = config::readSearchResultCsv(csv, "results");
    double sim_seconds = 0.0;
    for (const auto& r : table.runs) sim_seconds += r.horizon;
    const size_t n = std::max<size_t>(1, table.runs.size());
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "random-search: %zu runs (%zu method%s x %zu plants) in %.1f s wall on %d threads "
                  "(%.3f s/run, %.2f us per simulated second)",
                  table.runs.size(), c_.methods.size(), c_.methods.size() == 1 ? "" : "s", jobs_.size(), wall,
                  threads, wall / static_cast<double>(n), 1e6 * wall / std::max(1.0, sim_seconds));
    return buf;
  }

 private:
  static config::SearchOptions withMethod(config::SearchOptions o, const std::string& m) {
    o.method = m;
    return o;
  }

  std::string plantsFile(const std::string& out) const {
    // Outputs belong under out/: without --out the plants go to out/random_search_plants.csv.
    return (out.empty() ? std::string("out/random_search") : stripCsv(out)) + "_plants.csv";
  }

  std::string plantsCsv() const {
    return config::plantCsv(plants_, {"drawn by fel_sim random-search --generate " + std::to_string(c_.generate) +
                                      " --seed " + seed_ + " (" + std::to_string(draws_) +
                                      " draws; coefficients uniform in [-100, 100), rounded to 4 decimals; "
                                      "kept when minimum phase and stable with K_fb = 0.5 + 0.5 s/(0.01 s + 1))"});
  }

  /// The units: every plant (or --only), or the re-tuned rows of the chapter.
  void buildJobs() {
    const std::set<int> only(c_.only.begin(), c_.only.end());
    if (c_.retuned) {
      if (chapter_ == 0) throw config::ConfigError("--retuned", "needs one of the thesis plant tables (or --chapter)");
      for (const auto& r : config::readRetuned(c_.data_dir + "/retuned.csv")) {
        if (r.chapter != chapter_ || (!only.empty() && !only.count(r.number))) continue;
        if (r.number < 1 || r.number > static_cast<int>(plants_.size()))
          throw config::ConfigError("retuned.csv", "plant No. " + std::to_string(r.number) + " is not in the table");
        config::SearchJob j{r.number, plants_[static_cast<size_t>(r.number - 1)], c_.o};
        if (!std::isnan(r.alpha)) j.options.alpha = r.alpha;
        if (r.has_K) j.options.K = TransferFunction(r.K_num, r.K_den);
        j.options.horizon = r.horizon;
        jobs_.push_back(j);
      }
    } else {
      for (size_t i = 0; i < plants_.size(); ++i) {
        const int no = static_cast<int>(i + 1);
        if (!only.empty() && !only.count(no)) continue;
        jobs_.push_back({no, plants_[i], c_.o});
      }
    }
    if (jobs_.empty()) throw config::ConfigError("--only", "selects no plant");
  }

  SearchCli c_;
  const StudyCli& s_;
  std::vector<std::string> gains_;
  std::vector<search::RandomPlant> plants_;
  unsigned long long draws_ = 0;
  std::string seed_;
  int chapter_ = 0;
  std::vector<config::SearchJob> jobs_;
  std::vector<config::PrintedResult> printed_;
};

const bool kRegistered = registerStudy("random-search", [](CLI::App& app, StudyCli& s) -> StudyFactory {
  auto c = std::make_shared<SearchCli>();
  app.description(
      "Noguchi 2011 random-plant search (Secs. 3.5, 4.6, 5.7): run a plant table a2,a1,a0,b1,b0 in "
      "parallel; defaults are the thesis setting");
  app.add_option("--method,-m", c->methods,
                 "pit_fel (Ch. 3) | pit_fel_improved (Ch. 4) | vfel (Ch. 5) | fb_only; several, comma-separated, "
                 "run on the same plants")
      ->delimiter(',')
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
  app.add_option("--jobs,-j", s.jobs, "threads (default: all cores)");
  app.add_option("--out,-o", s.out, "result CSV: index,l2_norm,final_rms,max_abs_e,diverged,success,...; the report goes "
                 "to <out without .csv>_report.txt (with --shard: the shard's directory)");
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
  app.add_option("--integrator", c->o.integrator, "sampled (at --Ts, as on ROS) | continuous (the thesis's "
                 "continuous-time loop, an adaptive solver sampled on the Ts grid)")->capture_default_str();
  app.add_option("--rel-tol", c->o.rel_tol, "continuous: the solver's relative tolerance (default 1e-8)");
  app.add_option("--abs-tol", c->o.abs_tol, "continuous: the solver's absolute tolerance (default 1e-10)");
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
  app.add_flag("--quiet,-q", s.quiet, "print nothing");
  return [c, &s] { return std::unique_ptr<Study>(new SearchStudy(*c, s)); };
}, {"--write-plants"});

}  // namespace
}  // namespace sim
}  // namespace fel
