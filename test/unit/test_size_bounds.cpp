// SPDX-License-Identifier: BSD-3-Clause
// Size bounds (issue #11, "sizes"): every size a configuration, a command line or a file can
// make large is refused before anything is allocated, with an error naming its key; the value
// at the bound is accepted (where that is cheap). The bounds: core/size_limits.hpp,
// doc/configuration.md ("Size bounds"), doc/failure_behaviour.md ("Sizes").
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <string>

#include "feedback_error_learning/config/experiment.hpp"
#include "feedback_error_learning/config/io/run_size.hpp"
#include "feedback_error_learning/config/parsers.hpp"
#include "feedback_error_learning/core/size_limits.hpp"

using namespace fel;
using namespace fel::config;

namespace {

const char* kBase = R"(
simulation: {Ts: 0.001, horizon: 1.0}
plant: {type: lti, tf: {num: [1], den: [1, 7, 12]}}
reference: {type: sine, amplitude: 1.0, period: 5.0}
feedback_controller: {type: static_gain, K: 20}
compensator: {prefilter: [1, 4, 4], law: pit_fel, laws: {pit_fel: {alpha: 3.0, f: [1]}}}
)";

YAML::Node with(const std::vector<std::string>& sets, const char* base = kBase) {
  YAML::Node y = YAML::Load(base);
  for (const auto& s : sets) applyOverride(y, s);
  return y;
}

YAML::Node morita(const std::vector<std::string>& sets) {
  YAML::Node y = loadYamlFile(std::string(FEL_SOURCE_DIR) + "/config/experiments/morita_5_1_online.yaml");
  for (const auto& s : sets) applyOverride(y, s);
  return y;
}

