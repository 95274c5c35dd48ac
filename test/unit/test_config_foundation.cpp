// SPDX-License-Identifier: BSD-3-Clause
// The config layer and fel_sim: every bad config gets a ConfigError naming its path; fel_sim
// exits 2 on it and writes nothing; every experiment file runs.
#include <dirent.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <string>
#include <vector>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/controllers/parallel_pid.hpp"

using namespace fel;
using namespace fel::config;

namespace {

const char* kBase = R"(
simulation: {Ts: 0.001, horizon: 1.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, amplitude: 1.0, period: 5.0}
feedback_controller: {type: static_gain, K: 20}
compensator: {prefilter: [1, 4, 4], law: fb_only}
)";

YAML::Node base() { return YAML::Load(kBase); }

Experiment load(const YAML::Node& y) { return loadExperiment(y, "test"); }

// Expects a ConfigError whose message starts with `path` and contains `fragment`.
void expectConfigError(const YAML::Node& y, const std::string& path, const std::string& fragment = "") {
  try {
    load(y);
    ADD_FAILURE() << "expected a ConfigError at " << path;
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_EQ(w.rfind(path, 0), 0u) << "message '" << w << "' does not start with '" << path << "'";
    EXPECT_NE(w.find(fragment), std::string::npos) << "message '" << w << "' lacks '" << fragment << "'";
  }
}

YAML::Node with(const std::string& assignment) {
  YAML::Node y = base();
  applyOverride(y, assignment);
  return y;
}

YAML::Node withYaml(const std::string& key, const std::string& yaml) {
  YAML::Node y = base();
  y[key] = YAML::Load(yaml);
  return y;
}

SimulationResult run(const YAML::Node& y) {
  const Experiment ex = load(y);
  Simulation sim = ex.makeSimulation();
  return sim.run();
}

int runFelSim(const std::string& args, std::string* output = nullptr) {
  // From the repository root: experiment files name data files relative to it
  // (doc/configuration.md).
  const std::string cmd = "cd '" + std::string(FEL_SOURCE_DIR) + "' && '" + std::string(FEL_BINARY_DIR) +
                          "/fel_sim' " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  if (output) *output = out;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

std::string tempDir(const std::string& name) {
  const std::string d = std::string(FEL_BINARY_DIR) + "/test_tmp/" + name;
  if (std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str()) != 0) ADD_FAILURE() << "cannot create " << d;
  return d;
}

}  // namespace

TEST(ConfigErrors, GenericBadConfigsNameTheirPath) {
  expectConfigError(with("plant.mass=1"), "plant.mass", "unknown key");
  expectConfigError(with("simulation.horizon=abc"), "simulation.horizon", "expected a number");
  {
    YAML::Node y = base();
    y["simulation"].remove("horizon");
    expectConfigError(y, "simulation.horizon", "missing");
  }
  expectConfigError(with("plant.type=rocket"), "plant.type", "unknown plant type");
  expectConfigError(with("reference.type=noise"), "reference.type", "unknown reference type");
  expectConfigError(with("feedback_controller.type=lqr"), "feedback_controller.type", "unknown controller type");
  expectConfigError(withYaml("plant", "{type: lti, tf: {num: [1, 0, 0], den: [1, 1]}}"), "plant.tf", "strictly proper");
  expectConfigError(withYaml("feedback_controller", "{type: tf, K: {num: [1, 0, 0], den: [1, 1]}}"), "feedback_controller",
                    "proper");
  expectConfigError(with("compensator.prefilter=[1, -4, 4]"), "compensator.prefilter", "Hurwitz");
  expectConfigError(with("compensator.prefilter=[[1, 4, 4], [1, 2]]"), "compensator.prefilter", "channels");
  expectConfigError(withYaml("reference", "{channels: [{type: constant}, {type: constant}]}"), "reference", "channels");
  expectConfigError(withYaml("feedback_controller", "{type: static_gain, K: [[1, 2]]}"), "feedback_controller");
  expectConfigError(with("simulation.Ts=-1"), "simulation", "Ts");
  expectConfigError(withYaml("plant", "{type: lti, ss: {A: [[0, 1], [0, 0]], B: [[0], [1]], C: [[1, 0, 0]]}}"), "plant.ss");
}

