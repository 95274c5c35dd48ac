// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/core/studies/shards.hpp"

#include <cstdio>
#include <cstdlib>

#include "feedback_error_learning/core/types.hpp"

namespace fel {
namespace study {

namespace {

bool parsePositive(const std::string& s, int& out) {
  if (s.empty() || s.size() > 9) return false;
  for (char c : s)
    if (c < '0' || c > '9') return false;
  out = std::atoi(s.c_str());
  return out >= 1;
}

void check(const Shard& s) {
  requireKey(s.count >= 1 && s.index >= 1 && s.index <= s.count, "--shard",
             "need 1 <= K <= N (got " + std::to_string(s.index) + "/" + std::to_string(s.count) + ")");
}

}  // namespace

Shard parseShard(const std::string& text) {
  const auto slash = text.find('/');
  Shard s;
  if (slash == std::string::npos || !parsePositive(text.substr(0, slash), s.index) ||
      !parsePositive(text.substr(slash + 1), s.count))
    throw Error("--shard", "expected K/N with integers 1 <= K <= N, e.g. 3/64 (got '" + text + "')");
  check(s);
  return s;
}

std::vector<size_t> shardUnits(size_t units, const Shard& s) {
  check(s);
  std::vector<size_t> out;
  for (size_t i = static_cast<size_t>(s.index - 1); i < units; i += static_cast<size_t>(s.count))
    out.push_back(i);
  return out;
}

std::string shardName(const Shard& s) {
  check(s);
  char buf[64];
  std::snprintf(buf, sizeof buf, "shard-%04d-of-%04d", s.index, s.count);
  return buf;
}

}  // namespace study
}  // namespace fel