// The ConfigError of loading `y`, "" if it loads.
std::string errorOf(const YAML::Node& y) {
  try {
    loadExperiment(y, "bounds");
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

void expectRefused(const YAML::Node& y, const std::string& key, const std::string& fragment) {
  const std::string w = errorOf(y);
  std::printf("  refused: %s\n", w.c_str());
  ASSERT_FALSE(w.empty()) << "expected a ConfigError at " << key;
  EXPECT_EQ(w.rfind(key + ":", 0), 0u) << "'" << w << "' does not name " << key;
  EXPECT_NE(w.find(fragment), std::string::npos) << "'" << w << "' lacks '" << fragment << "'";
}

// (s + 1)^deg as a YAML list.
std::string binomial(int deg) {
  std::vector<double> c{1.0};
  for (int k = 0; k < deg; ++k) {
    std::vector<double> n(c.size() + 1, 0.0);
    for (size_t i = 0; i < c.size(); ++i) {
      n[i] += c[i];
      n[i + 1] += c[i];
    }
    c = n;
  }
  std::string s = "[";
  for (size_t i = 0; i < c.size(); ++i) s += (i ? ", " : "") + std::to_string(c[i]);
  return s + "]";
}

std::string tempDir(const std::string& name) {
  const std::string d = std::string(FEL_BINARY_DIR) + "/test_tmp/" + name;
  if (std::system(("rm -rf '" + d + "' && mkdir -p '" + d + "'").c_str()) != 0) ADD_FAILURE() << "cannot create " << d;
  return d;
}

int runFelSim(const std::string& args, std::string* output) {
  const std::string cmd = "cd '" + std::string(FEL_SOURCE_DIR) + "' && '" + std::string(FEL_BINARY_DIR) +
                          "/fel_sim' " + args + " 2>&1";
  FILE* p = ::popen(cmd.c_str(), "r");
  if (!p) return -1;
  std::string out;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p)) out += buf;
  const int status = ::pclose(p);
  *output = out;
  std::printf("  fel_sim %s\n  -> %s", args.c_str(), out.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

bool exists(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0;
}

long maxRssKb() {
  struct rusage ru;
  ::getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss;
}

}  // namespace

TEST(SizeBounds, TsBelowAMicrosecondIsRefusedNamingTheKey) {
  expectRefused(with({"simulation.Ts=1e-300"}), "simulation.Ts", ">= 1e-06 s");
  expectRefused(with({"simulation.Ts=9.9e-7", "simulation.horizon=0.001"}), "simulation.Ts", "got 9.9e-07");
  EXPECT_EQ(errorOf(with({"simulation.Ts=1e-6", "simulation.horizon=0.001"})), "");  // at the bound
}

TEST(SizeBounds, MoreThanABillionStepsAreRefusedNamingTheHorizon) {
  expectRefused(with({"simulation.horizon=1e12"}), "simulation.horizon", "1e+15 steps, above the bound of 1e+09");
  expectRefused(with({"simulation.horizon=1000001", "simulation.record_history=false", "simulation.metrics=[]"}),
                "simulation.horizon", "above the bound of 1e+09 steps");
  // 1e9 steps is accepted when nothing per step is kept (loading allocates nothing per step).
  EXPECT_EQ(errorOf(with({"simulation.horizon=1e6", "simulation.record_history=false", "simulation.metrics=[]"})), "");
}

TEST(SizeBounds, HistoriesAndTraceBeyondMemoryOrFreeDiskAreRefusedNamingTheSizes) {
  RunSize s;
  s.steps = 1000000;  // 1000 s at 1 ms, SISO plant of 2 states: 11 columns
  s.states = 2;
  const unsigned long long GB = 1000000000ULL;
  // The trace: 1e6 rows x 11 columns x 25 bytes = 275 MB, against 100 MB free.
  try {
    checkRunSize(s, "/some/out", 100 * GB, 100000000ULL);
    ADD_FAILURE() << "a 275 MB trace was accepted on 100 MB of free disk";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    std::printf("  refused: %s\n", w.c_str());
    EXPECT_EQ(w.rfind("simulation.horizon:", 0), 0u) << w;
    EXPECT_NE(w.find("275 MB (11 columns, every 1 steps)"), std::string::npos) << w;
    EXPECT_NE(w.find("100 MB free in /some/out"), std::string::npos) << w;
  }
  s.decimation = 10;  // 27.5 MB fits
  EXPECT_NO_THROW(checkRunSize(s, "/some/out", 100 * GB, 100000000ULL));
  // The histories (8 signals, 8 bytes each, 64 MB) in memory, against 50 MB (the trace is
  // streamed to disk and does not count).
  try {
    checkRunSize(s, "/some/out", 50000000ULL, 100 * GB);
    ADD_FAILURE() << "64 MB of histories were accepted in 50 MB of memory";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    std::printf("  refused: %s\n", w.c_str());
    EXPECT_EQ(w.rfind("simulation.horizon:", 0), 0u) << w;
    EXPECT_NE(w.find("64 MB of histories"), std::string::npos) << w;
    EXPECT_NE(w.find("record_history"), std::string::npos) << w;
  }
  s.history = false;
  EXPECT_NO_THROW(checkRunSize(s, "/some/out", 50000000ULL, 100 * GB));
  // A day at 1 ms without histories, decimated by 1000 (the soak run): 86 401 rows, 24 MB.
  RunSize day;
  day.steps = 86400000;
  day.states = 2;
  day.decimation = 1000;
  day.history = false;
  EXPECT_EQ(day.traceBytes(), 86401ULL * 11 * 25);
  // This machine: a run whose histories alone need 64 GB per 1e9 steps is refused by loading
  // (not by bad_alloc) unless the machine has that much memory.
  const std::string w = errorOf(with({"simulation.horizon=1e6"}));
  if (physicalMemory() < 64 * GB) {
    EXPECT_EQ(w.rfind("simulation.horizon:", 0), 0u) << w;
    EXPECT_NE(w.find("record_history"), std::string::npos) << w;
    std::printf("  this machine (%.1f GB): %s\n", static_cast<double>(physicalMemory()) / 1e9, w.c_str());
  }
}

TEST(SizeBounds, FelSimRefusesAnOversizedRunWithExit2AndWritesNothing) {
  const std::string out = tempDir("size_bounds_fel_sim");
  std::string msg;
  EXPECT_EQ(runFelSim("run config/experiments/noguchi_3_3_alpha3.yaml -q -o " + out +
                          "/ts --set simulation.Ts=1e-300", &msg), 2);
  EXPECT_NE(msg.find("simulation.Ts: must be >= 1e-06 s"), std::string::npos) << msg;
  EXPECT_EQ(runFelSim("run config/experiments/noguchi_3_3_alpha3.yaml -q -o " + out +
                          "/h --set simulation.horizon=1e12", &msg), 2);
  EXPECT_NE(msg.find("simulation.horizon:"), std::string::npos) << msg;
  EXPECT_FALSE(exists(out + "/ts/summary.json"));
  EXPECT_FALSE(exists(out + "/h/summary.json"));
}

TEST(SizeBounds, HiddenNeuronsAboveTenThousandAreRefusedNamingTheKey) {
  expectRefused(morita({"compensator.laws.nn_online.hidden=1e9"}), "compensator.laws.nn_online.hidden",
                "must be <= 10000 neurons (got 1000000000)");
  expectRefused(morita({"compensator.laws.nn_online.hidden=10001"}), "compensator.laws.nn_online.hidden", "10001");
  EXPECT_EQ(errorOf(morita({"compensator.laws.nn_online.hidden=10000"})), "");
  // The cascade's upper network (nn2) is bounded the same way, under its own key.
  YAML::Node c = loadYamlFile(std::string(FEL_SOURCE_DIR) + "/config/experiments/morita_7_cascade.yaml");
  applyOverride(c, "compensator.laws.nn_cascade.nn2.hidden=20000");
  expectRefused(c, "compensator.laws.nn_cascade.nn2.hidden", "must be <= 10000");
}

TEST(SizeBounds, LearningUpdatesPerSampleAboveAThousandAreRefusedNamingTheKey) {
  YAML::Node y = morita({"compensator.law=nn_integrated"});
  y["compensator"]["laws"]["nn_integrated"] = YAML::Load("{hidden: 10, n_epsilon: 1001, input_scaling: normalised}");
  expectRefused(y, "compensator.laws.nn_integrated.n_epsilon", "must be an integer in [1, 1000]");
  applyOverride(y, "compensator.laws.nn_integrated.n_epsilon=1000");
  EXPECT_EQ(errorOf(y), "");
}

TEST(SizeBounds, PolynomialsAboveDegreeTwentyAreRefusedNamingTheKey) {
  // The issue's prefilter of degree 2001 (it ran > 60 s): refused at once.
  const auto t0 = std::chrono::steady_clock::now();
  std::string ones = "[1";
  for (int i = 0; i < 2001; ++i) ones += ", 1";
  expectRefused(with({"compensator.prefilter=" + ones + "]"}), "compensator.prefilter",
                "degree 2001 is above the bound of 20");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  expectRefused(with({"compensator.prefilter=" + binomial(21)}), "compensator.prefilter", "degree 21");
  EXPECT_EQ(errorOf(with({"compensator.prefilter=" + binomial(20)})), "");  // (s + 1)^20: at the bound
  // The law's filters f and ell, a plant's transfer function.
  expectRefused(with({"compensator.laws.pit_fel.f=" + binomial(21)}), "compensator.laws.pit_fel.f", "degree 21");
  expectRefused(with({"compensator.laws.fel_muramatsu={alpha: 1, f: [1, 2], ell: " + binomial(25) + "}"}),
                "compensator.laws.fel_muramatsu.ell", "degree 25");
  expectRefused(with({"plant.tf.den=" + binomial(30)}), "plant.tf.den", "degree 30");
}

TEST(SizeBounds, TopicListsAboveAThousandEntriesAreRefusedNamingTheKey) {
  YAML::Node list(YAML::NodeType::Sequence);
  for (size_t i = 0; i < limits::kMaxTopics; ++i) list.push_back("t" + std::to_string(i));
  EXPECT_EQ(parseNameList(ConfigNode(list, "recorder.topics")).size(), limits::kMaxTopics);  // at the bound
  list.push_back("one_more");
  try {
    parseNameList(ConfigNode(list, "recorder.topics"));
    ADD_FAILURE() << "1001 topics accepted";
  } catch (const ConfigError& e) {
    std::printf("  refused: %s\n", e.what());
    EXPECT_EQ(std::string(e.what()), "recorder.topics: has 1001 entries, above the bound of 1000");
  }
  EXPECT_THROW(parseNameList(ConfigNode(YAML::Load("[a, '']"), "recorder.topics")), ConfigError);
}

TEST(SizeBounds, SweepGridsAndRandomSearchCountsAreBoundedNamingTheOption) {
  std::string xs = "compensator.laws.pit_fel.alpha=", ys = "simulation.horizon=";
  for (int i = 1; i <= 400; ++i) xs += (i > 1 ? "," : "") + std::to_string(i);
  for (int i = 1; i <= 251; ++i) ys += (i > 1 ? "," : "") + std::to_string(i);
  std::string msg;
  const std::string out = tempDir("size_bounds_sweep");
  EXPECT_EQ(runFelSim("sweep config/experiments/noguchi_3_3_alpha3.yaml --x " + xs + " --y " + ys + " -o " + out, &msg),
            2);
  EXPECT_NE(msg.find("--x / --y: 400 x 251 = 100400 grid cells, above the bound of 100000"), std::string::npos) << msg;
  EXPECT_EQ(runFelSim("random-search --generate 1000001 --seed 1 -o " + out + "/rs.csv", &msg), 2);
  EXPECT_NE(msg.find("--generate: 1000001 plants, above the bound of 1000000"), std::string::npos) << msg;
  EXPECT_EQ(runFelSim("random-search --method pit_fel --generate 10 --seed 1 --Ts 1e-300 -o " + out + "/rs.csv", &msg), 2);
  EXPECT_NE(msg.find("--Ts: must be >= 1e-06 s"), std::string::npos) << msg;
}

TEST(SizeBounds, YamlAliasBombIsRefusedNamingTheFileBeforeItIsExpanded) {
  // Nine levels of ten aliases: 1.6 kB standing for 10^9 nodes (the issue's bomb gave a 1.4 GB
  // process and a 324 MB summary).
  const std::string dir = tempDir("size_bounds_yaml");
  const std::string bomb = dir + "/bomb.yaml";
  {
    std::ofstream f(bomb);
    f << "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
    for (int i = 1; i <= 9; ++i) {
      f << "a" << i << ": &a" << i << " [";
      for (int j = 0; j < 10; ++j) f << (j ? ", " : "") << "*a" << i - 1;
      f << "]\n";
    }
    f << "simulation: {Ts: 0.001, horizon: 1.0, description: *a9}\n";
  }
  const long rss0 = maxRssKb();
  const auto t0 = std::chrono::steady_clock::now();
  try {
    loadYamlFile(bomb);
    ADD_FAILURE() << "the alias bomb was accepted";
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    std::printf("  refused: %s\n", w.c_str());
    EXPECT_EQ(w.rfind(bomb + ":", 0), 0u) << w;
    EXPECT_NE(w.find("more than 1000000 YAML nodes with its aliases expanded"), std::string::npos) << w;
  }
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  std::printf("  refused in %.3f s, peak RSS grew by %ld kB\n", wall, maxRssKb() - rss0);
  EXPECT_LT(wall, 10.0);
  // Just inside: five levels (10^5 nodes with the aliases expanded) load.
  {
    std::ofstream f(dir + "/ok.yaml");
    f << "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
    for (int i = 1; i <= 4; ++i) {
      f << "a" << i << ": &a" << i << " [";
      for (int j = 0; j < 10; ++j) f << (j ? ", " : "") << "*a" << i - 1;
      f << "]\n";
    }
  }
  EXPECT_NO_THROW(loadYamlFile(dir + "/ok.yaml"));
  // fel_sim: exit 2 with the file named, nothing written.
  std::string msg;
  EXPECT_EQ(runFelSim("run " + bomb + " -q -o " + dir + "/out", &msg), 2);
  EXPECT_NE(msg.find(bomb + ": has more than 1000000 YAML nodes"), std::string::npos) << msg;
  EXPECT_FALSE(exists(dir + "/out/summary.json"));
  // A file above 16 MiB is refused by its size, before it is parsed.
  {
    std::ofstream f(dir + "/big.yaml");
    const std::string line = "# " + std::string(1021, 'x') + "\n";  // 1 kiB
    for (int i = 0; i < 16 * 1024 + 1; ++i) f << line;
  }
  try {
    loadYamlFile(dir + "/big.yaml");
    ADD_FAILURE() << "a 16 MiB + 1 kB YAML file was accepted";
  } catch (const ConfigError& e) {
    std::printf("  refused: %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("big.yaml: is 16778240 bytes, above the bound of 16777216"),
              std::string::npos) << e.what();
  }
}
