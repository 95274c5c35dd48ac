// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/studies/search_results.hpp"

#include <cstdio>
#include <sstream>

#include "feedback_error_learning/config/config_node.hpp"
#include "feedback_error_learning/config/io/csv.hpp"

namespace fel {
namespace config {

namespace {

const char* const kColumns[] = {"index", "l2_norm", "final_rms", "max_abs_e", "diverged", "success",
                                "mid_rms", "diverged_at", "horizon", "method", "cause", "a2", "a1",
                                "a0", "b1", "b0", "poles", "zero", "b1_over_a2", "loop_pole"};
constexpr size_t kNumColumns = sizeof kColumns / sizeof kColumns[0];

std::string fmt(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

bool parseBool(const std::string& s, const std::string& where) {
  if (s == "0") return false;
  if (s == "1") return true;
  throw ConfigError(where, "expected 0 or 1, found '" + s + "'");
}

}  // namespace

const std::string& searchResultHeader() {
  static const std::string h = [] {
    std::string s;
    for (const char* c : kColumns) s += (s.empty() ? "" : ",") + std::string(c);
    return s;
  }();
  return h;
}

std::string searchResultCsv(const std::vector<SearchRun>& runs) {
  std::ostringstream s;
  s << searchResultHeader() << "\n";
  for (const auto& r : runs) {
    const auto& m = r.metrics;
    const auto& p = r.plant;
    const auto& f = r.features;
    s << r.number << "," << fmt("%.10g", m.l2) << "," << fmt("%.10g", m.final_rms) << ","
      << fmt("%.10g", m.max_abs) << "," << (m.diverged ? 1 : 0) << "," << (r.success ? 1 : 0) << ","
      << fmt("%.10g", m.mid_rms) << "," << fmt("%.6g", r.diverged_at) << "," << fmt("%.6g", r.horizon)
      << "," << r.method << "," << search::causeName(r.cause) << "," << exactNumber(p.a2) << ","
      << exactNumber(p.a1) << "," << exactNumber(p.a0) << "," << exactNumber(p.b1) << ","
      << exactNumber(p.b0) << "," << search::poleClassName(f.poles) << "," << fmt("%.10g", f.zero)
      << "," << fmt("%.10g", f.b1_over_a2) << "," << fmt("%.10g", f.loop_pole) << "\n";
  }
  return s.str();
}

SearchResultTable readSearchResultCsv(const std::string& text, const std::string& source) {
  std::istringstream in(text);
  std::string line;
  if (!std::getline(in, line) || trimField(line) != searchResultHeader())
    throw ConfigError(source + ":1", "expected the header '" + searchResultHeader() + "'");
  SearchResultTable t;
  int no = 1;
  while (std::getline(in, line)) {
    ++no;
    if (trimField(line).empty()) continue;
    const auto f = splitCsvLine(line);
    const std::string at = source + ":" + std::to_string(no);
    if (f.size() != kNumColumns)
      throw ConfigError(at, "expected " + std::to_string(kNumColumns) + " fields, found " +
                                std::to_string(f.size()));
    auto where = [&](size_t i) { return at + ": " + kColumns[i]; };
    auto num = [&](size_t i) { return parseCsvNumber(f[i], where(i), false); };
    SearchRun r;
    r.number = parseCsvInt(f[0], where(0));
    r.metrics.l2 = num(1);
    r.metrics.final_rms = num(2);
    r.metrics.max_abs = num(3);
    r.metrics.diverged = parseBool(f[4], where(4));
    r.success = parseBool(f[5], where(5));
    r.metrics.mid_rms = num(6);
    r.diverged_at = num(7);
    r.horizon = num(8);
    r.method = f[9];
    if (r.method.empty()) throw ConfigError(where(9), "empty method");
    try {
      r.cause = search::parseCause(f[10]);
      r.features.poles = search::parsePoleClass(f[16]);
    } catch (const Error& e) {
      throw ConfigError(at + ": " + e.key(), e.detail());
    }
    if (r.success != (r.cause == search::FailureCause::kNone))
      throw ConfigError(where(10), "'" + f[10] + "' contradicts success = " + f[5]);
    r.plant = {parseCsvNumber(f[11], where(11)), parseCsvNumber(f[12], where(12)),
               parseCsvNumber(f[13], where(13)), parseCsvNumber(f[14], where(14)),
               parseCsvNumber(f[15], where(15))};
    r.features.zero = num(17);
    r.features.b1_over_a2 = num(18);
    r.features.loop_pole = num(19);
    t.lines.push_back(line);
    t.runs.push_back(r);
  }
  return t;
}

}  // namespace config
}  // namespace fel