TEST(ConfigErrors, FoundationBlocksNameTheirPath) {
  expectConfigError(withYaml("plant", "{type: model_car, v: 0}"), "plant", "plant.v");
  expectConfigError(withYaml("plant", "{type: model_car, model: bicycle}"), "plant.model", "unknown value");
  expectConfigError(withYaml("plant", "{type: model_car, x0: [0, 0]}"), "plant", "plant.x0");
  expectConfigError(withYaml("plant", "{type: coupled_carts, m2: -1}"), "plant", "plant.m2");
  expectConfigError(withYaml("plant", "{type: two_inertia, output: middle}"), "plant.output", "unknown value");
  expectConfigError(withYaml("plant", "{type: two_link, l: 0}"), "plant", "plant.l");
  expectConfigError(withYaml("plant", "{type: two_link, wheels: 2}"), "plant.wheels", "unknown key");
  expectConfigError(withYaml("reference", "{type: m_sequence, bits: 4, taps: 2, hold: 0.1}"), "reference", "not primitive");
  expectConfigError(withYaml("reference", "{type: m_sequence, bits: 7}"), "reference.hold", "missing");
  expectConfigError(withYaml("reference", "{type: m_sequence, bits: 8, hold: 0.1}"), "reference", "taps");
  expectConfigError(withYaml("reference", "{type: square, period: 1, duty: 1.5}"), "reference", "duty");
  expectConfigError(withYaml("reference", "{type: square, period: 1, frequency: 1}"), "reference.frequency", "unknown key");
  expectConfigError(withYaml("reference", "{type: sum_of_sines, components: []}"), "reference.components", "non-empty");
  expectConfigError(withYaml("reference", "{type: sum_of_sines, components: [{amplitude: 1}]}"),
                    "reference.components[0].frequency", "missing");
  expectConfigError(withYaml("reference", "{type: step, time: -1}"), "reference", "time");
  expectConfigError(withYaml("feedback_controller", "{type: parallel_pid, Kp: 1, Kd: 1, tau: 0}"), "feedback_controller", "tau");
  expectConfigError(withYaml("feedback_controller", "{type: parallel_pid, Kp: [1, 2]}"), "feedback_controller.Kp", "channels");
  expectConfigError(withYaml("feedback_controller", "{type: parallel_pid, Kp: 1, anti_windup: magic}"),
                    "feedback_controller.anti_windup", "unknown value");
  expectConfigError(withYaml("feedback_controller", "{type: parallel_pid, Kp: 1, Ki: 1, anti_windup_gain: 3}"),
                    "feedback_controller.anti_windup_gain", "back_calculation");
  expectConfigError(withYaml("feedback_controller", "{type: parallel_pid, Kp: 1, u_min: 1, u_max: 0}"), "feedback_controller",
                    "u_min");
  expectConfigError(withYaml("feedback_controller", "{type: pd, Kp: 1, Kd: 1, discretization: tustin}"),
                    "feedback_controller.discretization", "unknown value");
  expectConfigError(withYaml("feedback_controller", "{type: parallel_pid, Kp: 1, discretization: 1}"),
                    "feedback_controller.discretization", "unknown value");
  // plant.disturbance: one reference channel per plant input.
  expectConfigError(withYaml("plant", "{type: coupled_carts, disturbance: {type: constant, value: 1}}"),
                    "plant.disturbance", "2 inputs");
  expectConfigError(withYaml("plant", "{type: lti, tf: {num: [1], den: [1, 1]}, disturbance: {type: chirp}}"),
                    "plant.disturbance.type", "unknown reference type");
  // The disturbance observer.
  YAML::Node dob = base();
  dob["feedback_controller"] = YAML::Load("{type: parallel_pid, Kp: 20, disturbance_observer: {nominal: {num: [1], den: [1, 0, 0]}, cutoff: 40}}");
  EXPECT_NO_THROW(load(dob));
  dob["feedback_controller"]["disturbance_observer"]["cutoff"] = -1;
  expectConfigError(dob, "feedback_controller.disturbance_observer", "cutoff");
  dob["feedback_controller"]["disturbance_observer"]["cutoff"] = 40;
  dob["feedback_controller"]["disturbance_observer"]["order"] = 1;
  expectConfigError(dob, "feedback_controller.disturbance_observer", "order");
  dob["feedback_controller"]["disturbance_observer"].remove("order");
  dob["feedback_controller"]["disturbance_observer"]["nominal"] = YAML::Load("{num: [-1, 1], den: [1, 3, 2]}");
  expectConfigError(dob, "feedback_controller.disturbance_observer", "minimum phase");
  dob["feedback_controller"]["disturbance_observer"]["Q"] = 1;
  expectConfigError(dob, "feedback_controller.disturbance_observer.Q", "unknown key");
  // Scheduled parameter events are checked against the plant before the run.
  YAML::Node ev = withYaml("plant", "{type: model_car, model: linear}");
  ev["feedback_controller"] = YAML::Load("{type: pd, Kp: 0.1, Kd: 0.1}");
  ev["simulation"]["events"] = YAML::Load("[{t: 0.5, plant_parameter: v, value: -0.0}]");
  expectConfigError(ev, "simulation.events[0]", "plant.v");
  ev["simulation"]["events"] = YAML::Load("[{t: 0.5, plant_parameter: speed, value: 2}]");
  expectConfigError(ev, "simulation.events[0]", "speed");
}

