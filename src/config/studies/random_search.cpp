// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/studies/random_search.hpp"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <fstream>
#include <mutex>
#include <sstream>
#include <thread>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/csv.hpp"
#include "feedback_error_learning/core/size_limits.hpp"
#include "feedback_error_learning/core/laws/linear/adaptation_gain.hpp"

namespace fel {
namespace config {

namespace {

/// A CSV file as (line number, fields) rows after the header; '#' lines and blank lines skipped.
struct CsvTable {
  std::string file;
  std::vector<std::pair<int, std::vector<std::string>>> rows;
};

CsvTable readCsv(const std::string& file, const std::string& header) {
  std::ifstream in(file);
  if (!in) throw ConfigError(file, "cannot open the file");
  CsvTable t;
  t.file = file;
  std::string line;
  int no = 0;
  bool have_header = false;
  while (std::getline(in, line)) {
    ++no;
    const std::string s = trimField(line);
    if (s.empty() || s[0] == '#') continue;
    if (!have_header) {
      std::string h;
      for (char c : s)
        if (c != ' ' && c != '\t') h += c;
      if (h != header)
        throw ConfigError(file + ":" + std::to_string(no),
                          "expected the header '" + header + "', found '" + s + "'");
      have_header = true;
      continue;
    }
    t.rows.emplace_back(no, splitCsvLine(s));
  }
  if (!have_header) throw ConfigError(file, "no header line '" + header + "'");
  return t;
}

std::string fieldPath(const CsvTable& t, int line, const std::string& column) {
  return t.file + ":" + std::to_string(line) + ": " + column;
}

void requireFields(const CsvTable& t, int line, const std::vector<std::string>& f, size_t n) {
  if (f.size() != n)
    throw ConfigError(t.file + ":" + std::to_string(line),
                      "expected " + std::to_string(n) + " fields, found " + std::to_string(f.size()));
}

YAML::Node polyYaml(const Polynomial& p) {
  YAML::Node n(YAML::NodeType::Sequence);
  for (double c : p.coeffs()) n.push_back(c);
  return n;
}

YAML::Node tfYaml(const TransferFunction& g) {
  YAML::Node n;
  n["num"] = polyYaml(g.num());
  n["den"] = polyYaml(g.den());
  return n;
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Files
// ---------------------------------------------------------------------------------------------
std::vector<search::RandomPlant> readPlantCsv(const std::string& file) {
  const CsvTable t = readCsv(file, "a2,a1,a0,b1,b0");
  static const char* const kCols[] = {"a2", "a1", "a0", "b1", "b0"};
  std::vector<search::RandomPlant> out;
  for (const auto& row : t.rows) {
    requireFields(t, row.first, row.second, 5);
    double v[5];
    for (int i = 0; i < 5; ++i) v[i] = parseCsvNumber(row.second[i], fieldPath(t, row.first, kCols[i]));
    search::RandomPlant p{v[0], v[1], v[2], v[3], v[4]};
    if (p.a2 == 0.0) throw ConfigError(fieldPath(t, row.first, "a2"), "must be nonzero (order-2 plant)");
    if (p.b1 == 0.0 && p.b0 == 0.0) throw ConfigError(fieldPath(t, row.first, "b1"), "the numerator is zero");
    out.push_back(p);
  }
  if (out.empty()) throw ConfigError(file, "no plants");
  return out;
}

std::string plantCsv(const std::vector<search::RandomPlant>& plants,
                     const std::vector<std::string>& comment) {
  std::ostringstream s;
  for (const auto& c : comment) s << "# " << c << "\n";
  s << "a2,a1,a0,b1,b0\n";
  for (const auto& p : plants)
    s << exactNumber(p.a2) << "," << exactNumber(p.a1) << "," << exactNumber(p.a0) << ","
      << exactNumber(p.b1) << "," << exactNumber(p.b0) << "\n";
  return s.str();
}

std::vector<PrintedResult> readPrintedResults(const std::string& file) {
  const CsvTable t = readCsv(file, "chapter,number,l2_printed,failed");
  std::vector<PrintedResult> out;
  for (const auto& row : t.rows) {
    requireFields(t, row.first, row.second, 4);
    PrintedResult r;
    r.chapter = parseCsvInt(row.second[0], fieldPath(t, row.first, "chapter"));
    r.number = parseCsvInt(row.second[1], fieldPath(t, row.first, "number"));
    r.l2 = parseCsvNumber(row.second[2], fieldPath(t, row.first, "l2_printed"));
    const int f = parseCsvInt(row.second[3], fieldPath(t, row.first, "failed"));
    if (f != 0 && f != 1) throw ConfigError(fieldPath(t, row.first, "failed"), "must be 0 or 1");
    r.failed = f == 1;
    out.push_back(r);
  }
  return out;
}

std::vector<RetunedRun> readRetuned(const std::string& file) {
  const CsvTable t = readCsv(file, "chapter,number,alpha,n2,n1,n0,d2,d1,d0,horizon");
  std::vector<RetunedRun> out;
  static const char* const kCols[] = {"n2", "n1", "n0", "d2", "d1", "d0"};
  for (const auto& row : t.rows) {
    const auto& f = row.second;
    requireFields(t, row.first, f, 10);
    RetunedRun r;
    r.chapter = parseCsvInt(f[0], fieldPath(t, row.first, "chapter"));
    r.number = parseCsvInt(f[1], fieldPath(t, row.first, "number"));
    if (!f[2].empty()) r.alpha = parseCsvNumber(f[2], fieldPath(t, row.first, "alpha"));
    int given = 0;
    for (int i = 3; i < 9; ++i) given += !f[static_cast<size_t>(i)].empty();
    if (given != 0 && given != 6)
      throw ConfigError(fieldPath(t, row.first, "n2..d0"), "give all six K_fb coefficients or none");
    if (given == 6) {
      double c[6];
      for (int i = 0; i < 6; ++i) c[i] = parseCsvNumber(f[static_cast<size_t>(3 + i)], fieldPath(t, row.first, kCols[i]));
      r.has_K = true;
      r.K_num = Polynomial({c[0], c[1], c[2]});
      r.K_den = Polynomial({c[3], c[4], c[5]});
    }
    r.horizon = f[9].empty() ? 5000.0 : parseCsvNumber(f[9], fieldPath(t, row.first, "horizon"));
    out.push_back(r);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// Options and the experiment template
// ---------------------------------------------------------------------------------------------
void SearchOptions::validate() const {
  if (method != "pit_fel" && method != "pit_fel_improved" && method != "vfel" && method != "fb_only")
    throw ConfigError("--method", "unknown method '" + method +
                                      "' (expected pit_fel, pit_fel_improved, vfel or fb_only)");
  // The option names of the core's parsers (one rule for the YAML key and the option).
  auto check = [](const char* option, const std::string& value, const auto& parse) {
    try {
      parse(value);
    } catch (const Error& e) {
      throw ConfigError(option, e.detail());
    }
  };
  if (!gain.empty()) check("--gain", gain, parseGainType);
  if (method == "pit_fel" && !gain.empty() && gain != "fixed")
    throw ConfigError("--gain", "pit_fel (Ch. 3) has only the fixed-gain gradient law");
  if (!(alpha > 0.0)) throw ConfigError("--alpha", "must be > 0");
  if (!(sigma > 0.0)) throw ConfigError("--sigma", "must be > 0");
  if (!(horizon > 0.0)) throw ConfigError("--horizon", "must be > 0 [s]");
  if (!(Ts > 0.0)) throw ConfigError("--Ts", "must be > 0 [s]");
  if (Ts < limits::kMinTs) throw ConfigError("--Ts", "must be >= " + limits::show(limits::kMinTs) + " s");
  if (horizon / Ts > limits::kMaxSteps)
    throw ConfigError("--horizon", limits::show(horizon / Ts) + " steps of --Ts, above the bound of " +
                                       limits::show(limits::kMaxSteps) + " steps");
  if (!ell.empty() && ell != "L" && ell != "monic" && ell != "default" && ell != "poly")
    throw ConfigError("--ell", "unknown '" + ell + "' (expected L, monic, default or coefficients)");
  if (ell == "poly" && ell_poly.isZero()) throw ConfigError("--ell", "the polynomial must be nonzero");
  if (rho_bar < 0) throw ConfigError("--rho-bar", "must be >= 0");
  if (!regressor_hold.empty()) check("--regressor-hold", regressor_hold, parseHoldName);
  check("--kfb-hold", kfb_hold, parseHoldName);
  if (resync_steps < 0) throw ConfigError("--resync-steps", "must be >= 1 (0: the law default)");
  if (integrator != "sampled" && integrator != "continuous")
    throw ConfigError("--integrator", "unknown '" + integrator + "' (expected sampled or continuous)");
  if (!(rel_tol >= 0.0) || !(abs_tol >= 0.0)) throw ConfigError("--rel-tol/--abs-tol", "must be > 0 (0: default)");
  if (!theta0.empty() && theta0 != "zero" && theta0 != "H1")
    throw ConfigError("--theta0", "unknown '" + theta0 + "' (expected zero or H1)");
  try {
    rule.validate();
  } catch (const Error& e) {
    throw ConfigError("success rule", e.what());
  }
  if (horizon / 2.0 - rule.window < 0.0)
    throw ConfigError("--horizon", "must be at least twice the success window (" +
                                       std::to_string(rule.window) + " s)");
}

std::string SearchOptions::regressorHold() const {
  if (!regressor_hold.empty()) return regressor_hold;
  return "zoh";
}

std::string SearchOptions::gainType() const {
  if (!gain.empty()) return gain;
  return method == "pit_fel" || method == "fb_only" ? "fixed" : "variable";
}

namespace {

/// Theta(0) column layout of the three laws, for the "zero" / "H1" choices: number of columns
/// and the column of H (the r / w feedthrough parameter).
void thetaLayout(const SearchOptions& o, int& cols, int& h_col) {
  const int nu = o.f.degree(), rho = o.L.degree();
  if (o.method == "pit_fel") {         // [F (nu) G (nu) H (1) J (rho)]
    cols = 2 * nu + 1 + rho;
    h_col = 2 * nu;
  } else if (o.method == "pit_fel_improved") {  // [F (nu + rho) G (nu) H (1)]
    cols = 2 * nu + rho + 1;
    h_col = cols - 1;
  } else {                             // vfel: [F (nu) G (nu) H J_1 .. J_rho_bar]
    cols = 2 * nu + o.rho_bar + 1;
    h_col = 2 * nu;
  }
}

}  // namespace

YAML::Node searchExperimentYaml(const search::RandomPlant& plant, const SearchOptions& o) {
  YAML::Node root;
  root["description"] = "Noguchi 2011 random search (" + o.method + ")";
  YAML::Node sim;
  sim["Ts"] = o.Ts;
  sim["horizon"] = o.horizon;
  sim["divergence_bound"] = o.divergence_bound;
  // The search computes its figures on w - y while it runs (StreamingMetrics), so the engine
  // keeps no histories (64 MB per 1000 s run otherwise).
  sim["record_history"] = false;
  if (o.integrator == "continuous") {
    sim["integrator"] = "continuous";
    if (o.rel_tol > 0.0) sim["continuous"]["rel_tol"] = o.rel_tol;
    if (o.abs_tol > 0.0) sim["continuous"]["abs_tol"] = o.abs_tol;
  }
  root["simulation"] = sim;

  YAML::Node p;
  p["type"] = "lti";
  p["tf"] = tfYaml(plant.tf());
  root["plant"] = p;

  YAML::Node r;
  r["type"] = "sine";
  r["amplitude"] = 1.0;
  r["period"] = o.reference_period;
  root["reference"] = r;

  YAML::Node k;
  k["type"] = "tf";
  k["K"] = tfYaml(o.K);
  k["discretization"] = o.kfb_hold;
  root["feedback_controller"] = k;

  YAML::Node c;
  c["prefilter"] = polyYaml(o.L);
  c["law"] = o.method;
  if (o.method != "fb_only") {
    YAML::Node law;
    const std::string gain = o.gainType();
    law["gain"] = gain;
    if (gain == "fixed")
      law["alpha"] = o.alpha;
    else
      law["sigma"] = o.sigma;
    law["f"] = polyYaml(o.f);
    if (o.method == "pit_fel_improved" || o.method == "vfel") {
      const std::string ell = o.ell.empty() ? (o.method == "vfel" ? "monic" : "L") : o.ell;
      if (ell == "L") law["ell"] = polyYaml(o.L);
      if (ell == "monic") law["ell"] = polyYaml(o.L.monic());
      if (ell == "poly") law["ell"] = polyYaml(o.ell_poly);
    }
    if (o.method == "vfel") law["rho_bar"] = o.rho_bar;
    if (o.method == "pit_fel_improved" || o.method == "vfel") {
      law["regressor_hold"] = o.regressorHold();
      if (o.resync_steps > 0 && gain != "fixed") law["resync_steps"] = o.resync_steps;
    }
    if (!o.theta0.empty()) {
      int cols = 0, h = 0;
      thetaLayout(o, cols, h);
      YAML::Node row(YAML::NodeType::Sequence);
      for (int i = 0; i < cols; ++i) row.push_back(o.theta0 == "H1" && i == h ? 1.0 : 0.0);
      YAML::Node th(YAML::NodeType::Sequence);
      th.push_back(row);
      law["theta0"] = th;
    }
    c["laws"][o.method] = law;
  }
  // The search judges the law itself: a divergence counts as one (the guard would turn it into
  // an FB-only run).
  c["guard"]["enabled"] = false;
  root["compensator"] = c;
  return root;
}

// ---------------------------------------------------------------------------------------------
// Running
// ---------------------------------------------------------------------------------------------
namespace {

/// Streaming metrics of the tracking error w - y over the windows of the success rule. Sampled
/// runs: sample k holds over [k Ts, (k+1) Ts) (sums over [a, b)). Continuous runs: the samples
/// are point values, the end point included, and the integrals use the trapezoidal rule over
/// [a, b] (half weight at both ends).
class StreamingMetrics {
 public:
  StreamingMetrics(double Ts, double horizon, double window, bool points) : points_(points) {
    auto idx = [Ts](double t) {
      return static_cast<unsigned long long>(std::max(0.0, std::ceil(t / Ts - 1e-9)));
    };
    final0_ = idx(horizon - window);
    mid0_ = idx(horizon / 2.0 - window);
    mid1_ = idx(horizon / 2.0);
    end_ = idx(horizon);
    Ts_ = Ts;
  }
  void add(const StepSignals& s) {
    double e2 = 0.0;
    for (Eigen::Index i = 0; i < s.w.size(); ++i) {
      const double d = s.w[i] - s.y[i];
      e2 += d * d;
    }
    // max |e| as the root of max |e|^2 (the root is monotone, so the same number, NaN too):
    // no square root per step.
    if (!(e2 <= max2_)) max2_ = e2;
    if (points_) {
      const auto k = s.k;
      all_ += (k == 0 || k == end_ ? 0.5 : 1.0) * e2;
      if (k >= final0_ && k <= end_) fin_ += (k == final0_ || k == end_ ? 0.5 : 1.0) * e2;
      if (k >= mid0_ && k <= mid1_) mid_ += (k == mid0_ || k == mid1_ ? 0.5 : 1.0) * e2;
      return;
    }
    all_ += e2;
    if (s.k >= final0_) fin_ += e2;
    if (s.k >= mid0_ && s.k < mid1_) mid_ += e2;
  }
  search::RunMetrics result(bool diverged) const {
    search::RunMetrics m;
    m.l2 = std::sqrt(all_ * Ts_);
    m.final_rms = end_ > final0_ ? std::sqrt(fin_ / static_cast<double>(end_ - final0_)) : 0.0;
    m.mid_rms = mid1_ > mid0_ ? std::sqrt(mid_ / static_cast<double>(mid1_ - mid0_)) : 0.0;
    m.max_abs = std::sqrt(max2_);
    m.diverged = diverged;
    return m;
  }

 private:
  bool points_ = false;
  unsigned long long final0_ = 0, mid0_ = 0, mid1_ = 0, end_ = 0;
  double Ts_ = 0.0, all_ = 0.0, fin_ = 0.0, mid_ = 0.0, max2_ = 0.0;
};

}  // namespace

std::vector<SearchRun> runSearch(const std::vector<SearchJob>& jobs, int threads,
                                 const std::function<void(size_t, size_t)>& progress) {
  // Parse and validate everything before running anything.
  std::vector<Experiment> ex;
  ex.reserve(jobs.size());
  for (const auto& j : jobs) {
    j.options.validate();
    const std::string name = j.options.method + "_plant" + std::to_string(j.number);
    try {
      ex.push_back(loadExperiment(searchExperimentYaml(j.plant, j.options), name));
    } catch (const ConfigError& e) {
      throw ConfigError("plant No. " + std::to_string(j.number), e.what());
    }
  }
  std::vector<SearchRun> out(jobs.size());
  if (threads <= 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  threads = std::max(1, std::min<int>(threads, static_cast<int>(jobs.size())));
  std::atomic<size_t> next{0};
  std::mutex mu;
  size_t done = 0;
  std::exception_ptr error;
  auto worker = [&] {
    for (;;) {
      const size_t i = next.fetch_add(1);
      if (i >= jobs.size()) return;
      try {
        const auto t0 = std::chrono::steady_clock::now();
        const SearchOptions& o = jobs[i].options;
        Simulation sim = ex[i].makeSimulation();
        StreamingMetrics sm(o.Ts, o.horizon, o.rule.window, o.integrator == "continuous");
        const SimulationResult r = sim.run([&sm](const StepSignals& s) { sm.add(s); });
        SearchRun& run = out[i];
        run.number = jobs[i].number;
        run.method = o.method;
        run.plant = jobs[i].plant;
        run.features = search::plantFeatures(run.plant, o.K);
        run.metrics = sm.result(r.diverged);
        run.cause = o.rule.cause(run.metrics);
        run.success = run.cause == search::FailureCause::kNone;
        run.diverged_at = r.diverged ? r.diverged_at : -1.0;
        run.horizon = o.horizon;
        run.solver = r.solver;
        run.wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mu);
        if (!error) error = std::current_exception();
        next = jobs.size();  // stop handing out work
      }
      std::lock_guard<std::mutex> lock(mu);
      ++done;
      if (progress) progress(done, jobs.size());
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (error) std::rethrow_exception(error);
  return out;
}

Agreement compareWithPrinted(const std::vector<SearchRun>& runs,
                             const std::vector<PrintedResult>& printed, int chapter) {
  Agreement a;
  for (const auto& r : runs) {
    const PrintedResult* p = nullptr;
    for (const auto& q : printed)
      if (q.chapter == chapter && q.number == r.number) p = &q;
    if (!p) continue;
    ++a.plants;
    if (r.success) ++a.ours_success; else a.ours_failed.push_back(r.number);
    if (p->failed) {
      a.printed_failed.push_back(r.number);
      continue;
    }
    ++a.printed_success;
    const double ratio = r.metrics.l2 / p->l2;
    a.ratios.push_back(ratio);
    if (r.success) {
      a.both_success.push_back(r.number);
      if (std::abs(ratio - 1.0) <= 0.05) ++a.within5;
    }
  }
  if (!a.ratios.empty()) {
    std::vector<double> v = a.ratios;
    std::sort(v.begin(), v.end());
    const size_t n = v.size();
    a.median_ratio = n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }
  return a;
}

}  // namespace config
}  // namespace fel
