// SPDX-License-Identifier: BSD-3-Clause
#include "feedback_error_learning/config/studies/manifest.hpp"

#include <cctype>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "feedback_error_learning/config/config_node.hpp"

namespace fel {
namespace config {

std::string contentHash(const std::string& text) {
  std::uint64_t h = 14695981039346656037ULL;  // FNV-1a 64 offset basis
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ULL;  // FNV prime
  }
  char buf[32];
  std::snprintf(buf, sizeof buf, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return buf;
}

std::string shellQuote(const std::vector<std::string>& args) {
  std::string out;
  for (const auto& a : args) {
    bool plain = !a.empty();
    for (char c : a)
      plain = plain && (std::isalnum(static_cast<unsigned char>(c)) || std::string("-_./=:,+@%").find(c) != std::string::npos);
    std::string q = a;
    if (!plain) {
      q = "'";
      for (char c : a) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
      q += "'";
    }
    out += (out.empty() ? "" : " ") + q;
  }
  return out;
}

std::string manifestJson(const ShardManifest& m) {
  nlohmann::ordered_json j;
  j["format"] = kShardManifestFormat;
  j["version"] = 1;
  j["study"] = m.study;
  j["command"] = m.command;
  j["args"] = m.args;
  j["cwd"] = m.cwd;
  j["configuration_hash"] = m.configuration_hash;
  j["shard"] = m.shard.index;
  j["shards"] = m.shard.count;
  j["units"] = m.units;
  j["rows"] = m.rows;
  j["csv"] = m.csv;
  j["csv_hash"] = m.csv_hash;
  j["wall_seconds"] = m.wall_seconds;
  j["cpu_seconds"] = m.cpu_seconds;
  j["threads"] = m.threads;
  j["host"] = m.host;
  return j.dump(2) + "\n";
}

ShardManifest readManifest(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, "cannot open the shard manifest");
  std::stringstream ss;
  ss << in.rdbuf();
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(ss.str());
  } catch (const std::exception& e) {
    throw ConfigError(path, std::string("not a shard manifest (not JSON: ") + e.what() + ")");
  }
  if (!j.is_object() || j.value("format", std::string()) != kShardManifestFormat)
    throw ConfigError(path, std::string("not a shard manifest (format is not '") + kShardManifestFormat + "')");
  if (j.value("version", 0) != 1) throw ConfigError(path + ": version", "unsupported manifest version (expected 1)");
  ShardManifest m;
  m.path = path;
  auto get = [&](const char* key, auto& out) {
    try {
      out = j.at(key).get<std::decay_t<decltype(out)>>();
    } catch (const std::exception&) {
      throw ConfigError(path + ": " + key, "missing or of the wrong type");
    }
  };
  get("study", m.study);
  get("command", m.command);
  get("args", m.args);
  get("cwd", m.cwd);
  get("configuration_hash", m.configuration_hash);
  get("shard", m.shard.index);
  get("shards", m.shard.count);
  get("units", m.units);
  get("rows", m.rows);
  get("csv", m.csv);
  get("csv_hash", m.csv_hash);
  get("wall_seconds", m.wall_seconds);
  m.cpu_seconds = j.value("cpu_seconds", -1.0);  // optional: a figure for people, not a check
  get("threads", m.threads);
  get("host", m.host);
  if (m.shard.count < 1 || m.shard.index < 1 || m.shard.index > m.shard.count)
    throw ConfigError(path + ": shard", "need 1 <= shard <= shards");
  if (m.csv.empty() || m.csv.find('/') != std::string::npos)
    throw ConfigError(path + ": csv", "must be a plain file name in the manifest's directory");
  return m;
}

}  // namespace config
}  // namespace fel
