// SPDX-License-Identifier: BSD-3-Clause
// What the blocks say about themselves, for self-describing interfaces (the ROS plant/description
// topic, compensator/list_laws, summary.json): plant channel names and units, the laws' gains
// by YAML key, and metrics over an empty window reported as absent instead of 0.
#include <dirent.h>
#include <unistd.h>
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/summary.hpp"

using namespace fel;
using namespace fel::config;

namespace {

std::vector<std::string> experimentFiles() {
  const std::string dir = std::string(FEL_SOURCE_DIR) + "/config/experiments";
  std::vector<std::string> files;
  DIR* d = ::opendir(dir.c_str());
  if (!d) return files;
  while (dirent* e = ::readdir(d)) {
    const std::string n = e->d_name;
    if (n.size() > 5 && n.substr(n.size() - 5) == ".yaml") files.push_back(dir + "/" + n);
  }
  ::closedir(d);
  return files;
}

YAML::Node withLaws(const std::string& law, const std::string& laws) {
  return YAML::Load(std::string(R"(
simulation: {Ts: 0.001, horizon: 1.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, amplitude: 1.0, period: 5.0}
feedback_controller: {type: static_gain, K: 20}
compensator:
  prefilter: [1, 4, 4]
  law: )") + law + "\n  laws:\n" + laws);
}

}  // namespace

// Every plant of every experiment file names each of its channels once, with as many names as
// it has outputs, inputs and states.
TEST(PlantChannels, EveryExperimentPlantNamesEveryChannel) {
  const auto files = experimentFiles();
  ASSERT_GE(files.size(), 20u);
  ASSERT_EQ(::chdir(FEL_SOURCE_DIR), 0);  // weights_file paths are relative to the package
  for (const auto& f : files) {
    const YAML::Node y = YAML::LoadFile(f);
    const auto plant = makePlant(ConfigNode(y["plant"], "plant"));
    const auto out = plant->outputChannels(), in = plant->inputChannels(), st = plant->stateChannels();
    EXPECT_EQ(static_cast<int>(out.size()), plant->numOutputs()) << f;
    EXPECT_EQ(static_cast<int>(in.size()), plant->numInputs()) << f;
    EXPECT_EQ(static_cast<int>(st.size()), plant->numStates()) << f;
    for (const auto* v : {&out, &in, &st})
      for (size_t i = 0; i < v->size(); ++i) {
        EXPECT_FALSE((*v)[i].name.empty()) << f;
        for (size_t j = 0; j < i; ++j) EXPECT_NE((*v)[i].name, (*v)[j].name) << f;
      }
    // A plant with physical units gives every channel one; the generic lti has none.
    for (const auto& c : out) EXPECT_EQ(c.unit.empty(), plant->type() == "lti") << f << ": " << c.name;
  }
}

// The channel meaning the issue names: e[1] of the coupled carts is cart B (Noguchi Sec. 3.4.3,
// y = [y1, y2], forces u1 on A and u2 on B); Morita's servo has theta [rad] and a voltage [V].
TEST(PlantChannels, NamesAndUnitsOfThePhysicalPlants) {
  auto plantOf = [](const std::string& yaml) { return makePlant(ConfigNode(YAML::Load(yaml), "plant")); };
  const auto carts = plantOf("{type: coupled_carts}");
  ASSERT_EQ(carts->outputChannels().size(), 2u);
  EXPECT_EQ(carts->outputChannels()[1].name, "cart_B_position");
  EXPECT_EQ(carts->outputChannels()[1].unit, "m");
  EXPECT_EQ(carts->inputChannels()[0].name, "force_on_A");
  EXPECT_EQ(carts->inputChannels()[0].unit, "N");
  const auto servo = plantOf("{type: dc_servo}");
  EXPECT_EQ(servo->outputChannels()[0].name, "theta");
  EXPECT_EQ(servo->outputChannels()[0].unit, "rad");
  EXPECT_EQ(servo->inputChannels()[0].unit, "V");
  EXPECT_EQ(servo->stateChannels()[2].unit, "degC");
  // two_inertia: the output follows `output`.
  EXPECT_EQ(plantOf("{type: two_inertia}")->outputChannels()[0].name, "motor_position");
  EXPECT_EQ(plantOf("{type: two_inertia, output: load}")->outputChannels()[0].name, "load_position");
  const auto lti = plantOf("{type: lti, tf: {num: [1], den: [1, 7, 12]}}");
  EXPECT_EQ(lti->outputChannels()[0].name, "y0");
  EXPECT_EQ(lti->inputChannels()[0].name, "u0");
}

// gains() (core/tunable.hpp, the one gains API: live tuning, replay, compensator/list_laws):
// the names are exactly the law's YAML keys and the values those configured; they follow the
// gain type (fixed: alpha; variable: sigma; forgetting: sigma, lambda).
namespace {
std::map<std::string, double> gainMap(const LearningLaw& law) {
  std::map<std::string, double> m;
  for (const TunableGain& g : law.gains()) EXPECT_TRUE(m.emplace(g.name, g.value).second) << g.name;
  return m;
}
}  // namespace

TEST(LawGains, LinearLawsReportTheirGainByKey) {
  const Experiment ex = loadExperiment(withLaws("pit_fel", R"(
    fb_only: {}
    pit_fel: {alpha: 3.0, f: [1]}
    pit_fel_improved: {gain: forgetting, sigma: 5.0e4, lambda: 0.25, f: [1]}
    vfel: {gain: variable, sigma: 1.0e3, f: [1]}
)"), "gains");
  Compensator c = ex.compensator;
  EXPECT_TRUE(gainMap(c.law("fb_only")).empty());
  EXPECT_EQ(gainMap(c.law("pit_fel")), (std::map<std::string, double>{{"alpha", 3.0}}));
  EXPECT_EQ(gainMap(c.law("pit_fel_improved")), (std::map<std::string, double>{{"sigma", 5e4}, {"lambda", 0.25}}));
  EXPECT_EQ(gainMap(c.law("vfel")), (std::map<std::string, double>{{"sigma", 1e3}}));
}

TEST(LawGains, NeuralLawsReportTheirLearningRates) {
  YAML::Node y = YAML::Load(R"(
simulation: {Ts: 0.001, horizon: 1.0}
plant: {type: dc_servo}
reference: {type: sine, amplitude: 1.0, period: 1.0}
feedback_controller: {type: pole_placement_pid, K_t: 0.0181, R: 12.4, J: 4.5e-7, alpha: 0.05, zeta: 1.0, omega_n: 700.0}
compensator:
  law: nn_online
  laws:
    fb_only: {use_prefilter: false}
    nn_online: {hidden: 4, eta: 0.004, alpha: 0.001}
    nn_integrated: {hidden: 4, eta: 0.002, alpha: 0.0005, epsilon: 1.0e-6, n_epsilon: 7}
)");
  Experiment ex;
  try {
    ex = loadExperiment(y, "gains");
  } catch (const ConfigError& e) {
    FAIL() << e.what();
  }
  Compensator c = ex.compensator;
  EXPECT_EQ(gainMap(c.law("nn_online")), (std::map<std::string, double>{{"eta", 0.004}, {"alpha", 0.001}}));
  EXPECT_EQ(gainMap(c.law("nn_integrated")),
            (std::map<std::string, double>{{"eta", 0.002}, {"alpha", 0.0005}, {"epsilon", 1e-6}, {"n_epsilon", 7.0}}));
}

// A metric whose window lies outside the run is absent (NaN + note), never 0; a diverged run's
// metrics are +inf; a window inside the run is evaluated as before.
TEST(RunMetrics, EmptyWindowIsAbsentWithANote) {
  SignalHistory h(1, 0.001);
  for (int k = 0; k < 5000; ++k) h.push(Vec::Constant(1, 0.5));  // a 5-s run
  MetricSpec last20{"rms_e_last20s", MetricSpec::Kind::kRms, "e", -1, 380.0, -1.0, 0.0};
  std::string note;
  EXPECT_TRUE(std::isnan(runMetric(h, last20, 400.0, false, note)));
  EXPECT_NE(note.find("[380, 400)"), std::string::npos) << note;
  EXPECT_NE(note.find("[0, 5)"), std::string::npos) << note;
  EXPECT_EQ(h.evaluate(last20, 400.0), 0.0);  // what was reported before: a perfect 0
  EXPECT_TRUE(std::isinf(runMetric(h, last20, 400.0, true, note)));
  EXPECT_TRUE(note.empty());
  MetricSpec all{"rms_e", MetricSpec::Kind::kRms, "e", -1, 0.0, -1.0, 0.0};
  EXPECT_DOUBLE_EQ(runMetric(h, all, 5.0, false, note), 0.5);
  EXPECT_TRUE(note.empty());
  // Partly outside: evaluated on the samples there are.
  MetricSpec tail{"rms_tail", MetricSpec::Kind::kRms, "e", -1, 4.0, 10.0, 0.0};
  EXPECT_DOUBLE_EQ(runMetric(h, tail, 5.0, false, note), 0.5);
}

// fel_sim's summary (and the recorder's, the same function): null with the note beside it.
TEST(RunMetrics, SummaryWritesAnAbsentMetricAsNull) {
  Experiment ex = loadExperiment(YAML::Load(R"(
simulation:
  Ts: 0.001
  horizon: 0.5
  metrics:
    - {name: l2_e, kind: l2, signal: e}
    - {name: rms_e_last20s, kind: rms, signal: e, from: 60.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, amplitude: 1.0, period: 5.0}
feedback_controller: {type: static_gain, K: 20}
compensator: {prefilter: [1, 4, 4], law: fb_only}
)"),
                                 "absent");
  Simulation sim = ex.makeSimulation();
  const SimulationResult r = sim.run();
  const auto j = summaryJson("absent", r, ex.yaml, 0.0);
  EXPECT_TRUE(j["metrics"]["rms_e_last20s"].is_null()) << j["metrics"].dump();
  EXPECT_GT(j["metrics"]["l2_e"].get<double>(), 0.0);
  EXPECT_NE(j["metric_notes"]["rms_e_last20s"].get<std::string>().find("no sample"), std::string::npos);
  EXPECT_FALSE(j["metric_notes"].contains("l2_e"));
}
