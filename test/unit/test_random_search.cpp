// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the random-plant search pieces (Noguchi 2011 Secs. 3.5, 4.6, 5.7): the Routh
// test, the selection rule, the portable generator, the success rule, the table files and the
// experiment template.
#include <gtest/gtest.h>

#include <cstring>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/studies/random_search.hpp"
#include "feedback_error_learning/config/studies/search_results.hpp"
#include "feedback_error_learning/core/studies/random_search.hpp"

using namespace fel;
using namespace fel::search;

namespace {
std::string dataDir() { return std::string(FEL_SOURCE_DIR) + "/data/noguchi"; }
std::string tmpFile(const std::string& name, const std::string& content) {
  const std::string f = std::string(FEL_BINARY_DIR) + "/" + name;
  std::ofstream(f) << content;
  return f;
}
}  // namespace

TEST(RandomSearch, RouthHurwitzAgreesWithRoots) {
  EXPECT_TRUE(routhHurwitz(Polynomial({1, 3, 3, 1})));        // (s+1)^3
  EXPECT_FALSE(routhHurwitz(Polynomial({1, 1, 1, 2})));       // a2 a1 < a3 a0
  EXPECT_FALSE(routhHurwitz(Polynomial({1, 0, 1})));          // roots on the imaginary axis
  EXPECT_FALSE(routhHurwitz(Polynomial({1, -1})));
  EXPECT_TRUE(routhHurwitz(Polynomial({-2, -3, -1})));        // sign of the whole polynomial
  EXPECT_TRUE(routhHurwitz(Polynomial({5})));
  EXPECT_FALSE(routhHurwitz(Polynomial()));
  // Random polynomials of degree 1..6: the same verdict as the eigenvalue-based test.
  PortableUniform u(42);
  int agree = 0, n = 0;
  for (int deg = 1; deg <= 6; ++deg) {
    for (int t = 0; t < 300; ++t) {
      std::vector<double> c{1.0};
      for (int k = 0; k < deg; ++k) c.push_back(u.next(0.0, 10.0));
      const Polynomial p(c);
      agree += routhHurwitz(p) == p.isHurwitz();
      ++n;
    }
  }
  EXPECT_EQ(agree, n);
}

// Noguchi Secs. 3.5, 4.6, 5.7 (Tables 1-2, 6-7, 10-11): all 150 printed plants satisfy the
// thesis's selection rule with K_fb = 0.5 + 0.5 s/(0.01 s + 1).
TEST(RandomSearch, ThesisTablesSatisfyTheSelectionRule_Noguchi_Sec3_5_4_6_5_7) {
  for (int ch : {3, 4, 5}) {
    const auto plants =
        config::readPlantCsv(dataDir() + "/random_search_ch" + std::to_string(ch) + "_plants.csv");
    ASSERT_EQ(plants.size(), 50u) << "chapter " << ch;
    for (size_t i = 0; i < plants.size(); ++i)
      EXPECT_TRUE(satisfiesSelection(plants[i])) << "Ch. " << ch << " No. " << i + 1;
  }
  // Not stated in the thesis, but visible in its tables: Table 10 No. 6-50 are Table 1 No. 1-45.
  const auto t1 = config::readPlantCsv(dataDir() + "/random_search_ch3_plants.csv");
  const auto t10 = config::readPlantCsv(dataDir() + "/random_search_ch5_plants.csv");
  for (size_t i = 0; i < 45; ++i) EXPECT_EQ(t10[i + 5], t1[i]) << i;
}

TEST(RandomSearch, SelectionRuleRejects) {
  const RandomPlant good{1.0, 3.0, 2.0, 1.0, 1.0};
  EXPECT_TRUE(satisfiesSelection(good));
  EXPECT_FALSE(satisfiesSelection({1.0, 3.0, 2.0, 1.0, -1.0}));  // zero at +1
  EXPECT_FALSE(satisfiesSelection({0.0, 3.0, 2.0, 1.0, 1.0}));   // not order 2
  EXPECT_FALSE(satisfiesSelection({1.0, 3.0, 2.0, 0.0, 1.0}));   // relative degree 2
  // Open-loop unstable is allowed; closed-loop unstable is not: with b1 < 0 < a2 the PD
  // gain pushes the pole to the right.
  EXPECT_TRUE(satisfiesSelection({1.0, -1.0, -2.0, 10.0, 10.0}));
  EXPECT_FALSE(satisfiesSelection({1.0, 3.0, 2.0, -10.0, -10.0}));
}

