// SPDX-License-Identifier: BSD-3-Clause
// Unit tests of the study files (config/studies): the random-search result CSV and the sweep's
// cells CSV read back to what was written, the shard manifest, and collectShards refusing a
// missing, duplicate or foreign shard and a CSV that is not the one its manifest vouches for.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/studies/search_results.hpp"
#include "feedback_error_learning/config/studies/shard_set.hpp"
#include "feedback_error_learning/config/studies/sweep_results.hpp"

using namespace fel;
namespace fs = std::filesystem;

namespace {

std::string scratch(const std::string& name) {
  const fs::path d = fs::path(FEL_BINARY_DIR) / "test_tmp" / "unit_study_files" / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

template <class F>
std::string errorOf(F f) {
  try {
    f();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "(no error)";
}

config::SearchRun sampleRun(int no, const std::string& method, bool diverged) {
  config::SearchRun r;
  r.number = no;
  r.method = method;
  r.plant = {-20.312, 34.0915, -11.8931, -73.4252, -12.1593};
  r.features = search::plantFeatures(r.plant);
  r.metrics.l2 = diverged ? std::numeric_limits<double>::infinity() : 1.0 / 3.0;
  r.metrics.final_rms = 1.2345678901234e-7;
  r.metrics.mid_rms = 2.0 / 7.0;
  r.metrics.max_abs = 2.62;
  r.metrics.diverged = diverged;
  r.cause = search::SuccessRule().cause(r.metrics);
  r.success = r.cause == search::FailureCause::kNone;
  r.diverged_at = diverged ? 12.345 : -1.0;
  r.horizon = 1000.0;
  return r;
}

}  // namespace

TEST(StudyFiles, SearchResultCsvReadsBackToTheSameText) {
  const std::vector<config::SearchRun> runs{sampleRun(1, "pit_fel", false), sampleRun(7, "pit_fel", true),
                                            sampleRun(1, "vfel", false)};
  const std::string csv = config::searchResultCsv(runs);
  EXPECT_EQ(csv.substr(0, csv.find('\n')),
            "index,l2_norm,final_rms,max_abs_e,diverged,success,mid_rms,diverged_at,horizon,method,cause,"
            "a2,a1,a0,b1,b0,poles,zero,b1_over_a2,loop_pole");
  const auto t = config::readSearchResultCsv(csv, "x.csv");
  ASSERT_EQ(t.runs.size(), 3u);
  EXPECT_EQ(config::searchResultCsv(t.runs), csv);
  EXPECT_EQ(t.runs[1].cause, search::FailureCause::kDiverged);
  EXPECT_EQ(t.runs[1].plant, runs[1].plant);  // coefficients exact
  EXPECT_EQ(t.runs[2].method, "vfel");
  EXPECT_EQ(t.lines[0], csv.substr(csv.find('\n') + 1, t.lines[0].size()));
  // Errors name the source, the line and the column.
  std::string bad = csv;
  bad.replace(bad.find(",pit_fel,ok,"), 12, ",pit_fel,meh,");
  EXPECT_NE(errorOf([&] { config::readSearchResultCsv(bad, "x.csv"); }).find("x.csv:2: cause"), std::string::npos);
  bad = csv;
  bad.replace(bad.find(",pit_fel,ok,"), 12, ",pit_fel,blew_up,");  // success = 1 but a cause
  EXPECT_NE(errorOf([&] { config::readSearchResultCsv(bad, "x.csv"); }).find("x.csv:2: cause"), std::string::npos);
  EXPECT_NE(errorOf([&] { config::readSearchResultCsv("index,l2_norm\n", "y.csv"); }).find("y.csv:1"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { config::readSearchResultCsv(config::searchResultHeader() + "\n1,2,3\n", "z.csv"); })
                .find("z.csv:2: expected 20 fields"),
            std::string::npos);
}

TEST(StudyFiles, SweepCellsCsvAndTables) {
  config::SweepGrid g;
  g.experiment = "e.yaml";
  g.x_key = "a.b";
  g.y_key = "c";
  g.x_values = {"1", "2"};
  g.y_values = {"x", "y", "z"};
  g.metrics = {"m1", "m2"};
  std::vector<std::vector<double>> all;
  for (size_t k = 0; k < 6; ++k) all.push_back({k / 3.0, k == 4 ? std::numeric_limits<double>::infinity() : 1.0 - double(k)});
  const std::vector<size_t> cells{1, 4};
  const std::string csv = config::sweepCellsCsv(g, cells, {all[1], all[4]});
  EXPECT_EQ(csv, "cell,x,y,m1,m2\n2,1,y,0.33333333333333331,0\n5,2,y,1.3333333333333333,inf\n");
  const auto rows = config::readSweepCellsCsv(csv, g, "s.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].cell, 4u);
  EXPECT_EQ(rows[0].values, all[1]);  // exact
  EXPECT_TRUE(std::isinf(rows[1].values[1]));
  EXPECT_EQ(config::sweepTableCsv(g, 1, all), "# fel_sim sweep e.yaml: metric m2; rows a.b, columns c\nx,x,y,z\n"
                                              "1,1,0,-1\n2,-2,inf,-4\n");
  EXPECT_NE(errorOf([&] { config::readSweepCellsCsv("cell,x,y,m1,m2\n7,2,z,1,1\n", g, "s.csv"); }).find("s.csv:2: cell"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { config::readSweepCellsCsv("cell,x,y,m1,m2\n2,2,y,1,1\n", g, "s.csv"); })
                .find("cell 2 is (1, y)"),
            std::string::npos);
}

namespace {

/// Writes a fake shard (a CSV with `rows` data lines and its manifest) of a study `hash`.
void writeShard(const std::string& dir, int k, int n, const std::string& hash, size_t rows = 2) {
  const std::string stem = study::shardName({k, n});
  std::string csv = "h\n";
  for (size_t i = 0; i < rows; ++i) csv += std::to_string(k) + "," + std::to_string(i) + "\n";
  config::writeFileAtomic(dir + "/" + stem + ".csv", csv);
  config::ShardManifest m;
  m.study = "random-search";
  m.args = {"--generate", "12", "--shard", std::to_string(k) + "/" + std::to_string(n)};
  m.command = "fel_sim random-search " + config::shellQuote(m.args);
  m.configuration_hash = hash;
  m.shard = {k, n};
  m.units = 12;
  m.rows = rows;
  m.csv = stem + ".csv";
  m.csv_hash = config::contentHash(csv);
  config::writeFileAtomic(dir + "/" + stem + ".json", config::manifestJson(m));
}

}  // namespace

TEST(StudyFiles, ManifestRoundTripAndErrors) {
  const std::string d = scratch("manifest");
  writeShard(d, 2, 3, "fnv1a64:0123456789abcdef");
  const auto m = config::readManifest(d + "/shard-0002-of-0003.json");
  EXPECT_EQ(m.study, "random-search");
  EXPECT_EQ(m.shard, (study::Shard{2, 3}));
  EXPECT_EQ(m.args[3], "2/3");
  EXPECT_EQ(m.units, 12u);
  EXPECT_EQ(m.configuration_hash, "fnv1a64:0123456789abcdef");
  EXPECT_EQ(config::contentHash(""), "fnv1a64:cbf29ce484222325");  // the FNV-1a offset basis
  EXPECT_EQ(config::contentHash("a"), "fnv1a64:af63dc4c8601ec8c");  // the published test vector
  EXPECT_EQ(config::shellQuote({"a b", "it's", "--x=1,2"}), "'a b' 'it'\\''s' --x=1,2");
  std::ofstream(d + "/bad.json") << "{\"format\": \"something/else\"}";
  EXPECT_NE(errorOf([&] { config::readManifest(d + "/bad.json"); }).find("not a shard manifest"), std::string::npos);
  std::ofstream(d + "/bad2.json") << "{\"format\": \"feedback_error_learning/shard\", \"version\": 1}";
  EXPECT_NE(errorOf([&] { config::readManifest(d + "/bad2.json"); }).find("bad2.json: study"), std::string::npos);
}

TEST(StudyFiles, CollectShardsCoversTheStudyExactlyOnce) {
  const std::string h = "fnv1a64:00000000000000aa";
  const std::string d = scratch("set");
  for (int k = 1; k <= 3; ++k) writeShard(d, k, 3, h);
  const auto parts = config::collectShards({d});
  ASSERT_EQ(parts.size(), 3u);
  EXPECT_EQ(parts[2].manifest.shard.index, 3);
  EXPECT_EQ(parts[0].csv, "h\n1,0\n1,1\n");

  // Missing: named by K/N and the manifest's file name.
  fs::remove(d + "/shard-0002-of-0003.json");
  const std::string missing = errorOf([&] { config::collectShards({d}); });
  EXPECT_NE(missing.find("missing shard 2/3 (shard-0002-of-0003.json)"), std::string::npos) << missing;
  writeShard(d, 2, 3, h);

  // Duplicate: the same shard from a second directory.
  const std::string d2 = scratch("set_dup");
  writeShard(d2, 2, 3, h);
  const std::string dup = errorOf([&] { config::collectShards({d, d2}); });
  EXPECT_NE(dup.find("duplicate shard: shard 2/3"), std::string::npos) << dup;
  EXPECT_NE(dup.find("set_dup/shard-0002-of-0003.json"), std::string::npos) << dup;

  // Foreign: a shard of another configuration, or of the same study split differently.
  const std::string d3 = scratch("set_foreign");
  writeShard(d3, 2, 3, "fnv1a64:00000000000000bb");
  const std::string foreign = errorOf([&] { config::collectShards({d, d3 + "/shard-0002-of-0003.json"}); });
  EXPECT_NE(foreign.find("set_foreign/shard-0002-of-0003.json: foreign shard"), std::string::npos) << foreign;
  const std::string d4 = scratch("set_split");
  writeShard(d4, 2, 4, h);
  EXPECT_NE(errorOf([&] { config::collectShards({d, d4}); }).find("shard-0002-of-0004.json: foreign shard"),
            std::string::npos);

  // A CSV that is not the one its manifest vouches for.
  std::ofstream(d + "/shard-0003-of-0003.csv", std::ios::app) << "3,2\n";
  EXPECT_NE(errorOf([&] { config::collectShards({d}); }).find("shard-0003-of-0003.csv: does not match its manifest"),
            std::string::npos);
  fs::remove(d + "/shard-0003-of-0003.csv");
  EXPECT_NE(errorOf([&] { config::collectShards({d}); }).find("cannot open the shard's CSV"), std::string::npos);
  EXPECT_NE(errorOf([&] { config::collectShards({d + "/nothing"}); }).find("no such directory"), std::string::npos);
  EXPECT_NE(errorOf([&] { config::collectShards({scratch("empty")}); }).find("no shard manifests"), std::string::npos);
}
