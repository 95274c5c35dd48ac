// SPDX-License-Identifier: BSD-3-Clause
// The divergence guard of the compensator (issue #11, item 2): bounds on Theta, u_ff and the
// learning error; a trip freezes learning, rolls the parameters back to the last good
// checkpoint, puts u_ff at the law's safe value (the FB-only loop) and is recorded; enabling
// learning or a reset resumes. Each test prints its figures.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <set>
#include <utility>
#include <vector>

#include "allocation_count.hpp"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/guard.hpp"
#include "feedback_error_learning/core/laws/fb_only.hpp"
#include "feedback_error_learning/core/laws/linear/linear_fel_law.hpp"
#include "feedback_error_learning/core/laws/neural/nn_cascade.hpp"
#include "feedback_error_learning/core/laws/neural/per_joint_nn.hpp"

using namespace fel;

namespace {

std::string src(const std::string& rel) { return std::string(FEL_SOURCE_DIR) + "/" + rel; }

/// noguchi_3_3_alpha3 (Noguchi Sec. 3.3: PIT-FEL, P = 1/(s^2+7s+12), K = 20) with overrides.
config::Experiment alpha3(const std::vector<std::string>& sets, double horizon = 20.0) {
  YAML::Node y = config::loadYamlFile(src("config/experiments/noguchi_3_3_alpha3.yaml"));
  y["simulation"]["horizon"] = horizon;
  y["simulation"]["metrics"] = YAML::Node(YAML::NodeType::Sequence);
  for (const auto& s : sets) config::applyOverride(y, s);
  return config::loadExperiment(y, "guard");
}

struct GuardRun {
  SimulationResult r;
  std::vector<StepSignals> steps;
  std::vector<GuardTrip> trips;
};

GuardRun runGuarded(const config::Experiment& ex) {
  GuardRun out;
  Simulation sim = ex.makeSimulation();
  out.r = sim.run([&](const StepSignals& s) { out.steps.push_back(s); });
  out.trips = sim.compensator().guard().trips();
  return out;
}

double rmsE(const GuardRun& r, double from, double to) {
  double s = 0.0;
  int n = 0;
  for (const auto& st : r.steps)
    if (st.t >= from && st.t < to) {
      s += st.e.squaredNorm();
      ++n;
    }
  return n ? std::sqrt(s / n) : std::numeric_limits<double>::quiet_NaN();
}

/// A law whose u_ff turns NaN from step `bad` on (what a broken law would give).
class NanLaw : public LearningLaw {
 public:
  explicit NanLaw(int bad) : bad_(bad) {}
  std::string id() const override { return "nan_law"; }
  int numChannels() const override { return 1; }
  int numInputs() const override { return 1; }
  void outputInto(const LawInput& in, LawOutput& o) const override {
    o.fb_reference = in.w;
    o.fb_reference_dot.resize(0);
    o.u_ff = Vec::Constant(1, k_ >= bad_ ? std::nan("") : 0.5);
  }
  void update(const LawInput&, const LawOutput&, const LawFeedback&, double) override { ++k_; }
  void reset() override {}
  std::unique_ptr<LearningLaw> clone() const override { return std::make_unique<NanLaw>(*this); }

 private:
  int bad_;
  int k_ = 0;
};

/// Bit for bit the same blocks (names, shapes, every entry); the first difference otherwise.
std::string differs(const std::map<std::string, Mat>& a, const std::map<std::string, Mat>& b) {
  if (a.size() != b.size()) return std::to_string(a.size()) + " blocks against " + std::to_string(b.size());
  for (auto i = a.begin(), j = b.begin(); i != a.end(); ++i, ++j) {
    if (i->first != j->first) return "block " + i->first + " against " + j->first;
    if (i->second.rows() != j->second.rows() || i->second.cols() != j->second.cols()) return i->first + ": shape";
    for (Eigen::Index k = 0; k < i->second.size(); ++k)
      if (std::memcmp(i->second.data() + k, j->second.data() + k, sizeof(double)) != 0)
        return i->first + ": entry " + std::to_string(k);
  }
  return std::string();
}

/// Runs `body` in the package directory (weights_file paths are relative to it).
struct InPackageDir {
  std::filesystem::path old = std::filesystem::current_path();
  InPackageDir() { std::filesystem::current_path(FEL_SOURCE_DIR); }
  ~InPackageDir() { std::filesystem::current_path(old); }
};

}  // namespace