TEST(RandomSearch, PortableUniformIsTheStandardEngine) {
  // C++ [rand.predef]: the 10000th output of a default-constructed mt19937_64.
  std::mt19937_64 g;
  g.discard(9999);
  EXPECT_EQ(g(), 9981545732273789042ULL);
  PortableUniform u(5489u);  // the default seed: the first draw is that engine's first output
  const double first = u.next(0.0, 1.0);
  std::mt19937_64 h;
  EXPECT_EQ(first, static_cast<double>(h() >> 11) * 0x1.0p-53);
  for (int i = 0; i < 1000; ++i) {
    const double v = u.next(-100.0, 100.0);
    EXPECT_GE(v, -100.0);
    EXPECT_LT(v, 100.0);
  }
}

// The generator is deterministic and portable: these values were produced once and must come
// out the same on every machine (mt19937_64 and our mapping are fully specified).
TEST(RandomSearch, GeneratorGoldenValues) {
  unsigned long long draws = 0;
  const auto p = generatePlants(3, 2011, GenerationParams(), &draws);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(draws, 23u);
  EXPECT_EQ(p[0], (RandomPlant{28.6155, 34.4968, 45.0895, 90.9439, 62.5484}));
  EXPECT_EQ(p[1], (RandomPlant{-77.2926, -76.2343, -51.2823, 44.1035, 1.0439}));
  EXPECT_EQ(p[2], (RandomPlant{14.3037, 60.0573, 37.7351, 43.5617, 17.2158}));
}

TEST(RandomSearch, GeneratorIsReproducibleAndEveryPlantSatisfiesTheRule) {
  const auto a = generatePlants(200, 7);
  const auto b = generatePlants(200, 7);
  ASSERT_EQ(a.size(), 200u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, generatePlants(200, 8));
  int unstable_open_loop = 0;
  for (const auto& p : a) {
    EXPECT_TRUE(satisfiesSelection(p));
    for (double c : {p.a2, p.a1, p.a0, p.b1, p.b0}) {
      EXPECT_GE(c, -100.0);
      EXPECT_LE(c, 100.0);
      EXPECT_EQ(c, std::round(c * 1e4) / 1e4);  // 4 decimals, as printed in the tables
    }
    unstable_open_loop += !p.tf().isStable();
  }
  EXPECT_GT(unstable_open_loop, 20);  // open-loop unstable plants are kept, as in the thesis
  // Written and read back bit-identical.
  const std::string f = tmpFile("gen_plants.csv", config::plantCsv(a, {"test"}));
  EXPECT_EQ(config::readPlantCsv(f), a);
  EXPECT_THROW(generatePlants(-1, 1), Error);
  GenerationParams g;
  g.lo = 1.0;
  g.hi = 1.0;
  EXPECT_THROW(generatePlants(1, 1, g), Error);
  g = GenerationParams();
  g.max_draws = 1;
  EXPECT_THROW(generatePlants(5, 1, g), Error);
}

TEST(RandomSearch, SuccessRule) {
  SuccessRule r;
  RunMetrics m;
  m.l2 = 0.5;
  m.mid_rms = 1e-2;
  m.final_rms = 5e-3;
  EXPECT_TRUE(r.succeeded(m));
  m.final_rms = 0.95e-2;  // not decreasing enough
  EXPECT_FALSE(r.succeeded(m));
  m.final_rms = 5e-4;     // below the floor: converged, no decrease needed
  m.mid_rms = 4e-4;
  EXPECT_TRUE(r.succeeded(m));
  r.floor = 1e-6;         // the stricter reading: then it must still decrease
  EXPECT_FALSE(r.succeeded(m));
  r = SuccessRule();
  m.final_rms = 2e-2;     // too large
  m.mid_rms = 1.0;
  EXPECT_FALSE(r.succeeded(m));
  m.final_rms = 1e-4;
  m.diverged = true;
  EXPECT_FALSE(r.succeeded(m));
  m.diverged = false;
  m.final_rms = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(r.succeeded(m));
  m.final_rms = 1e-4;     // converged, but after a blow-up of 12x the reference amplitude
  m.max_abs = 12.0;
  EXPECT_FALSE(r.succeeded(m));
  r.peak_max = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(r.succeeded(m));
  m.max_abs = 2.6;        // Ch. 4 No. 1 / 47: a large overshoot that still counts as success
  r = SuccessRule();
  EXPECT_TRUE(r.succeeded(m));
  r.peak_max = 0.0;
  EXPECT_THROW(r.validate(), Error);
  r = SuccessRule();
  r.window = 0.0;
  EXPECT_THROW(r.validate(), Error);
  r = SuccessRule();
  r.ratio = 0.0;
  EXPECT_THROW(r.validate(), Error);
  r = SuccessRule();
  r.rms_max = -1.0;
  EXPECT_THROW(r.validate(), Error);
}

