// SPDX-License-Identifier: BSD-3-Clause
/// @file random_search.hpp
/// The random-plant search of Noguchi 2011 (Secs. 3.5, 4.6, 5.7) as files and runs: plant CSV
/// (`a2,a1,a0,b1,b0`), the printed results and the re-tuned runs (data/noguchi/), the YAML
/// of one search experiment (built from a template and parsed by loadExperiment, so the same
/// validation applies as for every experiment file), and a parallel runner.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "feedback_error_learning/core/studies/plant_features.hpp"
#include "feedback_error_learning/core/sim/continuous_solver.hpp"
#include "feedback_error_learning/core/studies/random_search.hpp"

namespace fel {
namespace config {

/// Reads a plant table: lines starting with '#' and blank lines are skipped, the first other
/// line must be the header `a2,a1,a0,b1,b0`, then one plant per line (row i = plant No. i).
/// @throws ConfigError naming file, line and field on a bad header, field count or number.
std::vector<search::RandomPlant> readPlantCsv(const std::string& file);
/// The same format; `comment` lines are written first, each prefixed with "# ". Numbers are
/// written with 17 significant digits unless they have at most 4 decimals (then %.4f), so a
/// written table reads back bit-identical.
std::string plantCsv(const std::vector<search::RandomPlant>& plants,
                     const std::vector<std::string>& comment = {});

/// One printed result row (data/noguchi/printed_results.csv).
struct PrintedResult {
  int chapter = 0;
  int number = 0;
  double l2 = 0.0;      ///< printed ||e||_{L2,[0,1000]}
  bool failed = false;  ///< the thesis's mark
};
/// @throws ConfigError on a bad file.
std::vector<PrintedResult> readPrintedResults(const std::string& file);

/// One re-tuned run (data/noguchi/retuned.csv); NaN alpha / empty K keep the search setting.
struct RetunedRun {
  int chapter = 0;
  int number = 0;
  double alpha = std::numeric_limits<double>::quiet_NaN();
  bool has_K = false;
  Polynomial K_num{std::vector<double>{1.0}}, K_den{std::vector<double>{1.0}};
  double horizon = 5000.0;
};
std::vector<RetunedRun> readRetuned(const std::string& file);

/// The setting of one search run. Defaults are the thesis's (Noguchi Secs. 3.5, 4.6, 5.7) where
/// it gives them and our documented choices where it is silent
/// (doc/reproduction/random_search.md, 'Choices where the thesis is silent').
struct SearchOptions {
  /// Law id: pit_fel (Ch. 3), pit_fel_improved (Ch. 4), vfel (Ch. 5), or fb_only (baseline).
  std::string method = "pit_fel";
  /// fixed | variable | forgetting; empty = the thesis's: fixed for pit_fel, variable otherwise.
  std::string gain;
  double alpha = 100.0;   ///< fixed learning rate (thesis: 100 in Ch. 3)
  double sigma = 1e4;     ///< variable gain Z(0) = sigma I (thesis: 1e4 in Ch. 4/5)
  double Ts = 1e-3;       ///< [s]
  double horizon = 1000.0;  ///< [s]
  double divergence_bound = 1e8;
  double reference_period = 5.0;  ///< r = sin(2 pi t / period)
  /// K_fb(s) (default 0.5 + 0.5 s/(0.01 s + 1)).
  TransferFunction K = search::thesisFeedback();
  Polynomial L{std::vector<double>{1.0 / 25.0, 2.0 / 5.0, 1.0}};  ///< prefilter L(s)
  Polynomial f{std::vector<double>{1.0, 10.0, 25.0}};             ///< FF filter (s + 5)^2
  /// Error-model filter ell(s) (pit_fel_improved, vfel): "L" (= L(s), ell(0) = 1), "monic"
  /// (L / lead(L) = (s + 5)^2), or "default" (the law's own default). Defaults: "L" for
  /// pit_fel_improved, "monic" for vfel (Ch. 5 asks for a monic ell).
  std::string ell;
  /// ell = "poly": this polynomial (CLI: --ell '1 5' for s + 5).
  Polynomial ell_poly{std::vector<double>{}};
  /// VFEL: highest w derivative fed forward (rho_bar); Sec. 5.7 does not say whether 1 (the
  /// relative degree of P~) or 2 (deg L) was used, so this is our choice; default 2 = deg L.
  int rho_bar = 2;
  /// Theta(0): "zero" (all 0) or "H1" (H = 1, rest 0; VFEL needs it to start learning);
  /// empty = law default (pit_fel, pit_fel_improved: zero; vfel: H1).
  std::string theta0;
  /// pit_fel_improved / vfel regressor hold of y: "foh" | "zoh"; empty = the search default
  /// (zoh; doc/reproduction/random_search.md).
  std::string regressor_hold;
  /// Discretization of K_fb (the tf controller's 'discretization'): "foh" (default: the
  /// triangle hold, closest to the thesis's continuous-time K_fb) | "zoh".
  std::string kfb_hold = "foh";
  /// Variable gain: the laws' resync_steps (0 = the law default, 1000; 1 = LDLT solve every
  /// step, the benchmark's baseline).
  int resync_steps = 0;
  /// simulation.integrator: "sampled" (at Ts, what the ROS graph runs) | "continuous" (the
  /// thesis's continuous-time loop, sampled on the Ts grid from the solver's dense output; the
  /// norms are then integrals by the trapezoidal rule). The discretization options above
  /// (kfb_hold, regressor_hold) do not apply to it.
  std::string integrator = "sampled";
  /// continuous: the solver's tolerances (0: the simulation.continuous defaults).
  double rel_tol = 0.0, abs_tol = 0.0;
  search::SuccessRule rule;
  void validate() const;
  /// The gain type actually used.
  std::string gainType() const;
  /// The regressor hold actually used (pit_fel_improved, vfel).
  std::string regressorHold() const;
};

/// The experiment YAML of one plant (the same schema as config/experiments/*.yaml).
YAML::Node searchExperimentYaml(const search::RandomPlant& plant, const SearchOptions& o);

/// One plant to run.
struct SearchJob {
  int number = 0;  ///< plant No. (1-based row of the table)
  search::RandomPlant plant;
  SearchOptions options;
};

/// Outcome of one plant.
struct SearchRun {
  int number = 0;
  std::string method;          ///< the law id of the run's options
  search::RandomPlant plant;
  search::PlantFeatures features;  ///< of the plant, with the run's K_fb
  search::RunMetrics metrics;  ///< on the tracking error w - y (e for FEL, e~ for VFEL)
  bool success = false;
  search::FailureCause cause = search::FailureCause::kNone;  ///< by the run's success rule
  double diverged_at = -1.0;   ///< [s], < 0 if it did not diverge
  double horizon = 0.0;        ///< [s]
  double wall = 0.0;           ///< [s]
  SolverStats solver;          ///< the continuous-time solver's work (empty when sampled)
};

/// Builds and validates every job's experiment first (a bad setting throws ConfigError before
/// anything runs), then runs the jobs on `threads` std::threads (<= 0: all cores). `progress`
/// (optional) is called from worker threads, serialised, after each finished plant with
/// (done, total). Results are in job order.
std::vector<SearchRun> runSearch(const std::vector<SearchJob>& jobs, int threads = 0,
                                 const std::function<void(size_t, size_t)>& progress = {});

/// Agreement of a search with the printed table of one chapter.
struct Agreement {
  int plants = 0;              ///< plants compared (present in both)
  int ours_success = 0, printed_success = 0;
  std::vector<int> ours_failed, printed_failed;  ///< plant numbers
  std::vector<int> both_success;                 ///< printed success and ours success
  /// Over the printed successes: ours / printed L2.
  std::vector<double> ratios;
  double median_ratio = std::numeric_limits<double>::quiet_NaN();
  int within5 = 0;             ///< printed successes we also pass with |ratio - 1| <= 5 %
  double share_within5() const { return printed_success ? double(within5) / printed_success : 0.0; }
};
Agreement compareWithPrinted(const std::vector<SearchRun>& runs,
                             const std::vector<PrintedResult>& printed, int chapter);

}  // namespace config
}  // namespace fel
