// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/io/csv.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "feedback_error_learning/config/config_node.hpp"

namespace fel {
namespace config {

std::string trimField(const std::string& s) {
  const auto a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const auto b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == ',') {
      out.push_back(trimField(cur));
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(trimField(cur));
  return out;
}

double parseCsvNumber(const std::string& s, const std::string& where, bool finite_only) {
  if (s.empty()) throw ConfigError(where, "empty field, expected a number");
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  const bool number = end != s.c_str() && *end == '\0';
  if (finite_only && !(number && std::isfinite(v))) throw ConfigError(where, "'" + s + "' is not a finite number");
  if (!number) throw ConfigError(where, "'" + s + "' is not a number");
  return v;
}

int parseCsvInt(const std::string& s, const std::string& where) {
  const double v = parseCsvNumber(s, where);
  if (v != std::floor(v) || std::abs(v) > 1e9) throw ConfigError(where, "'" + s + "' is not an integer");
  return static_cast<int>(v);
}

std::string exactNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.4f", v);
  if (std::strtod(buf, nullptr) == v) return buf;
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

}  // namespace config
}  // namespace fel
