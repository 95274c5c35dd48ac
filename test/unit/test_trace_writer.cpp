// SPDX-License-Identifier: BSD-3-Clause
// The trace streamed to disk as it goes (issue #11: memory flat over a long run; a killed
// process leaves the rows written so far) is byte for byte the in-memory trace.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "feedback_error_learning/config/io/files.hpp"
#include "feedback_error_learning/config/io/trace_writer.hpp"

using namespace fel;
namespace fs = std::filesystem;

namespace {

fs::path scratch(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("fel_trace_" + std::to_string(::getpid())) / name;
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

StepSignals step(unsigned long long k) {
  StepSignals s;
  s.k = k;
  s.t = static_cast<double>(k) * 1e-3;
  const double v = std::sin(0.001 * static_cast<double>(k)) / 3.0;
  s.ref.r = Vec::Constant(2, v);
  s.w = Vec::Constant(2, v + 1.0);
  s.fb_reference = s.w;
  s.y = Vec::Constant(2, -v);
  s.e = s.w - s.y;
  s.u_fb = Vec::Constant(1, 2.0 * v);
  s.u_ff = Vec::Constant(1, 0.5 * v);
  s.u = s.u_fb + s.u_ff;
  s.x = Vec::Constant(3, v * v);
  return s;
}

std::vector<fs::path> temporaries(const fs::path& d) {
  std::vector<fs::path> t;
  for (const auto& e : fs::directory_iterator(d))
    if (e.path().filename().string().find(".tmp.") != std::string::npos) t.push_back(e.path());
  return t;
}

}  // namespace

TEST(TraceWriter, StreamedFileEqualsTheInMemoryTraceAndHoldsAtMostItsBuffer) {
  const fs::path d = scratch("stream");
  config::TraceWriter mem(2, 1, 3, 3, 2), disk(2, 1, 3, 3, 2);
  disk.streamTo((d / "trace.csv").string());
  EXPECT_FALSE(fs::exists(d / "trace.csv"));  // in place only at commit()
  ASSERT_EQ(temporaries(d).size(), 1u);
  const Vec theta = Vec::Constant(2, 0.25);
  const unsigned long long steps = 6000;  // 2000 rows of ~350 bytes: 0.7 MB, several buffers
  size_t max_tmp_growth = 0, last = 0;
  for (unsigned long long k = 0; k < steps; ++k) {
    mem.add(step(k), &theta);
    disk.add(step(k), &theta);
    if (k % 97 == 0) {
      const size_t now = fs::file_size(temporaries(d).at(0));
      max_tmp_growth = std::max(max_tmp_growth, now - last);
      last = now;
    }
  }
  const std::string expected = mem.csv();
  ASSERT_GT(expected.size(), 4 * config::TraceWriter::kBuffer);
  // The rows reach the disk while the run goes on, at most a buffer (plus a row) at a time.
  EXPECT_GT(fs::file_size(temporaries(d).at(0)), expected.size() - config::TraceWriter::kBuffer - 4096);
  EXPECT_LE(max_tmp_growth, config::TraceWriter::kBuffer + 4096);
  EXPECT_THROW(disk.csv(), std::logic_error);
  disk.commit();
  EXPECT_EQ(disk.rows(), mem.rows());
  EXPECT_EQ(slurp(d / "trace.csv"), expected);
  EXPECT_TRUE(temporaries(d).empty());
}

TEST(TraceWriter, AnAbandonedStreamLeavesNoFileAndAPlantedLinkIsNotWrittenThrough) {
  const fs::path d = scratch("abandon");
  {
    config::TraceWriter w(1, 1, 0, 1);
    w.streamTo((d / "trace.csv").string());
    for (unsigned long long k = 0; k < 100; ++k) w.add(step(k));
  }  // destroyed without commit(): an error path
  EXPECT_FALSE(fs::exists(d / "trace.csv"));
  EXPECT_TRUE(temporaries(d).empty());

  const fs::path target = d / "target";
  { std::ofstream(target) << "untouched"; }
  for (int i = 0; i < 8; ++i)
    fs::create_symlink(target, d / ("trace.csv.tmp." + std::to_string(::getpid()) + "." + std::to_string(i)));
  config::StreamingFile f((d / "trace.csv").string());
  f.write("a,b\n1,2\n");
  f.commit();
  EXPECT_EQ(slurp(target), "untouched");
  EXPECT_EQ(slurp(d / "trace.csv"), "a,b\n1,2\n");
  EXPECT_THROW(f.write("x"), std::runtime_error);
}