TEST(LearningGuard, BoundsAreCheckedAndNamed) {
  GuardParams p;
  p.defaults.theta = 0.0;
  try {
    p.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_EQ(e.key(), "theta_bound");
  }
  YAML::Node y = YAML::Load("{u_ff_bound: 5, laws: {pit_fel: {epsilon_bound: -1}}}");
  try {
    config::parseGuard(config::ConfigNode(y, "compensator.guard"));
    FAIL() << "no error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("compensator.guard.laws.pit_fel.epsilon_bound"), std::string::npos)
        << e.what();
  }
  y = YAML::Load("{u_ff_bound: 5, theta_bound: 1e300, laws: {pit_fel: {epsilon_bound: 7}}}");
  const GuardParams g = config::parseGuard(config::ConfigNode(y, "compensator.guard"));
  EXPECT_EQ(g.boundsFor("pit_fel").epsilon, 7.0);
  EXPECT_EQ(g.boundsFor("pit_fel").u_ff, 5.0);  // the section's, not the built-in default
  EXPECT_EQ(g.boundsFor("vfel").theta, 1e300);
  EXPECT_THROW(config::parseGuard(config::ConfigNode(YAML::Load("{bound: 1}"), "compensator.guard")),
               std::exception);
}

TEST(LearningGuard, AlphaFarTooHighFromTheYamlTripsAndTheLoopReturnsToFeedbackOnly) {
  // Noguchi Sec. 3.3 set-up with alpha = 1e5 instead of 3: without the guard the run diverges.
  const GuardRun off = runGuarded(alpha3({"compensator.laws.pit_fel.alpha=1e5", "compensator.guard.enabled=false"}));
  const GuardRun on = runGuarded(alpha3({"compensator.laws.pit_fel.alpha=1e5"}));
  const GuardRun fb = runGuarded(alpha3({"compensator.law=fb_only"}));
  ASSERT_EQ(on.trips.size(), 1u);
  const GuardTrip& t = on.trips[0];
  const double e_on = rmsE(on, 10.0, 20.0), e_fb = rmsE(fb, 10.0, 20.0);
  std::printf("alpha = 1e5: unguarded %s at t = %.3f s; guarded: trip at step %llu (t = %.3f s): %s; "
              "rms e [10, 20) s = %.6g, FB only %.6g (ratio %.4f)\n",
              off.r.diverged ? "DIVERGED" : "ran", off.r.diverged_at, t.step, t.t, t.cause.c_str(), e_on, e_fb,
              e_on / e_fb);
  EXPECT_TRUE(off.r.diverged);
  EXPECT_FALSE(on.r.diverged);
  EXPECT_EQ(t.law, "pit_fel");
  // From the trip on, u_ff is the safe 0 and fb_reference is w (the FB-only loop's signals).
  for (const auto& s : on.steps)
    if (s.k > t.step) {
      ASSERT_EQ(s.u_ff(0), 0.0) << "step " << s.k;
      ASSERT_EQ(s.fb_reference(0), s.w(0)) << "step " << s.k;
    }
  EXPECT_LT(std::abs(e_on / e_fb - 1.0), 0.10);
  EXPECT_FALSE(on.r.final_status.learning_enabled);
  EXPECT_LE(on.r.final_status.theta.cwiseAbs().maxCoeff(), GuardParams().defaults.theta);
}