TEST(RandomSearch, TableFilesParse) {
  const auto printed = config::readPrintedResults(dataDir() + "/printed_results.csv");
  ASSERT_EQ(printed.size(), 150u);
  std::vector<int> failed[6];
  for (const auto& p : printed)
    if (p.failed) failed[p.chapter].push_back(p.number);
  EXPECT_EQ(failed[3], (std::vector<int>{19, 20, 25, 29, 39, 46}));
  EXPECT_EQ(failed[4], (std::vector<int>{5, 19, 23, 29, 34, 46}));
  EXPECT_EQ(failed[5], (std::vector<int>{8}));
  const auto rt = config::readRetuned(dataDir() + "/retuned.csv");
  ASSERT_EQ(rt.size(), 13u);
  EXPECT_EQ(rt[2].number, 25);
  EXPECT_DOUBLE_EQ(rt[2].alpha, 5.0);
  EXPECT_TRUE(Polynomial::near(rt[2].K_num, Polynomial({1, -3, 3.5})));
  EXPECT_TRUE(std::isnan(rt[6].alpha));
  EXPECT_FALSE(rt[12].has_K);
  EXPECT_DOUBLE_EQ(rt[12].horizon, 5000.0);
}

TEST(RandomSearch, BadFilesNameTheField) {
  auto msg = [](const std::string& content) {
    try {
      config::readPlantCsv(tmpFile("bad_plants.csv", content));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(msg("a2,a1,a0,b1\n1,2,3,4\n").find("expected the header"), std::string::npos);
  EXPECT_NE(msg("a2,a1,a0,b1,b0\n1,2,3,4\n").find(":2: expected 5 fields"), std::string::npos);
  EXPECT_NE(msg("a2,a1,a0,b1,b0\n1,2,x,4,5\n").find(":2: a0: 'x' is not a finite number"), std::string::npos);
  EXPECT_NE(msg("a2,a1,a0,b1,b0\n0,2,3,4,5\n").find("a2: must be nonzero"), std::string::npos);
  EXPECT_NE(msg("# only a comment\n").find("no header"), std::string::npos);
  EXPECT_NE(msg("a2,a1,a0,b1,b0\n").find("no plants"), std::string::npos);
  EXPECT_THROW(config::readPlantCsv("/nonexistent/plants.csv"), config::ConfigError);
  EXPECT_THROW(config::readPrintedResults(tmpFile("bad_printed.csv", "chapter,number,l2_printed,failed\n3,1,0.3,2\n")),
               config::ConfigError);
  EXPECT_THROW(config::readRetuned(tmpFile("bad_retuned.csv",
                                           "chapter,number,alpha,n2,n1,n0,d2,d1,d0,horizon\n3,19,5,1,3,,1,2,2,5000\n")),
               config::ConfigError);
}

TEST(RandomSearch, OptionsAreValidated) {
  config::SearchOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.gainType(), "fixed");
  o.method = "vfel";
  EXPECT_EQ(o.gainType(), "variable");
  o.method = "nonsense";
  EXPECT_THROW(o.validate(), config::ConfigError);
  o = config::SearchOptions();
  o.gain = "variable";  // pit_fel has only the gradient law
  EXPECT_THROW(o.validate(), config::ConfigError);
  o = config::SearchOptions();
  o.alpha = 0.0;
  EXPECT_THROW(o.validate(), config::ConfigError);
  o = config::SearchOptions();
  o.sigma = -1.0;
  EXPECT_THROW(o.validate(), config::ConfigError);
  o = config::SearchOptions();
  o.horizon = 60.0;  // shorter than twice the 50 s window
  EXPECT_THROW(o.validate(), config::ConfigError);
  o = config::SearchOptions();
  o.ell = "x";
  EXPECT_THROW(o.validate(), config::ConfigError);
  o = config::SearchOptions();
  o.theta0 = "x";
  EXPECT_THROW(o.validate(), config::ConfigError);
}

// The template is an ordinary experiment: loadExperiment accepts it, and an FB-only search run
// measures the same L2 norm as the engine's own metric on e.
TEST(RandomSearch, TemplateIsAnExperimentAndFbOnlyRunMatchesEngineMetric) {
  config::SearchOptions o;
  o.method = "fb_only";
  o.horizon = 120.0;
  const RandomPlant p{-20.3120, 34.0915, -11.8931, -73.4252, -12.1593};  // Table 1 No. 1
  YAML::Node y = config::searchExperimentYaml(p, o);
  EXPECT_EQ(y["compensator"]["prefilter"].size(), 3u);
  EXPECT_FALSE(y["simulation"]["record_history"].as<bool>());
  y["simulation"]["record_history"] = true;  // for the engine's own metric
  y["simulation"]["metrics"].push_back(YAML::Load("{name: l2_e, kind: l2, signal: e}"));
  config::Experiment ex = config::loadExperiment(y, "t");
  Simulation sim = ex.makeSimulation();
  const auto r = sim.run();
  const auto runs = config::runSearch({{1, p, o}, {2, p, o}}, 2);
  ASSERT_EQ(runs.size(), 2u);
  EXPECT_NEAR(runs[0].metrics.l2, r.metrics.at(0).second, 1e-9 * r.metrics.at(0).second);
  EXPECT_EQ(runs[0].metrics.l2, runs[1].metrics.l2);  // threads do not change results
  EXPECT_FALSE(runs[0].success);  // FB only does not track (Noguchi Ch. 2: K_fb alone is poor)
  EXPECT_GT(runs[0].metrics.final_rms, 0.1);
  EXPECT_NEAR(runs[0].metrics.mid_rms, runs[0].metrics.final_rms, 0.05 * runs[0].metrics.final_rms);
  // A bad option is reported before anything runs, naming the plant.
  config::SearchOptions bad = o;
  bad.method = "pit_fel";
  bad.sigma = 0.0;
  EXPECT_THROW(config::runSearch({{3, p, bad}}, 1), config::ConfigError);
}

TEST(RandomSearch, DivergingRunStopsEarlyAndIsMarked) {
  config::SearchOptions o;
  o.method = "fb_only";
  o.horizon = 1000.0;
  o.divergence_bound = 1e3;
  // A plant the loop destabilises: b1 < 0 < a2 (the selection rule would reject it).
  const RandomPlant p{1.0, 3.0, 2.0, -10.0, -10.0};
  const auto runs = config::runSearch({{1, p, o}}, 1);
  EXPECT_TRUE(runs[0].metrics.diverged);
  EXPECT_FALSE(runs[0].success);
  EXPECT_GT(runs[0].diverged_at, 0.0);
  EXPECT_LT(runs[0].diverged_at, 10.0);
  const std::string csv = config::searchResultCsv(runs);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,l2_norm,final_rms,max_abs_e,diverged,success,mid_rms,diverged_at,horizon,method,cause,"
            "a2,a1,a0,b1,b0,poles,zero,b1_over_a2,loop_pole");
  EXPECT_EQ(runs[0].cause, FailureCause::kDiverged);
  EXPECT_EQ(runs[0].method, "fb_only");
}

