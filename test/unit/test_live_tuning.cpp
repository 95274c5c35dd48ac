// SPDX-License-Identifier: BSD-3-Clause
// Run-time gains (LearningLaw / FeedbackController gains() and setGain()) and the two event
// kinds that schedule them (simulation.events law_parameter, controller_parameter): the ranges
// are the blocks' own validation, a refused value changes nothing, and an event at t = 0 gives
// the run configured with that gain bit for bit (what lets a live-tuned ROS run be replayed).
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/core/controllers/parallel_pid.hpp"
#include "feedback_error_learning/core/controllers/pid.hpp"

using namespace fel;
using namespace fel::config;

namespace {

const char* kBase = R"(
simulation: {Ts: 0.001, horizon: 2.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, amplitude: 1.0, period: 5.0}
feedback_controller: {type: static_gain, K: 20}
compensator:
  prefilter: [1, 4, 4]
  law: pit_fel
  laws:
    pit_fel: {alpha: 3.0, f: [1]}
    pit_fel_improved: {gain: forgetting, sigma: 1.0e3, lambda: 0.1, f: [1]}
)";

YAML::Node base() { return YAML::Load(kBase); }

const TunableGain* find(const std::vector<TunableGain>& g, const std::string& name) {
  for (const auto& x : g)
    if (x.name == name) return &x;
  return nullptr;
}

// The whole trace (every signal of every step) of an experiment.
std::vector<StepSignals> trace(const YAML::Node& y) {
  const Experiment ex = loadExperiment(y, "test");
  Simulation sim = ex.makeSimulation();
  std::vector<StepSignals> rows;
  sim.run([&](const StepSignals& s) { rows.push_back(s); });
  return rows;
}

double maxDiff(const std::vector<StepSignals>& a, const std::vector<StepSignals>& b) {
  EXPECT_EQ(a.size(), b.size());
  double d = 0.0;
  for (size_t k = 0; k < std::min(a.size(), b.size()); ++k) {
    d = std::max(d, (a[k].y - b[k].y).cwiseAbs().maxCoeff());
    d = std::max(d, (a[k].u - b[k].u).cwiseAbs().maxCoeff());
    d = std::max(d, (a[k].u_ff - b[k].u_ff).cwiseAbs().maxCoeff());
  }
  return d;
}

void expectConfigError(const YAML::Node& y, const std::string& path, const std::string& fragment) {
  try {
    loadExperiment(y, "test");
    ADD_FAILURE() << "expected a ConfigError at " << path;
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    EXPECT_EQ(w.rfind(path, 0), 0u) << w;
    EXPECT_NE(w.find(fragment), std::string::npos) << w;
  }
}

}  // namespace

TEST(LiveTuning, LinearLawGainsFollowTheGainType) {
  Experiment ex = loadExperiment(base(), "test");
  LearningLaw& pit = ex.compensator.law("pit_fel");
  const auto g = pit.gains();
  ASSERT_EQ(g.size(), 1u);
  EXPECT_EQ(g[0].name, "alpha");
  EXPECT_EQ(g[0].value, 3.0);
  EXPECT_FALSE(g[0].range.contains(0.0));  // alpha > 0, the law's own rule
  EXPECT_TRUE(g[0].range.contains(1e-9));
  pit.setGain("alpha", 7.5);
  EXPECT_EQ(pit.gains()[0].value, 7.5);
  // Refused: the value and the key are named, nothing changes.
  try {
    pit.setGain("alpha", -1.0);
    ADD_FAILURE() << "alpha = -1 accepted";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "alpha");
    EXPECT_NE(std::string(e.what()).find("must be > 0"), std::string::npos) << e.what();
  }
  EXPECT_EQ(pit.gains()[0].value, 7.5);
  EXPECT_THROW(pit.setGain("sigma", 10.0), Error);  // a fixed gain has no sigma
  EXPECT_THROW(pit.setGain("alpha", std::nan("")), Error);

  LearningLaw& imp = ex.compensator.law("pit_fel_improved");
  ASSERT_NE(find(imp.gains(), "lambda"), nullptr);
  ASSERT_NE(find(imp.gains(), "sigma"), nullptr);
  EXPECT_EQ(find(imp.gains(), "alpha"), nullptr);
  imp.setGain("lambda", 0.0);  // lambda >= 0
  EXPECT_EQ(find(imp.gains(), "lambda")->value, 0.0);
  EXPECT_THROW(imp.setGain("lambda", -0.1), Error);
  EXPECT_EQ(find(imp.gains(), "lambda")->value, 0.0);
  EXPECT_TRUE(ex.compensator.law("fb_only").gains().empty());
  EXPECT_THROW(ex.compensator.law("fb_only").setGain("alpha", 1.0), Error);
}

