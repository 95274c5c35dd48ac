// SPDX-License-Identifier: BSD-3-Clause
// fel_sim sweep <experiment.yaml> --x KEY=v1,v2,... --y KEY=w1,w2,... [--set k=v]... [--out DIR]
// Runs the experiment on the grid x * y (in parallel threads) and writes <out>/cells.csv (one
// row per cell) and one table CSV per metric: rows = x values, columns = y values (the layout
// of Morita's Tables 6.1-6.4, which `fel_sim tune` reads). A diverged run gets the metric value
// "inf". Whole or as one shard of the cells (study.hpp).

#include <atomic>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <set>
#include <sstream>
#include <thread>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/studies/sweep_results.hpp"
#include "feedback_error_learning/core/size_limits.hpp"
#include "feedback_error_learning/core/studies/shards.hpp"
#include "study.hpp"

namespace fel {
namespace sim {
namespace {

struct Axis {
  std::string key;
  std::vector<std::string> values;
};

Axis parseAxis(const std::string& s, const char* opt) {
  const auto eq = s.find('=');
  if (eq == std::string::npos || eq == 0 || eq + 1 == s.size())
    throw config::ConfigError(opt, "expected KEY=v1,v2,... (got '" + s + "')");
  Axis a;
  a.key = s.substr(0, eq);
  std::stringstream ss(s.substr(eq + 1));
  std::string v;
  while (std::getline(ss, v, ',')) {
    if (v.empty()) throw config::ConfigError(opt, "empty value in '" + s + "'");
    a.values.push_back(v);
  }
  return a;
}

struct SweepOptions {
  std::string file, x, y;
  std::vector<std::string> sets;
};

class SweepStudy : public Study {
 public:
  SweepStudy(const SweepOptions& o, const StudyCli& s) : s_(s) {
    YAML::Node base = config::loadYamlFile(o.file);
    // A sweep measures the law itself: the divergence guard would turn a diverging grid point
    // into an FB-only run (--set compensator.guard.enabled=true puts it back).
    config::applyOverride(base, "compensator.guard.enabled=false");
    for (const auto& s : o.sets) config::applyOverride(base, s);
    const Axis ax = parseAxis(o.x, "--x"), ay = parseAxis(o.y, "--y");
    const double cells = static_cast<double>(ax.values.size()) * static_cast<double>(ay.values.size());
    if (cells > limits::kMaxSweepCells)
      throw config::ConfigError("--x / --y", std::to_string(ax.values.size()) + " x " + std::to_string(ay.values.size()) +
                                                 " = " + limits::show(cells) + " grid cells, above the bound of " +
                                                 limits::show(limits::kMaxSweepCells));
    g_.experiment = o.file;
    g_.x_key = ax.key;
    g_.y_key = ay.key;
    g_.x_values = ax.values;
    g_.y_values = ay.values;
    // Validate every grid point's configuration before running anything.
    for (size_t i = 0; i < ax.values.size(); ++i)
      for (size_t j = 0; j < ay.values.size(); ++j) {
        YAML::Node c = YAML::Clone(base);
        config::applyOverride(c, ax.key + "=" + ax.values[i]);
        config::applyOverride(c, ay.key + "=" + ay.values[j]);
        const config::Experiment ex = config::loadExperiment(c, "sweep");
        if (g_.metrics.empty())
          for (const auto& m : ex.sim.metrics) g_.metrics.push_back(m.name);
        cfgs_.push_back(c);
      }
  }

  size_t units() const override { return cfgs_.size(); }

  bool begin(bool sharded) override {
    config::makeDirs(s_.out);  // before the runs: a bad directory fails now, not after them
    (void)sharded;
    return true;
  }

  std::string configuration() const override {
    std::string text;
    for (size_t k = 0; k < cfgs_.size(); ++k) {
      YAML::Emitter e;
      e.SetDoublePrecision(17);
      e << cfgs_[k];
      text += "--- cell " + std::to_string(k + 1) + "\n" + e.c_str() + "\n";
    }
    return text;
  }