// The search's experiments keep no histories; metrics given anyway are streamed
// (MetricAccumulator) and equal, bit for bit, those of the same run with histories.
TEST(RandomSearch, RecordHistoryOffStillComputesMetrics) {
  config::SearchOptions o;
  o.method = "fb_only";
  o.horizon = 2.0;
  YAML::Node y = config::searchExperimentYaml({1.0, 3.0, 2.0, 1.0, 1.0}, o);
  y["simulation"]["metrics"].push_back(YAML::Load("{name: l2_e, kind: l2, signal: e}"));
  y["simulation"]["metrics"].push_back(YAML::Load("{name: ss, kind: steady_state_max_abs, signal: e, band: 0.01}"));
  const auto off = config::loadExperiment(y, "off").makeSimulation().run();
  y["simulation"]["record_history"] = true;
  const auto ex = config::loadExperiment(y, "on");
  Simulation sim = ex.makeSimulation();
  const auto on = sim.run();
  ASSERT_EQ(off.metrics.size(), 2u);
  for (size_t i = 0; i < 2; ++i) {
    std::string note;
    const double batch = runMetric(sim.history("e"), ex.sim.metrics[i], ex.sim.horizon, on.diverged, note);
    EXPECT_EQ(off.metrics[i].first, ex.sim.metrics[i].name);
    EXPECT_EQ(std::memcmp(&off.metrics[i].second, &batch, sizeof(double)), 0)
        << off.metrics[i].first << ": streamed " << off.metrics[i].second << ", over the history " << batch;
  }
  EXPECT_GT(off.metrics[0].second, 0.0);
}