TEST(LiveTuning, NeuralLawGainsUseTheLawsRanges) {
  YAML::Node y = base();
  y["plant"] = YAML::Load("{type: dc_servo}");
  y["feedback_controller"] = YAML::Load("{type: pid, Kp: 1.0, Ki: 0.1, Kd: 0.01}");
  y["compensator"] = YAML::Load("{law: nn_integrated, laws: {nn_online: {}, nn_integrated: {}, nn_cascade: {}}}");
  Experiment ex = loadExperiment(y, "test");
  LearningLaw& on = ex.compensator.law("nn_online");
  EXPECT_NE(find(on.gains(), "eta"), nullptr);
  EXPECT_NE(find(on.gains(), "alpha"), nullptr);
  EXPECT_EQ(find(on.gains(), "n_epsilon"), nullptr);  // online learns every sample
  LearningLaw& in = ex.compensator.law("nn_integrated");
  in.setGain("n_epsilon", 3.0);
  EXPECT_EQ(find(in.gains(), "n_epsilon")->value, 3.0);
  EXPECT_THROW(in.setGain("n_epsilon", 2.5), Error);  // whole numbers
  EXPECT_THROW(in.setGain("n_epsilon", 0.0), Error);
  EXPECT_THROW(in.setGain("alpha", 1.0), Error);      // momentum in [0, 1)
  EXPECT_EQ(find(in.gains(), "n_epsilon")->value, 3.0);
  LearningLaw& c = ex.compensator.law("nn_cascade");
  c.setGain("nn2.eta", 0.01);
  EXPECT_EQ(find(c.gains(), "nn2.eta")->value, 0.01);
  try {
    c.setGain("nn1.alpha", 2.0);
    ADD_FAILURE();
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "nn1.alpha");
  }
  EXPECT_THROW(c.setGain("nn2.n_epsilon", 2.0), Error);  // NN2 learns online
}

TEST(LiveTuning, ControllerGains) {
  PidController::Params pp;
  pp.gains = {1.0, 2.0, 3.0};
  PidController pid(pp, 1e-3);
  pid.setGain("Ki", 5.0);
  EXPECT_EQ(pid.params().gains.Ki, 5.0);
  EXPECT_THROW(pid.setGain("Kx", 1.0), Error);
  EXPECT_THROW(pid.setGain("Kp", INFINITY), Error);
  EXPECT_EQ(pid.params().gains.Kp, 1.0);

  ParallelPid::Params p2;
  p2.Kp = Vec::Constant(2, 1.0);
  p2.Ki = Vec::Constant(2, 0.5);
  p2.Kd = Vec::Zero(2);
  ParallelPid ppid(p2, 1e-3);
  ASSERT_NE(find(ppid.gains(), "Kp[1]"), nullptr);
  ppid.setGain("Kp[1]", 4.0);
  EXPECT_EQ(ppid.params().Kp(1), 4.0);
  EXPECT_EQ(ppid.params().Kp(0), 1.0);
  EXPECT_THROW(ppid.setGain("Kp[2]", 1.0), Error);
  EXPECT_THROW(ppid.setGain("Kp", 1.0), Error);  // two channels: Kp[i]
  // A derivative gain needs tau > 0: the controller's own rule refuses it (tau = 0 here).
  p2.tau = 0.0;
  ParallelPid pz(p2, 1e-3);
  EXPECT_THROW(pz.setGain("Kd[0]", 1.0), Error);
  EXPECT_EQ(pz.params().Kd(0), 0.0);
}

TEST(LiveTuning, LawParameterEventAtZeroEqualsTheConfiguredGain) {
  YAML::Node tuned = base();
  tuned["simulation"]["events"] = YAML::Load("[{t: 0, law_parameter: {law: pit_fel, name: alpha, value: 10}}]");
  YAML::Node configured = base();
  configured["compensator"]["laws"]["pit_fel"]["alpha"] = 10.0;
  EXPECT_EQ(maxDiff(trace(tuned), trace(configured)), 0.0);
  // ... and it is not a no-op: alpha = 3 gives another trace.
  EXPECT_GT(maxDiff(trace(tuned), trace(base())), 1e-6);
}