TEST(LearningGuard, TripRollsBackToTheLastGoodCheckpointAndEnablingResumes) {
  config::Experiment ex = alpha3({}, 6.0);
  Simulation sim = ex.makeSimulation();
  for (int k = 0; k < 3000; ++k) sim.stepOnce();  // learning as usual (alpha = 3)
  const Mat good = sim.compensator().active().parameters().at("theta");
  // checkpoints at 2000 and 3000 updates: a trip now restores the older, at 2000.
  Simulation probe = ex.makeSimulation();
  for (int k = 0; k < 2000; ++k) probe.stepOnce();
  const Mat at2000 = probe.compensator().active().parameters().at("theta");
  // load_parameters with Theta = 1e300 (the case) is refused by the next update's test.
  sim.compensator().active().setParameters({{"theta", Mat::Constant(good.rows(), good.cols(), 1e300)}});
  sim.stepOnce();
  ASSERT_TRUE(sim.compensator().guardTripped());
  const Mat back = sim.compensator().active().parameters().at("theta");
  std::printf("Theta = 1e300 loaded at step 3000: trip at step %llu: %s; rolled back to |theta| = %.6g "
              "(checkpoint of step 2000: %.6g; at the trip's load %.6g)\n",
              sim.compensator().guard().trips().back().step, sim.compensator().guard().cause().c_str(),
              back.norm(), at2000.norm(), good.norm());
  EXPECT_EQ((back - at2000).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_FALSE(sim.compensator().learningEnabled());
  for (int k = 0; k < 100; ++k) sim.stepOnce();
  EXPECT_EQ((sim.compensator().active().parameters().at("theta") - at2000).cwiseAbs().maxCoeff(), 0.0)
      << "frozen while tripped";
  EXPECT_EQ(sim.last().u_ff(0), 0.0);
  // set_learning_enabled(true) resumes from the rolled-back parameters.
  sim.applyEvent({0.0, ScheduledEvent::Kind::kLearningEnabled, "", 1.0});
  EXPECT_FALSE(sim.compensator().guardTripped());
  sim.stepOnce();
  EXPECT_NE(sim.last().u_ff(0), 0.0);
  EXPECT_NE((sim.compensator().active().parameters().at("theta") - at2000).cwiseAbs().maxCoeff(), 0.0);
  // ... and reset_law of the active law resumes too, from the initial parameters.
  sim.compensator().active().setParameters({{"theta", Mat::Constant(good.rows(), good.cols(), 1e300)}});
  sim.stepOnce();
  ASSERT_TRUE(sim.compensator().guardTripped());
  sim.applyEvent({0.0, ScheduledEvent::Kind::kResetLaw, "pit_fel", 0.0});
  EXPECT_FALSE(sim.compensator().guardTripped());
  EXPECT_EQ(sim.compensator().guard().trips().size(), 2u);
}

TEST(LearningGuard, SwitchMidRunToADivergingLawTripsAndRollsBackToItsStart) {
  // As set_learning_law mid-run: fel_gradient configured with alpha = 1e5, switched to at 2 s.
  const GuardRun r = runGuarded(alpha3({"compensator.laws.fel_gradient.alpha=1e5",
                            "simulation.events=[{t: 2.0, law: fel_gradient}]"}, 12.0));
  const GuardRun fb = runGuarded(alpha3({"compensator.law=fb_only"}, 12.0));
  ASSERT_EQ(r.trips.size(), 1u);
  const double e = rmsE(r, 8.0, 12.0), e_fb = rmsE(fb, 8.0, 12.0);
  std::printf("switch to fel_gradient (alpha = 1e5) at step 2000: trip at step %llu (%s); rms e [8, 12) s "
              "= %.6g, FB only %.6g (ratio %.4f); final |theta| = %.3g\n",
              r.trips[0].step, r.trips[0].cause.c_str(), e, e_fb, e / e_fb, r.r.final_status.theta.norm());
  EXPECT_EQ(r.trips[0].law, "fel_gradient");
  EXPECT_GE(r.trips[0].step, 2000u);
  EXPECT_FALSE(r.r.diverged);
  EXPECT_EQ(r.r.final_status.theta.cwiseAbs().maxCoeff(), 0.0);  // its parameters at the switch
  EXPECT_LT(std::abs(e / e_fb - 1.0), 0.10);
}

TEST(LearningGuard, NonFiniteFeedforwardNeverReachesThePlant) {
  Prefilter::Params pp;
  pp.L = {Polynomial({1.0, 4.0, 4.0})};
  Compensator c(Prefilter(pp, 1e-3), 1);
  c.addLaw(std::make_unique<NanLaw>(10));
  c.addLaw(std::make_unique<FbOnlyLaw>(1, 1));
  c.activate("nan_law");
  ReferenceSample ref;
  ref.r = Vec::Ones(1);
  ref.r_dot = ref.r_ddot = Vec::Zero(1);
  int zeros = 0;
  for (int k = 0; k < 20; ++k) {
    LawInput in = c.input(k * 1e-3, ref);
    LawOutput out = c.output(in);
    ASSERT_TRUE(out.u_ff.allFinite()) << "step " << k;
    if (k >= 10) zeros += out.u_ff(0) == 0.0;
    c.update(in, out, LawFeedback{Vec::Zero(1), Vec::Zero(1), out.u_ff, Vec::Zero(1)}, 1e-3);
  }
  ASSERT_EQ(c.guard().trips().size(), 1u);
  std::printf("NaN u_ff from step 10: trip at step %llu (%s); %d of 10 outputs at the safe 0\n",
              c.guard().trips()[0].step, c.guard().trips()[0].cause.c_str(), zeros);
  EXPECT_EQ(c.guard().trips()[0].step, 10u);
  EXPECT_EQ(zeros, 10);
  // Disabled, the NaN goes through (what the test guards against).
  GuardParams off;
  off.enabled = false;
  c.setGuard(off);
  c.setLearningEnabled(true);
  LawInput in = c.input(0.02, ref);
  EXPECT_FALSE(c.output(in).u_ff.allFinite());
}

TEST(LearningGuard, DefaultBoundsNeverTripOnTheShippedExperimentsAndChangeNoNumber) {
  // Every experiment file, guard on (the default) vs off: bit-identical signals and metrics, no
  // trip; prints the largest value seen against each bound. The first 10 s of each (the whole
  // horizons take 300 s here; doc/failure_behaviour.md has the command that checks them).
  struct Cwd {  // weights_file paths are relative to the package; restored afterwards
    std::filesystem::path old = std::filesystem::current_path();
    Cwd() { std::filesystem::current_path(FEL_SOURCE_DIR); }
    ~Cwd() { std::filesystem::current_path(old); }
  } cwd;
  const GuardBounds b = GuardParams().defaults;
  double worst = 0.0;
  std::string worst_what;
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(src("config/experiments"))) {
    if (e.path().extension() != ".yaml") continue;
    YAML::Node y = config::loadYamlFile(e.path().string());
    if (y["simulation"]["horizon"].as<double>() > 10.0) {
      y["simulation"]["horizon"] = 10.0;
      y["simulation"].remove("metrics");  // windows beyond 10 s
    }
    const config::Experiment on = config::loadExperiment(y, "on");
    config::applyOverride(y, "compensator.guard.enabled=false");
    const config::Experiment off = config::loadExperiment(y, "off");
    Simulation a = on.makeSimulation(), c = off.makeSimulation();
    unsigned long long differ = 0;
    const SimulationResult ra = a.run([&](const StepSignals&) {
      c.stepOnce();
      const StepSignals& t = c.last();
      const StepSignals& s = a.last();
      differ += !(s.y == t.y && s.u == t.u && s.u_ff == t.u_ff && s.fb_reference == t.fb_reference);
    });
    const SimulationResult rc = c.result();
    const LearningGuard& g = a.compensator().guard();
    const double rt = g.maxTheta() / b.theta, ru = g.maxUff() / b.u_ff, re = g.maxEpsilon() / b.epsilon;
    std::printf("%-34s %7llu steps: max |theta| %-10.4g |u_ff| %-10.4g |eps| %-10.4g (of bounds: %.1e %.1e %.1e) "
                "trips %zu, differing steps %llu\n",
                e.path().stem().c_str(), ra.steps, g.maxTheta(), g.maxUff(), g.maxEpsilon(), rt, ru, re,
                g.trips().size(), differ);
    for (const auto& w : {std::make_pair(rt, "theta"), std::make_pair(ru, "u_ff"), std::make_pair(re, "epsilon")})
      if (w.first > worst) {
        worst = w.first;
        worst_what = e.path().stem().string() + " " + w.second;
      }
    EXPECT_TRUE(g.trips().empty()) << e.path().stem();
    EXPECT_EQ(differ, 0u) << e.path().stem();
    EXPECT_EQ(ra.steps, rc.steps) << e.path().stem();
    ASSERT_EQ(ra.metrics.size(), rc.metrics.size());
    for (size_t i = 0; i < ra.metrics.size(); ++i)
      EXPECT_TRUE(ra.metrics[i].second == rc.metrics[i].second ||
                  (std::isnan(ra.metrics[i].second) && std::isnan(rc.metrics[i].second)))
          << e.path().stem() << " " << ra.metrics[i].first;
    ++files;
  }
  std::printf("%d experiments; the largest value against its bound: %.2e (%s)\n", files, worst, worst_what.c_str());
  EXPECT_GT(files, 20);
  EXPECT_LT(worst, 0.1);  // a decade of margin at least
}