// A block name registered twice (by two files) is not silently overwritten: its lookup fails,
// naming the clash.
TEST(ConfigErrors, DuplicateRegistrationFailsLoudly) {
  auto f = [](const ConfigNode& n) { return makePlant(ConfigNode(YAML::Load("{type: lti, tf: {num: [1], den: [1, 1]}}"), n.path())); };
  registerPlant("test_duplicate_plant", f);
  registerPlant("test_duplicate_plant", f);
  YAML::Node y = base();
  y["plant"] = YAML::Load("{type: test_duplicate_plant}");
  expectConfigError(y, "plant.type", "registered by two different blocks");
}

// Textbook Sec. 2.2.1, eq. (2.35), through the config layer: an LTI rigid body 1/(m s^2), no
// feedback (K = 0), plant.disturbance a constant force F: y(t) = F t^2/(2m) exactly (ZOH).
TEST(ConfigPlantDisturbance, ConstantForceThroughConfig) {
  YAML::Node y = base();
  y["plant"] = YAML::Load("{type: lti, tf: {num: [1], den: [2.0, 0, 0]}, disturbance: {type: constant, value: 0.6}}");
  y["feedback_controller"] = YAML::Load("{type: static_gain, K: 0}");
  y["compensator"] = YAML::Load("{law: fb_only}");
  const Experiment ex = load(y);
  Simulation sim = ex.makeSimulation();
  sim.run();
  const SignalHistory& h = sim.history("y");
  for (size_t k = 0; k < h.size(); k += 97) {
    const double t = k * 1e-3;
    ASSERT_NEAR(h.at(k, 0), 0.6 * t * t / (2 * 2.0), 1e-12) << "t=" << t;
  }
  // Per-channel disturbances on the carts, a step on cart 2 only.
  y["plant"] = YAML::Load("{type: coupled_carts, k: 0, d: 0, disturbance: {channels: [{type: constant, value: 0}, {type: step, amplitude: 0.3, time: 0.5005}]}}");
  y["reference"] = YAML::Load("{channels: [{type: constant}, {type: constant}]}");
  const Experiment ex2 = load(y);
  Simulation sim2 = ex2.makeSimulation();
  sim2.run();
  const SignalHistory& h2 = sim2.history("y");
  const size_t last = h2.size() - 1;
  const double t = last * 1e-3 - 0.501;  // the step acts from the period starting at 0.501
  EXPECT_NEAR(h2.at(last, 1), 0.3 * t * t / (2 * 0.3), 1e-12);
  EXPECT_NEAR(h2.at(last, 0), 0.0, 1e-15);
}

// The two-inertia system of textbook Sec. 2.2.1 through the config layer: the two_inertia plant
// (load side) driven by a constant force equals the lti plant of
// x2/F = (d s + k)/(s^2 [m1 m2 s^2 + (m1+m2) d s + (m1+m2) k]) (our correction of the garbled
// (2.53)-(2.54)) with the same input, at every sample.
TEST(ConfigPlants, TwoInertiaEqualsItsTransferFunction) {
  YAML::Node y = base();
  y["simulation"]["horizon"] = 2.0;
  y["feedback_controller"] = YAML::Load("{type: static_gain, K: 0}");
  y["compensator"] = YAML::Load("{law: fb_only}");
  y["plant"] = YAML::Load("{type: two_inertia, m1: 1.0, m2: 0.5, k: 200, d: 0.2, output: load, disturbance: {type: constant, value: 1.0}}");
  const Experiment a = load(y);
  Simulation sa = a.makeSimulation();
  sa.run();
  // m1 m2 = 0.5, (m1+m2) d = 0.3, (m1+m2) k = 300.
  y["plant"] = YAML::Load("{type: lti, tf: {num: [0.2, 200], den: [0.5, 0.3, 300, 0, 0]}, disturbance: {type: constant, value: 1.0}}");
  const Experiment b = load(y);
  Simulation sb = b.makeSimulation();
  sb.run();
  const SignalHistory &ha = sa.history("y"), &hb = sb.history("y");
  ASSERT_EQ(ha.size(), hb.size());
  double worst = 0.0, scale = 0.0;
  for (size_t k = 0; k < ha.size(); ++k) {
    worst = std::max(worst, std::abs(ha.at(k, 0) - hb.at(k, 0)));
    scale = std::max(scale, std::abs(hb.at(k, 0)));
  }
  EXPECT_GT(scale, 0.5);  // x2 ~ F t^2 / (2 (m1 + m2)) = 1.33 m at 2 s
  EXPECT_LT(worst, 1e-9 * scale);
  EXPECT_EQ(a.plant->parameterNames().size(), 4u);
}