TEST(LiveTuning, LawParameterEventActsFromItsStep) {
  YAML::Node tuned = base();
  tuned["simulation"]["events"] = YAML::Load("[{t: 1.0, law_parameter: {law: pit_fel, name: alpha, value: 30}}]");
  const auto a = trace(tuned), b = trace(base());
  // Step 1000 uses the new alpha in its update, so the outputs differ from step 1001 on.
  for (size_t k = 0; k <= 1000; ++k) ASSERT_EQ((a[k].u - b[k].u).cwiseAbs().maxCoeff(), 0.0) << k;
  EXPECT_GT((a[1001].u_ff - b[1001].u_ff).cwiseAbs().maxCoeff(), 0.0);
}

TEST(LiveTuning, ControllerParameterEventAtZeroEqualsTheConfiguredGain) {
  YAML::Node tuned = base();
  tuned["simulation"]["events"] = YAML::Load("[{t: 0, controller_parameter: K, value: 12}]");
  YAML::Node configured = base();
  configured["feedback_controller"]["K"] = 12.0;
  EXPECT_EQ(maxDiff(trace(tuned), trace(configured)), 0.0);
  EXPECT_GT(maxDiff(trace(tuned), trace(base())), 1e-6);
}

TEST(LiveTuning, BadTuningEventsNameTheirPath) {
  YAML::Node y = base();
  y["simulation"]["events"] = YAML::Load("[{t: 1, law_parameter: {law: vfel, name: alpha, value: 1}}]");
  expectConfigError(y, "simulation.events[0].law_parameter.law", "not configured");
  y["simulation"]["events"] = YAML::Load("[{t: 1, law_parameter: {law: pit_fel, name: alpha, value: 0}}]");
  expectConfigError(y, "simulation.events[0].law_parameter.alpha", "must be > 0");
  y["simulation"]["events"] = YAML::Load("[{t: 1, law_parameter: {law: pit_fel, name: eta, value: 1}}]");
  expectConfigError(y, "simulation.events[0].law_parameter.eta", "no run-time gain");
  y["simulation"]["events"] = YAML::Load("[{t: 1, law_parameter: {law: pit_fel, name: alpha}}]");
  expectConfigError(y, "simulation.events[0].law_parameter.value", "");
  y["simulation"]["events"] = YAML::Load("[{t: 1, controller_parameter: Kp, value: 1}]");
  expectConfigError(y, "simulation.events[0].Kp", "static_gain");
  y["simulation"]["events"] = YAML::Load("[{t: 1, controller_parameter: K, value: 1, law: pit_fel}]");
  expectConfigError(y, "simulation.events[0]", "exactly one of");
}

TEST(LiveTuning, EventYamlReadsBackAsTheSameEvent) {
  // The recorder writes a live change with eventYaml; fel_sim must read back the same event at
  // the same step (t = k Ts exactly, through "%.17g").
  std::vector<ScheduledEvent> evs(4);
  evs[0].kind = ScheduledEvent::Kind::kLawParameter;
  evs[0].law = "pit_fel";
  evs[0].name = "alpha";
  evs[0].value = 0.1 + 0.2;  // not a short decimal
  evs[0].t = 1237 * 1e-3;
  evs[1].kind = ScheduledEvent::Kind::kControllerParameter;
  evs[1].name = "K";
  evs[1].value = 25.0;
  evs[1].t = 1999 * 1e-3;
  evs[2].kind = ScheduledEvent::Kind::kSwitchLaw;
  evs[2].name = "pit_fel_improved";
  evs[2].reset = true;
  evs[2].t = 1500 * 1e-3;
  evs[3].kind = ScheduledEvent::Kind::kLearningEnabled;
  evs[3].value = 0.0;
  evs[3].t = 3 * 1e-3;
  YAML::Node y = base();
  for (const auto& e : evs) y["simulation"]["events"].push_back(eventYaml(e, "dynamic_reconfigure"));
  const Experiment ex = loadExperiment(YAML::Load(YAML::Dump(y)), "test");
  ASSERT_EQ(ex.sim.events.size(), evs.size());
  for (size_t i = 0; i < evs.size(); ++i) {
    const ScheduledEvent& a = ex.sim.events[i];
    EXPECT_EQ(a.kind, evs[i].kind) << i;
    EXPECT_EQ(std::llround(a.t / 1e-3), std::llround(evs[i].t / 1e-3)) << i;
    EXPECT_EQ(a.value, evs[i].value) << i;
    EXPECT_EQ(a.name, evs[i].name) << i;
    EXPECT_EQ(a.law, evs[i].law) << i;
    EXPECT_EQ(a.reset, evs[i].reset) << i;
  }
}