  std::string run(const std::vector<size_t>& units, int threads, bool progress) const override {
    const size_t n = units.size();
    std::vector<std::vector<double>> results(n);
    std::atomic<size_t> next{0}, done{0};
    std::mutex io;
    const int jobs = threads > 0 ? threads : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
    auto worker = [&] {
      for (size_t k; (k = next++) < n;) {
        const config::Experiment ex = config::loadExperiment(cfgs_[units[k]], "sweep");
        Simulation sim = ex.makeSimulation();
        const SimulationResult r = sim.run();
        for (const auto& kv : r.metrics) results[k].push_back(kv.second);
        const size_t d = ++done;
        if (progress) {
          std::lock_guard<std::mutex> lock(io);
          std::fprintf(stderr, "\r  %zu/%zu runs", d, n);
        }
      }
    };
    std::vector<std::thread> pool;
    for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
    if (progress) std::fprintf(stderr, "\n");
    return config::sweepCellsCsv(g_, units, results);
  }

  std::string assemble(const std::vector<config::ShardPart>& parts) const override {
    std::vector<std::string> lines(g_.cells());
    std::vector<bool> have(g_.cells(), false);
    for (const auto& p : parts) {
      const auto expected = study::shardUnits(units(), p.manifest.shard);
      const std::set<size_t> mine(expected.begin(), expected.end());
      for (const auto& r : config::readSweepCellsCsv(p.csv, g_, p.csv_path)) {
        if (!mine.count(r.cell))
          throw config::ConfigError(p.csv_path, "cell " + std::to_string(r.cell + 1) + " does not belong to shard " +
                                                    std::to_string(p.manifest.shard.index) + "/" +
                                                    std::to_string(p.manifest.shard.count));
        if (have[r.cell]) throw config::ConfigError(p.csv_path, "cell " + std::to_string(r.cell + 1) + " appears twice");
        have[r.cell] = true;
        lines[r.cell] = r.line;
      }
      for (size_t k : expected)
        if (!have[k]) throw config::ConfigError(p.csv_path, "no row of cell " + std::to_string(k + 1));
    }
    std::string csv = config::sweepCellsCsv(g_, {}, {});
    for (const auto& l : lines) csv += l + "\n";
    return csv;
  }

  std::string finish(const std::string& csv, const std::string& out, bool) const override {
    if (out.empty()) throw config::ConfigError("--out", "a sweep needs an output directory");
    std::vector<std::vector<double>> values(g_.cells());
    for (auto& r : config::readSweepCellsCsv(csv, g_, out + "/cells.csv")) values[r.cell] = r.values;
    config::makeDirs(out);
    config::writeFileAtomic(out + "/cells.csv", csv);
    for (size_t m = 0; m < g_.metrics.size(); ++m)
      config::writeFileAtomic(out + "/" + g_.metrics[m] + ".csv", config::sweepTableCsv(g_, m, values));
    return "wrote " + std::to_string(g_.metrics.size()) + " tables (" + std::to_string(g_.x_values.size()) + " x " +
           std::to_string(g_.y_values.size()) + ") and cells.csv to " + out + "/\n";
  }

  std::string timing(const std::string& csv, double wall, int threads) const override {
    char buf[160];
    std::snprintf(buf, sizeof buf, "sweep: %zu runs in %.1f s wall on %d threads", csvDataLines(csv).size(), wall,
                  threads);
    return buf;
  }

 private:
  const StudyCli& s_;
  config::SweepGrid g_;
  std::vector<YAML::Node> cfgs_;
};

const bool kRegistered = registerStudy("sweep", [](CLI::App& app, StudyCli& s) -> StudyFactory {
  auto o = std::make_shared<SweepOptions>();
  s.out = "out/sweep";
  app.description("Run an experiment over a 2-D parameter grid; one table CSV per metric");
  app.add_option("experiment", o->file, "experiment YAML")->required();
  app.add_option("--x", o->x, "row axis: KEY=v1,v2,... (e.g. compensator.laws.nn_integrated.eta=0.0002,0.0004)")->required();
  app.add_option("--y", o->y, "column axis: KEY=w1,w2,... (e.g. compensator.laws.nn_integrated.n_epsilon=3,5)")->required();
  app.add_option("--set,-s", o->sets, "override a key for every run (repeatable)");
  app.add_option("--out,-o", s.out, "output directory (created with its parents; with --shard: the shard's directory)");
  app.add_option("--jobs,-j", s.jobs, "parallel runs (default: hardware threads)");
  app.add_flag("--quiet,-q", s.quiet, "no progress output");
  return [o, &s] { return std::unique_ptr<Study>(new SweepStudy(*o, s)); };
});

}  // namespace
}  // namespace sim
}  // namespace fel