// A DOB configured in YAML around a PD rejects a step input disturbance on the rigid body.
TEST(ConfigDisturbanceObserver, RejectsStepDisturbance) {
  YAML::Node y = base();
  y["simulation"]["horizon"] = 6.0;
  y["plant"] = YAML::Load("{type: lti, tf: {num: [1], den: [2.0, 0, 0]}, disturbance: {type: step, amplitude: 0.5, time: 1.0}}");
  y["reference"] = YAML::Load("{type: constant, value: 0.1}");
  y["compensator"] = YAML::Load("{law: fb_only}");
  y["simulation"]["metrics"] = YAML::Load("[{name: e_end, kind: max_abs, signal: e, from: 5.5}]");
  y["feedback_controller"] = YAML::Load("{type: parallel_pid, Kp: 20, Kd: 8, tau: 0.01}");
  const double without = run(y).metrics.at(0).second;
  y["feedback_controller"]["disturbance_observer"] = YAML::Load("{nominal: {num: [1], den: [1.6, 0, 0]}, cutoff: 40}");
  const Experiment ex = load(y);
  EXPECT_EQ(ex.controller->type(), "parallel_pid+dob");
  const double with_dob = run(y).metrics.at(0).second;
  EXPECT_NEAR(without, 0.5 / 20.0, 1e-3);
  EXPECT_LT(with_dob, 1e-2 * without);
}

// fel_sim: a bad key exits with code 2, names the key, and writes no output file.
TEST(FelSim, BadConfigExitsTwoAndWritesNothing) {
  const std::string dir = tempDir("bad");
  const std::string file = dir + "/bad.yaml";
  {
    std::ofstream f(file);
    f << kBase << "\n";
  }
  struct Case {
    std::string args, key;
  };
  const std::vector<Case> cases = {
      {"--set plant.tf.den=[0]", "plant.tf"},
      {"--set feedback_controller.gain=3", "feedback_controller.gain"},
      {"--set reference.type=m_sequence", "reference"},
      {"--set simulation.horizon=oops", "simulation.horizon"},
      {"--set compensator.prefilter=[1,0,4]", "compensator.prefilter"},
  };
  for (const auto& c : cases) {
    const std::string out_dir = dir + "/out";
    std::string msg;
    const int rc = runFelSim("run " + file + " --out " + out_dir + " " + c.args, &msg);
    EXPECT_EQ(rc, 2) << c.args << ": " << msg;
    EXPECT_NE(msg.find(c.key), std::string::npos) << c.args << ": " << msg;
    EXPECT_FALSE(exists(out_dir + "/trace.csv")) << c.args;
    EXPECT_FALSE(exists(out_dir + "/summary.json")) << c.args;
  }
  std::string msg;
  EXPECT_EQ(runFelSim("run " + dir + "/missing.yaml --out " + dir + "/out", &msg), 2) << msg;
  EXPECT_EQ(runFelSim("run " + file + " --out " + dir + "/out", &msg), 0) << msg;
  EXPECT_TRUE(exists(dir + "/out/trace.csv"));
  EXPECT_TRUE(exists(dir + "/out/summary.json"));
}

// Every experiment file in config/experiments/ runs through fel_sim (horizon shortened).
TEST(FelSim, RunsEveryExperimentFile) {
  const std::string exp_dir = std::string(FEL_SOURCE_DIR) + "/config/experiments";
  DIR* d = ::opendir(exp_dir.c_str());
  ASSERT_NE(d, nullptr) << exp_dir;
  std::vector<std::string> files;
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") files.push_back(n);
  }
  ::closedir(d);
  ASSERT_GE(files.size(), 3u);
  const std::string out = tempDir("all");
  for (const auto& f : files) {
    std::string msg;
    const int rc = runFelSim("run " + exp_dir + "/" + f + " --quiet --out " + out + "/" + f +
                                 " --set simulation.horizon=0.5", &msg);
    EXPECT_EQ(rc, 0) << f << ": " << msg;
    EXPECT_TRUE(exists(out + "/" + f + "/summary.json")) << f;
  }
}
