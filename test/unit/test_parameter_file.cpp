// SPDX-License-Identifier: BSD-3-Clause
// Parameter files and atomic writes (issue #11, item 4 "nothing lost"): version 2 and 3 files
// carry a checksum (version 3: a checkpoint's step and state too); truncated, corrupted, foreign and oversized files are refused naming the file and
// what is wrong; the temporary file is created exclusively and never through a planted link.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/parameter_file.hpp"
#include "feedback_error_learning/core/laws/law_state.hpp"

using namespace fel;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const char* t = std::getenv("FEL_TEST_TMP");
  fs::path d = fs::path(t ? t : fs::temp_directory_path().string()) /
               ("unit_parameter_file_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

void spit(const fs::path& p, const std::string& s) {
  std::ofstream f(p, std::ios::trunc);
  f << s;
}

std::map<std::string, Mat> blocks() {
  Mat theta(1, 3);
  theta << 0.125, -2.5, 1.0 / 3.0;
  return {{"theta", theta}};
}

/// The message of loadParameters(path), or "" if it loaded.
std::string refusal(const fs::path& p) {
  try {
    config::loadParameters(p.string());
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(ParameterFile, RoundTripsWithVersionAndChecksum) {
  const fs::path d = scratch("roundtrip"), f = d / "p.json";
  config::saveParameters(f.string(), "pit_fel", blocks());
  const auto j = nlohmann::json::parse(slurp(f));
  EXPECT_EQ(j["version"], 3);
  EXPECT_EQ(j["checksum"].get<std::string>(), config::parameterChecksum(j));
  std::string law;
  const auto b = config::loadParameters(f.string(), &law);
  EXPECT_EQ(law, "pit_fel");
  EXPECT_EQ((b.at("theta") - blocks().at("theta")).cwiseAbs().maxCoeff(), 0.0);  // bit for bit
  // Version 1 (no checksum) is still read: the shipped trained weights are version 1.
  nlohmann::json v1 = j;
  v1.erase("checksum");
  v1["version"] = 1;
  spit(d / "v1.json", v1.dump());
  EXPECT_EQ(refusal(d / "v1.json"), "");
  // Version 2 (checksum, no step or state: the files written before the state was checkpointed).
  nlohmann::json v2 = j;
  v2["version"] = 2;
  v2["checksum"] = config::parameterChecksum(v2);
  spit(d / "v2.json", v2.dump());
  StateBlocks st{{"stale", Mat::Ones(1, 1)}};
  long long step = 7;
  EXPECT_EQ((config::loadParameters((d / "v2.json").string(), &law, &st, &step).at("theta") - blocks().at("theta"))
                .cwiseAbs()
                .maxCoeff(),
            0.0);
  EXPECT_TRUE(st.empty());
  EXPECT_EQ(step, -1);
  for (const auto& e : fs::directory_iterator(d))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "left behind: " << e.path();
}

TEST(ParameterFile, ACheckpointsStateAndStepRoundTrip) {
  const fs::path d = scratch("checkpoint"), f = d / "c.json";
  StateBlocks st{{"prefilter.xi_w", Mat(Vec::LinSpaced(2, 0.1, 1.0 / 7.0))}, {"law.updates", Mat::Constant(1, 1, 4321)},
                 {"law.gain.A", Mat(0, 0)}};
  config::saveParameters(f.string(), "pit_fel", blocks(), &st, 4321);
  const auto j = nlohmann::json::parse(slurp(f));
  EXPECT_EQ(j["version"], 3);
  EXPECT_EQ(j["step"], 4321);
  std::string law;
  StateBlocks back;
  long long step = -1;
  config::loadParameters(f.string(), &law, &back, &step);
  EXPECT_EQ(step, 4321);
  ASSERT_EQ(back.size(), st.size());
  for (const auto& kv : st) {
    ASSERT_EQ(back.at(kv.first).rows(), kv.second.rows()) << kv.first;
    ASSERT_EQ(back.at(kv.first).cols(), kv.second.cols()) << kv.first;
    EXPECT_TRUE(back.at(kv.first) == kv.second) << kv.first << " bit for bit";
  }
  // A corrupted state is refused by the checksum; a hand-edited one (version 1) naming the field.
  std::string text = slurp(f);
  const auto pos = text.find("4321", text.find("\"state\""));
  ASSERT_NE(pos, std::string::npos);
  text[pos] = '5';
  spit(d / "corrupted.json", text);
  std::string msg = refusal(d / "corrupted.json");
  std::printf("corrupted state -> %s\n", msg.c_str());
  EXPECT_NE(msg.find((d / "corrupted.json").string()), std::string::npos) << msg;
  EXPECT_NE(msg.find("checksum"), std::string::npos) << msg;
  nlohmann::json bad = j;
  bad["state"]["law.updates"]["data"] = nlohmann::json::array({1, 2});
  bad["checksum"] = config::parameterChecksum(bad);
  spit(d / "bad_state.json", bad.dump());
  msg = refusal(d / "bad_state.json");
  std::printf("bad state block -> %s\n", msg.c_str());
  EXPECT_NE(msg.find("state.law.updates"), std::string::npos) << msg;
  bad = j;
  bad["step"] = -3;
  bad["checksum"] = config::parameterChecksum(bad);
  spit(d / "bad_step.json", bad.dump());
  msg = refusal(d / "bad_step.json");
  std::printf("bad step -> %s\n", msg.c_str());
  EXPECT_NE(msg.find("step: must be"), std::string::npos) << msg;
}

TEST(ParameterFile, DamagedFilesAreRefusedNamingTheFileAndTheFault) {
  const fs::path d = scratch("damaged"), good = d / "good.json";
  config::saveParameters(good.string(), "pit_fel", blocks());
  const std::string text = slurp(good);
  struct Case {
    std::string name, content, expect;
  };
  std::string flipped = text;
  const auto pos = flipped.find("0.125");
  ASSERT_NE(pos, std::string::npos);
  flipped[pos + 4] = '6';  // 0.125 -> 0.126: still valid JSON, still the right size
  nlohmann::json foreign = nlohmann::json::parse(text);
  foreign["format"] = "someone_else/weights";
  nlohmann::json no_sum = nlohmann::json::parse(text);
  no_sum.erase("checksum");
  const std::vector<Case> cases = {
      {"truncated.json", text.substr(0, text.size() / 2), "not valid JSON"},
      {"empty.json", "", "not valid JSON"},
      {"corrupted.json", flipped, "checksum"},
      {"foreign.json", foreign.dump(), "format"},
      {"unchecked_v2.json", no_sum.dump(), "checksum: missing"},
      {"future_version.json", R"({"format": "feedback_error_learning/parameters", "version": 9})", "version"},
      {"rows_text.json",
       R"({"format": "feedback_error_learning/parameters", "version": 1, "law": "x",
           "blocks": {"theta": {"rows": "one", "cols": 1, "data": [1]}}})", "rows and cols"},
  };
  int refused = 0;
  for (const auto& c : cases) {
    spit(d / c.name, c.content);
    const std::string msg = refusal(d / c.name);
    std::printf("%-20s -> %s\n", c.name.c_str(), msg.c_str());
    EXPECT_NE(msg.find((d / c.name).string()), std::string::npos) << "names the file: " << msg;
    EXPECT_NE(msg.find(c.expect), std::string::npos) << c.name << ": " << msg;
    refused += !msg.empty();
  }
  // Oversized: a sparse file above the limit is refused before it is read.
  const fs::path big = d / "big.json";
  spit(big, "{");
  fs::resize_file(big, config::kMaxParameterFileBytes + 1);
  const std::string msg = refusal(big);
  std::printf("%-20s -> %s\n", "big.json", msg.c_str());
  EXPECT_NE(msg.find("larger than"), std::string::npos) << msg;
  refused += !msg.empty();
  std::printf("refused %d of %zu damaged files\n", refused, cases.size() + 1);
  EXPECT_EQ(refused, static_cast<int>(cases.size()) + 1);
  EXPECT_EQ(refusal(good), "");
}

TEST(ParameterFile, AtomicWriteNeverFollowsAPlantedLink) {
  const fs::path d = scratch("symlink"), target = d / "victim.txt", f = d / "p.json";
  spit(target, "untouched");
  // Links where a naive writer puts its temporary file: <name>.tmp and the next unique names.
  fs::create_symlink(target, d / "p.json.tmp");
  for (int i = 0; i < 4; ++i)
    fs::create_symlink(target, d / ("p.json.tmp." + std::to_string(::getpid()) + "." + std::to_string(i)));
  config::writeFileAtomic(f.string(), "new content\n");
  EXPECT_EQ(slurp(target), "untouched");
  EXPECT_EQ(slurp(f), "new content\n");
  EXPECT_FALSE(fs::is_symlink(f));
}