// Issue #12: the guard's periodic checkpoint copies the parameter blocks in place. For every
// law with parameters in every experiment file (its configured laws, the active one after 300
// learning steps), and the per-joint NN law on the 2-link arm (no experiment file has it):
// parametersInto gives parameters() bit for bit into an empty map, a map of another layout and,
// 50 steps later, the filled map again, and that last call allocates nothing.
TEST(LearningGuard, ParametersIntoEqualsParametersAndCopiesInPlace) {
  InPackageDir cwd;
  std::vector<std::pair<std::string, YAML::Node>> files;
  for (const auto& e : std::filesystem::directory_iterator(src("config/experiments")))
    if (e.path().extension() == ".yaml") files.emplace_back(e.path().stem().string(), config::loadYamlFile(e.path().string()));
  YAML::Node arm = config::loadYamlFile(src("config/experiments/compare_two_link.yaml"));
  arm["compensator"]["law"] = "nn_online";
  arm["compensator"]["laws"]["nn_online"] = YAML::Load("{per_joint: true, hidden: 4}");
  files.emplace_back("compare_two_link with nn_online per joint", arm);
  std::set<std::string> kinds;  // the law classes (and gain kinds) seen
  std::map<std::string, std::pair<unsigned long long, unsigned long long>> built_by_kind;  // parameters()' allocations
  int laws = 0;
  unsigned long long worst = 0, min_built = ~0ULL, max_built = 0;
  for (auto& [name, y] : files) {
    y["simulation"].remove("events");
    y["simulation"].remove("metrics");
    y["simulation"]["horizon"] = 400 * y["simulation"]["Ts"].as<double>(1e-3);
    const config::Experiment ex = config::loadExperiment(y, "fill");
    Simulation sim = ex.makeSimulation();
    for (int k = 0; k < 300; ++k) sim.stepOnce();
    std::map<std::string, std::map<std::string, Mat>> filled;
    for (const std::string& id : sim.compensator().lawIds()) {
      const LearningLaw& law = sim.compensator().law(id);
      const unsigned long long before = fel_test::allocations();
      const std::map<std::string, Mat> p = law.parameters();
      const unsigned long long built = fel_test::allocations() - before;
      if (p.empty()) continue;
      // what a checkpoint cost before parametersInto: a fresh map (and a copy of the id)
      min_built = std::min(min_built, built);
      max_built = std::max(max_built, built);
      const std::string where = name + " " + id;
      std::map<std::string, Mat>& out = filled[id];
      law.parametersInto(out);
      EXPECT_EQ(differs(out, p), "") << where << ": into an empty map";
      std::map<std::string, Mat> other{{"theta", Mat::Zero(1, 1)}, {"zz", Mat::Ones(2, 2)}};
      law.parametersInto(other);
      EXPECT_EQ(differs(other, p), "") << where << ": into a map of another layout";
      std::string kind = "other: " + id;
      if (dynamic_cast<const LinearFelLaw*>(&law))
        kind = p.count("A") ? "linear, variable gain" : "linear, fixed gain";
      else if (dynamic_cast<const NnFelLaw*>(&law))
        kind = "nn";
      else if (dynamic_cast<const PerJointNnLaw*>(&law))
        kind = "nn per joint";
      else if (dynamic_cast<const NnCascadeLaw*>(&law))
        kind = "nn cascade";
      auto& [lo, hi] = built_by_kind.try_emplace(kind, built, built).first->second;
      lo = std::min(lo, built);
      hi = std::max(hi, built);
      kinds.insert(kind);
      ++laws;
    }
    for (int k = 0; k < 50; ++k) sim.stepOnce();  // the active law's parameters move on
    for (auto& kv : filled) {
      const LearningLaw& law = sim.compensator().law(kv.first);
      const unsigned long long before = fel_test::allocations();
      law.parametersInto(kv.second);
      const unsigned long long n = fel_test::allocations() - before;
      worst = std::max(worst, n);
      EXPECT_EQ(n, 0u) << name << " " << kv.first << ": allocations copying into the filled map";
      EXPECT_EQ(differs(kv.second, law.parameters()), "") << name << " " << kv.first << ": refilled";
    }
  }
  std::string seen;
  for (const auto& [k, n] : built_by_kind)
    seen += " [" + k + ": " + std::to_string(n.first) + (n.second > n.first ? "-" + std::to_string(n.second) : "") + "]";
  std::printf("%d laws with parameters: parametersInto == parameters(); the most allocations in a refill: %llu "
              "(parameters(): %llu to %llu); parameters()' allocations by kind:%s\n", laws, worst, min_built, max_built, seen.c_str());
  for (const char* k : {"linear, fixed gain", "linear, variable gain", "nn", "nn per joint", "nn cascade"})
    EXPECT_EQ(kinds.count(k), 1u) << "no experiment has a law of kind " << k;
}

