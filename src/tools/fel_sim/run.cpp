// SPDX-License-Identifier: BSD-3-Clause
// fel_sim run <experiment.yaml | summary.json> [--out DIR] [--set key=value]... [--decimation N]

#include <chrono>
#include <cstdio>
#include <iostream>
#include <memory>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/config/io/summary.hpp"
#include "feedback_error_learning/config/io/run_size.hpp"
#include "feedback_error_learning/config/io/trace_writer.hpp"
#include "subcommand.hpp"

namespace fel {
namespace sim {
namespace {

struct RunOptions {
  std::string file;
  std::string out = "out";
  std::vector<std::string> sets;
  std::string integrator;  // empty: the file's simulation.integrator
  int decimation = 0;
  bool theta = false;
  bool quiet = false;
  bool fail_on_divergence = false;
  double progress = 0.0;  // > 0: a progress line on stderr every this many wall seconds
};

std::string stem(const std::string& path) {
  const auto slash = path.find_last_of('/');
  std::string b = slash == std::string::npos ? path : path.substr(slash + 1);
  const auto dot = b.find_last_of('.');
  return dot == std::string::npos ? b : b.substr(0, dot);
}

int runExperiment(const RunOptions& o) {
  YAML::Node root = config::loadYamlFile(o.file);
  std::string name = stem(o.file);
  // A summary.json (of fel_sim run or of the ROS recorder) runs its recorded configuration,
  // including the changes made live as simulation.events entries: the run is replayed.
  if (root.IsMap() && root["config"] && root["final_status"]) {
    if (root["experiment"]) name = root["experiment"].as<std::string>();
    const YAML::Node cfg = YAML::Clone(root["config"]);
    root.reset(cfg);
  }
  for (const auto& s : o.sets) config::applyOverride(root, s);
  if (!o.integrator.empty()) config::applyOverride(root, "simulation.integrator=" + o.integrator);
  // Everything is parsed and validated before anything runs or is written.
  config::Experiment ex = config::loadExperiment(root, name);
  // simulation.save_parameters: [{law, file}] -- a law's parameters written at the end of the
  // run (e.g. the 40 s training run of Morita Ch. 5.4.1 writes the trained weights).
  std::vector<std::pair<std::string, std::string>> saves;
  {
    const config::ConfigNode sp = config::ConfigNode(root, "")["simulation"].optional("save_parameters");
    if (sp.defined()) {
      if (!sp.isSequence()) sp.fail("expected a list of {law, file}");
      for (size_t i = 0; i < sp.size(); ++i) {
        const config::ConfigNode e = sp.at(i);
        e.allowKeys({"law", "file"});
        const std::string law = e["law"].asString();
        if (!ex.compensator.hasLaw(law)) e["law"].fail("law '" + law + "' is not configured under compensator.laws");
        saves.emplace_back(law, e["file"].asString());
      }
    }
  }
  const int dec = o.decimation > 0 ? o.decimation : ex.decimation;
  Simulation sim = ex.makeSimulation();
  const int theta_size = o.theta ? static_cast<int>(sim.compensator().active().status().theta.size()) : 0;
  {  // the histories and the trace, in memory and in o.out, before anything runs
    config::RunSize rs;
    rs.steps = ex.sim.numSteps();
    rs.channels = ex.plant->numOutputs();
    rs.inputs = ex.plant->numInputs();
    rs.states = ex.plant->numStates();
    rs.theta = theta_size;
    rs.decimation = dec;
    rs.history = ex.sim.record_history;
    config::checkRunSize(rs, o.out);
  }
  config::TraceWriter trace(ex.plant->numOutputs(), ex.plant->numInputs(), ex.plant->numStates(), dec, theta_size);
  trace.streamTo(o.out + "/trace.csv");  // written as it goes (at most 64 KiB held); in place at the end
  const auto t0 = std::chrono::steady_clock::now();
  auto last_progress = t0;
  const SimulationResult r = sim.run([&](const StepSignals& s) {
    if (o.progress > 0.0 && (s.k & 1023) == 0) {  // e.g. for bench/soak.py: steps against wall time
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_progress).count() >= o.progress) {
        last_progress = now;
        std::fprintf(stderr, "progress: step %llu t %.6g wall %.3f\n", s.k, s.t,
                     std::chrono::duration<double>(now - t0).count());
      }
    }
    if (theta_size) {
      const Mat th = sim.compensator().active().status().theta;
      const Vec v = Eigen::Map<const Vec>(th.data(), th.size());
      trace.add(s, &v);
    } else {
      trace.add(s);
    }
  });
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  trace.commit();
  config::writeFileAtomic(o.out + "/summary.json",
                          config::summaryJson(ex.name, r, ex.yaml, wall).dump(2) + "\n");
  for (const auto& sv : saves) {
    const auto slash = sv.second.find_last_of('/');
    if (slash != std::string::npos && slash > 0) config::makeDirs(sv.second.substr(0, slash));
    config::saveParameters(sv.second, sv.first, sim.compensator().law(sv.first).parameters());
    if (!o.quiet) std::printf("  saved the parameters of %s to %s\n", sv.first.c_str(), sv.second.c_str());
  }
  if (!o.quiet) {
    std::printf("%s: %llu steps (%.3f s simulated) in %.2f s wall%s\n", ex.name.c_str(), r.steps,
                static_cast<double>(r.steps) * ex.sim.Ts, wall,
                r.diverged ? ", DIVERGED" : "");
    for (const auto& t : r.guard_trips)
      std::printf("  guard tripped at step %llu (t = %.6g s), law %s: %s\n", t.step, t.t, t.law.c_str(),
                  t.cause.c_str());
    for (const auto& kv : r.metrics) {
      const auto note = r.metric_notes.find(kv.first);
      if (note != r.metric_notes.end()) std::printf("  %-24s %s\n", kv.first.c_str(), note->second.c_str());
      else std::printf("  %-24s %.6g\n", kv.first.c_str(), kv.second);
    }
    if (!r.solver.stepper.empty())
      std::printf("  continuous time: %s, %llu steps, %llu evaluations, %llu segments, fastest mode %.4g rad/s\n",
                  r.solver.stepper.c_str(), r.solver.steps, r.solver.rhs_evaluations, r.solver.segments,
                  r.solver.fastest_mode);
    std::printf("  wrote %s/trace.csv (%zu rows) and %s/summary.json\n", o.out.c_str(), trace.rows(),
                o.out.c_str());
  }
  return (r.diverged && o.fail_on_divergence) ? kExitFailed : kExitOk;
}

const bool kRegistered = registerSubcommand("run", [](CLI::App& app) -> Runner {
  auto o = std::make_shared<RunOptions>();
  app.description("Run one experiment YAML offline; write trace.csv and summary.json");
  app.add_option("experiment", o->file, "experiment YAML (config/experiments/*.yaml), or a summary.json to replay")->required();
  app.add_option("--out,-o", o->out, "output directory (created if missing)");
  app.add_option("--set,-s", o->sets, "override a key: --set compensator.law=pit_fel (repeatable)");
  app.add_option("--integrator", o->integrator,
                 "sampled | continuous: overrides simulation.integrator (continuous: the whole loop as one "
                 "ODE, sampled on the Ts grid)");
  app.add_option("--decimation,-d", o->decimation, "write every N-th step to trace.csv (default: simulation.decimation)");
  app.add_flag("--theta", o->theta, "also write the active law's parameters to trace.csv");
  app.add_flag("--quiet,-q", o->quiet, "print nothing on success");
  app.add_flag("--fail-on-divergence", o->fail_on_divergence, "exit 1 if the run diverged");
  app.add_option("--progress", o->progress,
                 "print 'progress: step K t T wall W' on stderr every this many wall seconds (0: never)");
  return [o] { return runExperiment(*o); };
});

}  // namespace
}  // namespace sim
}  // namespace fel
