// SPDX-License-Identifier: BSD-3-Clause
// fel_sim sweep <experiment.yaml> --x KEY=v1,v2,... --y KEY=w1,w2,... [--set k=v]... [--out DIR]
// Runs the experiment on the grid x * y (in parallel threads) and writes one table CSV per
// metric: rows = x values, columns = y values (the layout of Morita's Tables 6.1-6.4, which
// `fel_sim tune` reads). A diverged run gets the metric value "inf".

#include <atomic>
#include <cstdio>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "subcommand.hpp"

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
  std::string file, out = "out/sweep", x, y;
  std::vector<std::string> sets;
  int jobs = 0;
  bool quiet = false;
};

int runSweep(const SweepOptions& o) {
  YAML::Node base = config::loadYamlFile(o.file);
  for (const auto& s : o.sets) config::applyOverride(base, s);
  const Axis ax = parseAxis(o.x, "--x"), ay = parseAxis(o.y, "--y");
  const size_t nx = ax.values.size(), ny = ay.values.size(), n = nx * ny;
  // Validate every grid point's configuration before running anything.
  std::vector<YAML::Node> cfgs(n);
  std::vector<std::string> metric_names;
  for (size_t i = 0; i < nx; ++i)
    for (size_t j = 0; j < ny; ++j) {
      YAML::Node c = YAML::Clone(base);
      config::applyOverride(c, ax.key + "=" + ax.values[i]);
      config::applyOverride(c, ay.key + "=" + ay.values[j]);
      const config::Experiment ex = config::loadExperiment(c, "sweep");
      if (metric_names.empty())
        for (const auto& m : ex.sim.metrics) metric_names.push_back(m.name);
      cfgs[i * ny + j] = c;
    }
  std::vector<std::vector<double>> results(n);
  std::atomic<size_t> next{0}, done{0};
  std::mutex io;
  const int jobs = o.jobs > 0 ? o.jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
  auto worker = [&] {
    for (size_t k; (k = next++) < n;) {
      const config::Experiment ex = config::loadExperiment(cfgs[k], "sweep");
      Simulation sim = ex.makeSimulation();
      const SimulationResult r = sim.run();
      for (const auto& kv : r.metrics) results[k].push_back(kv.second);
      const size_t d = ++done;
      if (!o.quiet) {
        std::lock_guard<std::mutex> lock(io);
        std::fprintf(stderr, "\r  %zu/%zu runs", d, n);
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 0; t < jobs; ++t) pool.emplace_back(worker);
  for (auto& t : pool) t.join();
  if (!o.quiet) std::fprintf(stderr, "\n");
  for (size_t m = 0; m < metric_names.size(); ++m) {
    std::string csv = "# fel_sim sweep " + o.file + ": metric " + metric_names[m] + "; rows " + ax.key +
                      ", columns " + ay.key + "\n" + "x";
    for (const auto& v : ay.values) csv += "," + v;
    csv += "\n";
    for (size_t i = 0; i < nx; ++i) {
      csv += ax.values[i];
      for (size_t j = 0; j < ny; ++j) {
        char buf[40];
        std::snprintf(buf, sizeof buf, ",%.6g", results[i * ny + j][m]);
        csv += buf;
      }
      csv += "\n";
    }
    config::writeFileAtomic(o.out + "/" + metric_names[m] + ".csv", csv);
  }
  if (!o.quiet)
    std::printf("wrote %zu tables (%zu x %zu) to %s/\n", metric_names.size(), nx, ny, o.out.c_str());
  return kExitOk;
}

const bool kRegistered = registerSubcommand("sweep", [](CLI::App& app) -> Runner {
  auto o = std::make_shared<SweepOptions>();
  app.description("Run an experiment over a 2-D parameter grid; one table CSV per metric");
  app.add_option("experiment", o->file, "experiment YAML")->required();
  app.add_option("--x", o->x, "row axis: KEY=v1,v2,... (e.g. compensator.laws.nn_integrated.eta=0.0002,0.0004)")->required();
  app.add_option("--y", o->y, "column axis: KEY=w1,w2,... (e.g. compensator.laws.nn_integrated.n_epsilon=3,5)")->required();
  app.add_option("--set,-s", o->sets, "override a key for every run (repeatable)");
  app.add_option("--out,-o", o->out, "output directory (must exist or be creatable)");
  app.add_option("--jobs,-j", o->jobs, "parallel runs (default: hardware threads)");
  app.add_flag("--quiet,-q", o->quiet, "no progress output");
  return [o] {
    config::makeDirs(o->out);
    return runSweep(*o);
  };
});

}  // namespace
}  // namespace sim
}  // namespace fel