// The checkpoints of a run allocate nothing after the law's first (which sizes both slots), and
// the older slot still holds the checkpoint a trip rolls back to, bit for bit: pit_fel
// (noguchi_3_3_alpha3), nn_integrated (morita_5_2_load_step) and nn_cascade (morita_7_cascade),
// updates 1001..3500 with the run's checkpoints at 2000 and 3000, and a second guard fed every
// 500 updates.
TEST(LearningGuard, CheckpointsAllocateNothingOnceSizedAndTheRollBackIsExact) {
  InPackageDir cwd;
  for (const char* f : {"noguchi_3_3_alpha3.yaml", "morita_5_2_load_step.yaml", "morita_7_cascade.yaml"}) {
    YAML::Node y = config::loadYamlFile(src("config/experiments/") + f);
    y["simulation"].remove("events");
    y["simulation"].remove("metrics");
    y["simulation"]["horizon"] = 4000 * y["simulation"]["Ts"].as<double>(1e-3);
    const config::Experiment ex = config::loadExperiment(y, "ckpt");
    Simulation sim = ex.makeSimulation(), probe = ex.makeSimulation();
    for (int k = 0; k < 1000; ++k) sim.stepOnce();
    LearningGuard g(sim.compensator().guard().params());
    const std::string id = sim.compensator().activeId();
    const LearningLaw& law = sim.compensator().active();
    g.checkpoint(id, law);  // the first: sizes both slots
    unsigned long long in_run = 0, direct = 0;
    for (int k = 1000; k < 3500; ++k) {
      const unsigned long long before = fel_test::allocations();
      sim.stepOnce();
      in_run += fel_test::allocations() - before;
      if ((k + 1) % 500 == 0) {
        const unsigned long long b = fel_test::allocations();
        g.checkpoint(id, law);
        direct += fel_test::allocations() - b;
      }
    }
    // g's slots: the older taken after 3000 updates, the newer after 3500
    for (int k = 0; k < 3000; ++k) probe.stepOnce();
    const auto* older = g.lastGood(id);
    ASSERT_NE(older, nullptr);
    EXPECT_EQ(differs(*older, probe.compensator().active().parameters()), "") << f << ": older slot";
    std::printf("%-28s %s: %llu allocations in updates 1001..3500 (guard checkpoints at 2000, 3000), %llu in 5 "
                "checkpoints of a second guard\n", f, id.c_str(), in_run, direct);
    EXPECT_EQ(in_run, 0u) << f;
    EXPECT_EQ(direct, 0u) << f;
    // the run's guard: its older checkpoint (update 2000) is what a trip restores (tripGuard: setParameters(*lastGood))
    Simulation at2000 = ex.makeSimulation();
    for (int k = 0; k < 2000; ++k) at2000.stepOnce();
    const auto* run_older = sim.compensator().guard().lastGood(id);
    ASSERT_NE(run_older, nullptr);
    EXPECT_EQ(differs(*run_older, at2000.compensator().active().parameters()), "") << f << ": run's older slot";
  }
}
